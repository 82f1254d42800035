#pragma once
/// @file One inertial measurement. Lives in core because the filter's process model consumes it;
/// the io/ and sim/ modules produce it.

#include <Eigen/Core>

namespace fire_livwo {

/// A stamped IMU sample in the IMU frame I (= body frame).
struct ImuSample {
  double t = 0.0;                               ///< stamp [s]
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();  ///< angular rate ω_m [rad/s]
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();   ///< specific force a_m [m/s²] (see ImuInitializer for g units)
};

/// Continuous-time IMU noise figures (spectral densities, as in a datasheet / Kalibr).
struct ImuNoise {
  double gyro_noise_density = 1.0e-3;      ///< σ_g [rad/s/√Hz]
  double acc_noise_density = 1.0e-2;       ///< σ_a [m/s²/√Hz]
  double gyro_bias_random_walk = 1.0e-5;   ///< σ_bg [rad/s²/√Hz]
  double acc_bias_random_walk = 1.0e-4;    ///< σ_ba [m/s³/√Hz]
};

}  // namespace fire_livwo
