#pragma once
/// @file Configuration of the LiDAR-inertial odometry (LioOdometry), units in the key names.
///
/// Defaults follow FAST-LIO2 / VoxelMap where the paper is silent (REFERENCES.md): ≤ 4 iterations
/// converging at |δx| < 1e-3, LiDAR range σ 0.02 m and bearing σ 0.05°, a residual variance floor
/// of 0.001 m² (VoxelMap's `0.001 + σ²`), root voxel 0.5 m (paper §V-A). Keys and units are
/// listed in docs/lio.md.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/map/point_noise.hpp>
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

/// Everything LioOdometry needs besides the extrinsic T_I_L.
struct LioConfig {
  ImuNoise imu_noise;                 ///< IMU noise densities (usually from the calibration)
  ImuInitializerOptions initializer;  ///< static initialisation window and thresholds
  double imu_max_gap_s = 0.05;        ///< an IMU interval longer than this is reported as a gap (s)

  double min_range_m = 0.3;    ///< points closer than this to the LiDAR are dropped (m)
  double max_range_m = 100.0;  ///< points farther than this are dropped (m)
  /// Points with a lower intensity are dropped (counted as low intensity); 0 keeps all. Smoke
  /// and dust echoes are weak, so a floor removes many of them (and grazing wall returns too).
  double min_intensity = 0.0;
  double downsample_voxel_m = 0.2;  ///< edge of the downsampling grid cell (m), > 0
  int max_update_points = 1800;     ///< cap on points in the update (evenly spread), ≥ 1
  int min_scan_points = 30;         ///< fewer valid points: the scan is too sparse (no update)
  int min_matched_points = 20;      ///< fewer plane matches: no update

  IeskfOptions ieskf{4, 1.0e-3};  ///< iterations and convergence (FAST-LIO2: ≤ 4, 1e-3)
  LidarNoiseModel lidar_noise;    ///< range / bearing noise of the LiDAR points
  double residual_variance_floor_m2 = 1.0e-3;  ///< added to every point-to-plane σ² (m²)
  VoxelMapConfig map;                          ///< the VoxelMap (root voxel 0.5 m, paper §V-A)
  LioInitialSigmas initial;                    ///< prior at initialisation
  /// With a start pose (LioOdometry::set_initial_pose): take its roll and pitch too and start the
  /// accelerometer bias at the static residual ā − R_G_Iᵀ·(0, 0, g) — at rest a bias is
  /// indistinguishable from tilt, and a surveyed start attitude resolves it. False: roll and
  /// pitch from gravity, bias 0.
  bool use_initial_tilt = true;
  /// use_initial_tilt falls back to gravity when that residual exceeds this (m/s²): the given
  /// attitude then disagrees with the IMU.
  double max_initial_acc_bias_m_s2 = 0.3;

  /// Throws std::invalid_argument naming the key and the value (e.g.
  /// "LioConfig.downsample_voxel_m = -1: must be finite and > 0").
  void validate() const {
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    check(positive(imu_max_gap_s), "imu_max_gap_s", imu_max_gap_s, "must be finite and > 0");
    check(std::isfinite(min_range_m) && min_range_m >= 0.0, "min_range_m", min_range_m,
          "must be finite and >= 0");
    check(positive(max_range_m) && max_range_m > min_range_m, "max_range_m", max_range_m,
          "must be finite and > min_range_m");
    check(std::isfinite(min_intensity) && min_intensity >= 0.0, "min_intensity", min_intensity,
          "must be finite and >= 0");
    check(positive(downsample_voxel_m), "downsample_voxel_m", downsample_voxel_m,
          "must be finite and > 0");
    check(max_update_points >= 1, "max_update_points", max_update_points, "must be >= 1");
    check(min_scan_points >= 1, "min_scan_points", min_scan_points, "must be >= 1");
    check(min_matched_points >= 1, "min_matched_points", min_matched_points, "must be >= 1");
    check(std::isfinite(residual_variance_floor_m2) && residual_variance_floor_m2 >= 0.0,
          "residual_variance_floor_m2", residual_variance_floor_m2, "must be finite and >= 0");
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
      lidar_noise.validate();
      fire_livwo::validate(map);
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

}  // namespace fire_livwo
