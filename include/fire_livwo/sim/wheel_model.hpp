#pragma once
/// @file Wheel odometry model: forward speed of the wheel frame W at lever arm p_I_W, with scale
/// error, noise and slip zones; lateral and vertical reported as zero (non-holonomic).

#include <fire_livwo/sensors/wheel_twist.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>

namespace fire_livwo {

/// True velocity of the wheel frame in W: v_W = R_I_Wᵀ(R_G_Iᵀ v_G + ω_I × p_I_W)
/// (the quantity of the wheel residual, paper eq. (12)).
Eigen::Vector3d true_wheel_velocity(const TrajectoryState& x, const Eigen::Matrix3d& R_I_W,
                                    const Eigen::Vector3d& p_I_W);

/// Draws wheel twists. Measured forward speed = scale·(1 + slip)·v_x + noise; lateral = 0 except
/// inside a slip zone, where a skid velocity is reported; yaw rate = ω_z(W) + noise.
class WheelSimulator {
 public:
  /// Uses the scenario's wheel model, lever arm, slip zones and seed.
  explicit WheelSimulator(const Scenario& scenario);
  /// The twist at the true state `x`.
  WheelTwist measure(const TrajectoryState& x);
  /// Slip ratio in force at path position s (0 outside slip zones).
  [[nodiscard]] double slip_at(double s) const;

 private:
  WheelModel model_;
  std::vector<SlipZone> slip_;
  Eigen::Matrix3d R_I_W_;
  Eigen::Vector3d p_I_W_;
  double speed_sigma_, yaw_sigma_;
  bool noiseless_;
  Random rng_;
};

}  // namespace fire_livwo
