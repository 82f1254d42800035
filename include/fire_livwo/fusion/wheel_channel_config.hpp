#pragma once
/// @file Configuration of the wheel channel (paper eq. (12)): noise per axis, the skid-steer
/// lateral inflation, timing, the innovation gate and the online lever arm / scale. Units in the
/// key names; docs/lio.md lists every key with its default.

#include <fire_livwo/core/detail/require.hpp>

#include <Eigen/Core>
#include <cmath>

namespace fire_livwo {

/// Everything the wheel channel needs besides the mounting (R_I_W, p_I_W, scale).
struct WheelChannelConfig {
  /// σ of the forward speed [m/s] (encoder quantisation and noise) ...
  double sigma_forward_mps = 0.02;
  /// ... plus this fraction of the speed (track slip, tyre deformation), in quadrature.
  double sigma_forward_relative = 0.02;
  double sigma_lateral_mps = 0.05;   ///< σ of the NHC's zero lateral velocity [m/s]
  double sigma_vertical_mps = 0.05;  ///< σ of the NHC's zero vertical velocity [m/s]
  /// Skid steering: a turning track slips sideways; the lateral σ grows by this times |yaw
  /// rate| in quadrature [m/s per rad/s].
  double lateral_sigma_per_yaw_rate = 0.1;
  /// Added to every twist stamp to put it on the IMU clock [s] (encoders often lag).
  double time_offset_s = 0.0;
  /// Twists farther apart than this are not interpolated to the frame end [s] ...
  double max_interpolation_gap_s = 0.1;
  /// ... and then the newest twist is used at its own stamp if it is at most this old [s].
  double max_age_s = 0.1;
  /// Innovation gate: the twist is dropped when its squared Mahalanobis distance (3 DoF,
  /// against the predicted covariance) exceeds this (16.27 = χ²₃ at 99.9 %: slip bursts).
  double gate_chi2 = 16.27;
  /// Let the NHC inform the heading (world yaw). Off by default: the LiDAR channel treats the
  /// heading as inherited from the map (lidar_channel.hpp, `map_error_correlated`) and gives no
  /// information along it, so a wheel that turns the heading toward the velocity direction is
  /// never pulled back — on the wheel_corridor clip the heading drifted 126 mrad in 36 m with
  /// it on, against < 1 mrad for LIO. The NHC keeps the velocity, tilt and calibration rows.
  bool inform_heading = false;
  /// Use the encoders' yaw rate against the gyro bias (off: a skid-steer robot's encoder yaw is
  /// off by tens of percent).
  bool use_yaw_rate = false;
  double sigma_yaw_rate_radps = 0.05;  ///< σ of the encoder yaw rate when used [rad/s]
  /// Estimate the lever arm p_I_W and the scale s_W online when the state carries them
  /// (ExtendState<NavState, p_I_W, s_W>); false keeps the calibration's values.
  bool estimate_calibration = true;
  double lever_arm_prior_sigma_m = 0.05;    ///< prior σ of p_I_W around the calibration [m]
  double scale_prior_sigma = 0.03;          ///< prior σ of s_W around the calibration
  double lever_arm_random_walk_m = 1.0e-4;  ///< random walk of p_I_W [m/√s]
  double scale_random_walk = 1.0e-4;        ///< random walk of s_W [1/√s]

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "WheelChannelConfig";
    const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    detail::require(pos(sigma_forward_mps), kOwner, "sigma_forward_mps", sigma_forward_mps,
                    "must be finite and > 0");
    detail::require(nonneg(sigma_forward_relative), kOwner, "sigma_forward_relative",
                    sigma_forward_relative, "must be finite and >= 0");
    detail::require(pos(sigma_lateral_mps), kOwner, "sigma_lateral_mps", sigma_lateral_mps,
                    "must be finite and > 0");
    detail::require(pos(sigma_vertical_mps), kOwner, "sigma_vertical_mps", sigma_vertical_mps,
                    "must be finite and > 0");
    detail::require(nonneg(lateral_sigma_per_yaw_rate), kOwner, "lateral_sigma_per_yaw_rate",
                    lateral_sigma_per_yaw_rate, "must be finite and >= 0");
    detail::require(std::isfinite(time_offset_s), kOwner, "time_offset_s", time_offset_s,
                    "must be finite");
    detail::require(pos(max_interpolation_gap_s), kOwner, "max_interpolation_gap_s",
                    max_interpolation_gap_s, "must be finite and > 0");
    detail::require(nonneg(max_age_s), kOwner, "max_age_s", max_age_s, "must be finite and >= 0");
    detail::require(pos(gate_chi2), kOwner, "gate_chi2", gate_chi2, "must be finite and > 0");
    detail::require(pos(sigma_yaw_rate_radps), kOwner, "sigma_yaw_rate_radps", sigma_yaw_rate_radps,
                    "must be finite and > 0");
    detail::require(pos(lever_arm_prior_sigma_m), kOwner, "lever_arm_prior_sigma_m",
                    lever_arm_prior_sigma_m, "must be finite and > 0");
    detail::require(pos(scale_prior_sigma), kOwner, "scale_prior_sigma", scale_prior_sigma,
                    "must be finite and > 0");
    detail::require(nonneg(lever_arm_random_walk_m), kOwner, "lever_arm_random_walk_m",
                    lever_arm_random_walk_m, "must be finite and >= 0");
    detail::require(nonneg(scale_random_walk), kOwner, "scale_random_walk", scale_random_walk,
                    "must be finite and >= 0");
  }
};

/// How the wheel is mounted (from the calibration): frames as in sensors/calibration.hpp.
struct WheelMounting {
  Eigen::Matrix3d R_I_W = Eigen::Matrix3d::Identity();  ///< wheel frame → IMU rotation
  Eigen::Vector3d p_I_W = Eigen::Vector3d::Zero();      ///< wheel-frame origin in I [m]
  double scale = 1.0;                                   ///< measured = scale · true
};

}  // namespace fire_livwo
