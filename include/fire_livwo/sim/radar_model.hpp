#pragma once
/// @file 4D radar model (Oculii Eagle-like, 120° × 40°): detections come from a fixed set of
/// persistent point scatterers drawn once on the world's surfaces (RCS-weighted, an angular law
/// per surface: diffuse rough rock, specular smooth shotcrete, broad metal clutter), detected from
/// a radar equation against an SNR threshold with an aspect-correlated fluctuation; mirror-image
/// multipath ghosts via the side walls and the floor; range/angle/Doppler noise (angle σ growing
/// off boresight and at low SNR), a Doppler scale error, quantisation to the output bins, false
/// alarms. Smoke does not affect it.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <fire_livwo/sensors/radar_scan.hpp>
#include <fire_livwo/sim/centre_line.hpp>
#include <fire_livwo/sim/point_label.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// Velocity of the radar in its own frame: v_R = R_I_Rᵀ(R_G_Iᵀ v_G + ω_I × p_I_R).
Eigen::Vector3d radar_velocity(const TrajectoryState& x, const Eigen::Isometry3d& T_I_R);

/// A persistent radar scatterer: a fixed point on a surface with its mean radar cross-section.
struct RadarScatterer {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();   ///< position in G [m]
  Eigen::Vector3d n_G = Eigen::Vector3d::UnitZ();  ///< surface normal (either side) [-]
  double s = 0.0;                                  ///< path position [m]
  double rcs_m2 = 0.0;                  ///< mean RCS at normal incidence on boresight [m²]
  double exponent = 1.0;                ///< angular law: RCS·|cos θ|^exponent (θ incidence) [-]
  Material material = Material::kWall;  ///< surface material
  std::uint32_t id = 0;                 ///< index (seeds its fluctuation)
};

/// Per-scan statistics (ground truth).
struct RadarScanStats {
  int candidates = 0;     ///< scatterers inside range and field of view
  int detections = 0;     ///< true detections (label 0)
  int false_alarms = 0;   ///< uniformly spread false alarms (label 3)
  int ghosts = 0;         ///< multipath ghosts (label 2), all kinds
  int mirror_ghosts = 0;  ///< of which double-bounce mirror images (Doppler of a static point)
};

/// Generates radar scans.
class RadarSimulator {
 public:
  /// Uses the scenario's radar model, T_I_R, noise figures and seed; draws the scatterers once
  /// from the world's mesh (deterministic for the seed).
  RadarSimulator(const Scenario& scenario, const World& world);
  /// The scan at time t from the true state x (the frame is short: one pose).
  RadarScan scan(const TrajectoryState& x, RadarScanStats* stats = nullptr);
  /// The persistent scatterers, sorted by path position.
  [[nodiscard]] const std::vector<RadarScatterer>& scatterers() const { return scatterers_; }
  /// Mean SNR [dB] of a scatterer seen at range r, incidence cosine cos_i and two-way antenna
  /// pattern gain `pattern` (linear), before fluctuation: the radar equation
  /// K + 10·log₁₀(σ·|cos θ|^n·G) − 40·log₁₀ r.
  [[nodiscard]] double mean_snr_db(const RadarScatterer& sc, double r, double cos_i,
                                   double pattern) const;

 private:
  /// An apparent target (detection, ghost or false alarm) before measurement noise.
  struct Apparent {
    Eigen::Vector3d p_R;  ///< apparent position in R [m]
    double doppler;       ///< true range rate of the propagation path [m/s]
    double snr_db;        ///< SNR of this frame [dB]
    PointLabel label;     ///< ground truth
    bool mirror;          ///< a double-bounce mirror image
  };
  void emit(const Apparent& a, RadarScan& out);
  [[nodiscard]] bool visible(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  RadarModel model_;
  Eigen::Isometry3d T_I_R_;
  SensorNoise noise_;
  bool noiseless_;
  const World& world_;
  CentreLine line_;
  double half_width_m_;
  std::uint64_t seed_;
  std::vector<RadarScatterer> scatterers_;
  std::vector<double> scatterer_s_;  // their path positions (sorted), for the range window
  Random rng_;
  std::vector<CentreLinePoint> line_table_;            // the centre line over the range window
  std::vector<Apparent> found_;                        // this scan's returns above threshold
  std::unordered_map<std::int64_t, double> cell_max_;  // strongest SNR per range–Doppler cell
};

}  // namespace fire_livwo
