#pragma once
/// @file The tunnel centre line: heading and grade as smooth functions of the horizontal path
/// position s, with analytic derivatives, and the floor point c(s) by accurate quadrature.

#include <vector>

#include <Eigen/Core>

#include <fire_livwo/sim/scenario.hpp>

namespace fire_livwo {

/// Geometry of the centre line at one path position.
struct CentreLinePoint {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  ///< floor centre point in G [m]
  double heading = 0.0;                         ///< ψ(s): yaw of the tangent [rad]
  double curvature = 0.0;                       ///< κ = dψ/ds [1/m]
  double dcurvature = 0.0;                      ///< dκ/ds [1/m²]
  double grade = 0.0;                           ///< γ = dz/ds [-]
  double dgrade = 0.0;                          ///< dγ/ds [1/m]
  int section = 0;  ///< index of the section holding s (clamped at the ends)

  /// Horizontal unit tangent (cos ψ, sin ψ, 0).
  [[nodiscard]] Eigen::Vector3d tangent() const;
  /// Horizontal unit left normal (−sin ψ, cos ψ, 0).
  [[nodiscard]] Eigen::Vector3d left() const;
};

/// Centre line built from the scenario's sections. Within a section of length L turning by Θ,
/// κ(s) = Θ·w(u)/L with w(u) = 30u²(1−u)², u = (s − s₀)/L, so heading, curvature and its
/// derivative are continuous; the grade moves to its end value with the quintic smoothstep.
/// Beyond both ends the line continues straight and level-graded.
class CentreLine {
 public:
  /// Builds the line from the scenario sections, start position and heading.
  explicit CentreLine(const Scenario& scenario);

  /// Geometry at path position s [m] (any s; straight extrapolation outside [0, length]).
  [[nodiscard]] CentreLinePoint at(double s) const;
  /// Total horizontal length [m].
  [[nodiscard]] double length() const { return length_; }
  /// Start of section i along the path [m].
  [[nodiscard]] double section_start(int i) const { return starts_[static_cast<std::size_t>(i)]; }
  /// Path position of the centre-line point nearest to p (searched near `hint_s`) [m].
  [[nodiscard]] double project(const Eigen::Vector3d& p, double hint_s) const;

 private:
  struct Local {
    double heading, curvature, dcurvature, grade, dgrade;
    int section;
  };
  [[nodiscard]] Local local(double s) const;
  [[nodiscard]] Eigen::Vector3d integrate(double s0, double s1) const;

  std::vector<TunnelSection> sections_;
  std::vector<double> starts_;
  std::vector<double> heading0_;
  std::vector<double> grade0_;
  std::vector<Eigen::Vector3d> nodes_;  // c at s = k·kNodeStep
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  double length_ = 0.0;
  double final_heading_ = 0.0;
  double final_grade_ = 0.0;
};

/// Quintic smoothstep W(u) = 10u³ − 15u⁴ + 6u⁵ on [0, 1] (clamped outside).
double smoothstep5(double u);

}  // namespace fire_livwo
