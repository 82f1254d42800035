#pragma once
/// @file Configuration of the odometry (Odometry<State, Channels...>, LioOdometry), units in the
/// key names.
///
/// Defaults follow FAST-LIO2 / VoxelMap where the paper is silent (REFERENCES.md): ≤ 4 iterations
/// converging at |δx| < 1e-3, LiDAR range σ 0.02 m and bearing σ 0.05°, a residual variance floor
/// of 0.001 m² (VoxelMap's `0.001 + σ²`), root voxel 0.5 m (paper §V-A). Keys and units are
/// listed in docs/lio.md.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/fusion/lidar_channel_config.hpp>
#include <fire_livwo/fusion/mode_policy.hpp>
#include <fire_livwo/fusion/radar_channel_config.hpp>
#include <fire_livwo/fusion/tracking_monitor.hpp>
#include <fire_livwo/fusion/wheel_channel_config.hpp>
#include <fire_livwo/map/voxel_map_config.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace fire_livwo {

/// Prior standard deviations of the state at initialisation (tangent of eq. (2)).
struct LioInitialSigmas {
  double attitude_rad = 0.01;       ///< roll/pitch from gravity, yaw given (rad)
  double position_m = 0.01;         ///< start position (m)
  double velocity_mps = 0.01;       ///< at rest (m/s)
  double gyro_bias_rad_s = 1.0e-3;  ///< after averaging the static window (rad/s)
  double acc_bias_m_s2 = 0.05;      ///< not observable at rest (m/s²)
  double gravity_m_s2 = 1.0e-3;     ///< gravity vector in G (m/s²)
};

/// Everything the odometry needs besides the sensors' extrinsics.
struct LioConfig {
  ImuNoise imu_noise;                 ///< IMU noise densities (usually from the calibration)
  ImuInitializerOptions initializer;  ///< static initialisation window and thresholds
  double imu_max_gap_s = 0.05;        ///< an IMU interval longer than this is reported as a gap (s)

  LidarChannelConfig lidar;       ///< the LiDAR channel (filters, association, robust, degeneracy)
  WheelChannelConfig wheel;       ///< the wheel channel (odometries with one: LiwOdometry)
  RadarChannelConfig radar;       ///< the radar channels (RioOdometry, LivrOdometry)
  IeskfOptions ieskf{4, 1.0e-3};  ///< iterations and convergence (FAST-LIO2: ≤ 4, 1e-3)
  VoxelMapConfig map;             ///< the VoxelMap (root voxel 0.5 m, paper §V-A)
  LioInitialSigmas initial;       ///< prior at initialisation
  GeometricDegeneracyConfig detector;  ///< O_G / D_G of the geometric channels (eqs. 21–23)
  ModePolicyConfig policy;             ///< fusion mode and switching
  TrackingConfig tracking;             ///< tracking / degraded / lost
  /// With a start pose (set_initial_pose): take its roll and pitch too and start the
  /// accelerometer bias at the static residual ā − R_G_Iᵀ·(0, 0, g) — at rest a bias is
  /// indistinguishable from tilt, and a surveyed start attitude resolves it. False: roll and
  /// pitch from gravity, bias 0.
  bool use_initial_tilt = true;
  /// use_initial_tilt falls back to gravity when that residual exceeds this (m/s²): the given
  /// attitude then disagrees with the IMU.
  double max_initial_acc_bias_m_s2 = 0.3;

  /// Throws std::invalid_argument naming the key and the value (e.g.
  /// "LioConfig: LidarChannelConfig.downsample_voxel_m = -1: must be finite and > 0").
  void validate() const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    check(positive(imu_max_gap_s), "imu_max_gap_s", imu_max_gap_s, "must be finite and > 0");
    check(positive(imu_noise.gyro_noise_density), "imu_noise.gyro_noise_density",
          imu_noise.gyro_noise_density, "must be finite and > 0");
    check(positive(imu_noise.acc_noise_density), "imu_noise.acc_noise_density",
          imu_noise.acc_noise_density, "must be finite and > 0");
    check(positive(imu_noise.gyro_bias_random_walk), "imu_noise.gyro_bias_random_walk",
          imu_noise.gyro_bias_random_walk, "must be finite and > 0");
    check(positive(imu_noise.acc_bias_random_walk), "imu_noise.acc_bias_random_walk",
          imu_noise.acc_bias_random_walk, "must be finite and > 0");
    check(positive(max_initial_acc_bias_m_s2), "max_initial_acc_bias_m_s2",
          max_initial_acc_bias_m_s2, "must be finite and > 0");
    check(positive(initial.attitude_rad), "initial.attitude_rad", initial.attitude_rad,
          "must be finite and > 0");
    check(positive(initial.position_m), "initial.position_m", initial.position_m,
          "must be finite and > 0");
    check(positive(initial.velocity_mps), "initial.velocity_mps", initial.velocity_mps,
          "must be finite and > 0");
    check(positive(initial.gyro_bias_rad_s), "initial.gyro_bias_rad_s", initial.gyro_bias_rad_s,
          "must be finite and > 0");
    check(positive(initial.acc_bias_m_s2), "initial.acc_bias_m_s2", initial.acc_bias_m_s2,
          "must be finite and > 0");
    check(positive(initial.gravity_m_s2), "initial.gravity_m_s2", initial.gravity_m_s2,
          "must be finite and > 0");
    try {
      initializer.validate();
      ieskf.validate();
      lidar.validate();
      wheel.validate();
      radar.validate();
      fire_livwo::validate(map);
      detector.validate();
      policy.validate();
      tracking.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("LioConfig: ") + e.what());
    }
  }

 private:
  template <class V>
  static void check(bool ok, const char* key, const V& value, const char* requirement) {
    if (ok) return;
    std::ostringstream msg;
    msg << "LioConfig." << key << " = " << value << ": " << requirement;
    throw std::invalid_argument(msg.str());
  }
};

/// The odometry configuration under its general name.
using OdometryConfig = LioConfig;

}  // namespace fire_livwo
