#pragma once
/// @file Wheel odometry: the chassis velocity expressed in the wheel frame W.

#include <optional>

#include <Eigen/Core>

namespace fire_livwo {

/// A stamped wheel-odometry twist. A skid-steer odometer measures the forward speed; lateral and
/// vertical are reported as zero (the non-holonomic constraint of paper eq. (12)).
struct WheelTwist {
  double t = 0.0;                                 ///< stamp [s]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< velocity of W in W [m/s]
  std::optional<double> yaw_rate;                 ///< yaw rate about z_W [rad/s], if measured
};

}  // namespace fire_livwo
