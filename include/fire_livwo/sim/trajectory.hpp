#pragma once
/// @file Ground-truth robot motion along the centre line, with analytic velocity, acceleration
/// and angular velocity, so that the simulated IMU is exact.

#include <Eigen/Core>

#include <fire_livwo/sim/centre_line.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smooth_wave.hpp>

namespace fire_livwo {

/// The body (IMU) state at one instant, all in SI units.
struct TrajectoryState {
  double t = 0.0;                                       ///< time [s]
  double s = 0.0;                                       ///< path position [m]
  Eigen::Matrix3d R_G_I = Eigen::Matrix3d::Identity();  ///< attitude (maps I into G)
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();      ///< position of I in G [m]
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero();        ///< velocity of I in G [m/s]
  Eigen::Vector3d a_G = Eigen::Vector3d::Zero();        ///< acceleration of I in G [m/s²]
  Eigen::Vector3d omega_I = Eigen::Vector3d::Zero();    ///< angular velocity in I [rad/s]
};

/// Motion profile: still, quintic-smooth speed ramp up, cruise, ramp down, still.
/// The body follows the centre line at a lateral offset plus a smooth heading-wander weave and at
/// a height; yaw is the heading of its horizontal velocity, pitch the grade plus a floor
/// undulation, roll a floor undulation (R_G_I = Rz(ψ)·Ry(θ)·Rx(φ)); all derivatives analytic.
class Trajectory {
 public:
  /// Builds the motion for a scenario (the centre line is built from it too).
  explicit Trajectory(const Scenario& scenario);

  /// State at time t (clamped to [0, duration]).
  [[nodiscard]] TrajectoryState at(double t) const;
  /// Path position s(t), its rate and acceleration.
  void path_position(double t, double& s, double& s_dot, double& s_ddot) const;
  /// Time at which the body reaches path position s (inverse of s(t)) [s].
  [[nodiscard]] double time_at_s(double s) const;
  /// Duration from the first to the last sample [s].
  [[nodiscard]] double duration() const { return duration_; }
  /// The centre line.
  [[nodiscard]] const CentreLine& centre_line() const { return line_; }

 private:
  CentreLine line_;
  TrajectoryModel model_;
  SmoothWave weave_;       // lateral weave d(s) − offset [m]
  SmoothWave roll_;        // roll φ(s) [rad]
  SmoothWave pitch_;       // pitch undulation on top of the grade [rad]
  double cruise_s_ = 0.0;  // duration of the cruise phase
  double duration_ = 0.0;
};

}  // namespace fire_livwo
