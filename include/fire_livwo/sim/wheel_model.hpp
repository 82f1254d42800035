#pragma once
/// @file Wheel odometry model of a skid-steer base (Husky-class): per-side wheel speeds
/// v_{r,l} = v_x ± ω_z·B_eff/2 with an effective track B_eff that varies along the path (wheel-
/// ground slip in turns), read by a driver that assumes a fixed track; scale error, slip zones and
/// bursts, noise; lateral and vertical reported as zero (the truth is not: bumps, weave); stamps
/// late by a latency with jitter (the wheel is not hardware-synchronised).

#include <functional>
#include <vector>

#include <fire_livwo/sensors/wheel_twist.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smooth_wave.hpp>
#include <fire_livwo/sim/trajectory.hpp>

namespace fire_livwo {

/// True velocity of the wheel frame in W: v_W = R_I_Wᵀ(R_G_Iᵀ v_G + ω_I × p_I_W)
/// (the quantity of the wheel residual, paper eq. (12)).
Eigen::Vector3d true_wheel_velocity(const TrajectoryState& x, const Eigen::Matrix3d& R_I_W,
                                    const Eigen::Vector3d& p_I_W);

/// Draws wheel twists. Measured forward speed = scale·(1 + slip)·v_x + noise; lateral = 0 except
/// inside a slip zone, where a skid velocity is reported; yaw rate = scale·(1 + slip)·ω_z·B_eff(s)/
/// B_driver + noise.
class WheelSimulator {
 public:
  /// Uses the scenario's wheel model, lever arm, slip zones and seed.
  explicit WheelSimulator(const Scenario& scenario);
  /// The twist at the true state `x`, stamped x.t (no latency).
  WheelTwist measure(const TrajectoryState& x);
  /// The twist published at `stamp`: measured at stamp − latency − jitter from `pose`.
  WheelTwist measure(double stamp, const std::function<TrajectoryState(double)>& pose);
  /// True effective track B_eff at path position s [m].
  [[nodiscard]] double effective_track_m(double s) const;
  /// Slip ratio in force at path position s (0 outside slip zones).
  [[nodiscard]] double slip_at(double s) const;

 private:
  WheelModel model_;
  std::vector<SlipZone> slip_;
  std::vector<double> bursts_;  // start of each slip burst [m]
  SmoothWave track_wave_;       // relative variation of B_eff
  Eigen::Matrix3d R_I_W_;
  Eigen::Vector3d p_I_W_;
  double speed_sigma_, yaw_sigma_;
  bool noiseless_;
  Random rng_;
};

}  // namespace fire_livwo
