#pragma once
/// @file Calibration of a sensor rig: intrinsics, extrinsics to the IMU/body frame, noise.

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <fire_livwo/core/imu_sample.hpp>

namespace fire_livwo {

/// Pinhole camera with radial-tangential (plumb-bob) distortion k1, k2, p1, p2.
struct CameraIntrinsics {
  int width = 0;    ///< image columns [px]
  int height = 0;   ///< image rows [px]
  double fx = 0.0;  ///< focal length along u [px]
  double fy = 0.0;  ///< focal length along v [px]
  double cx = 0.0;  ///< principal point u [px]
  double cy = 0.0;  ///< principal point v [px]
  double k1 = 0.0;  ///< radial distortion r²
  double k2 = 0.0;  ///< radial distortion r⁴
  double p1 = 0.0;  ///< tangential distortion
  double p2 = 0.0;  ///< tangential distortion

  /// Distorted normalised coordinates of an undistorted normalised point (x, y) = (X/Z, Y/Z).
  [[nodiscard]] Eigen::Vector2d distort(const Eigen::Vector2d& xy) const {
    const double x = xy.x();
    const double y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
            y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
  }
  /// Pixel of a point in the camera frame C (z forward); the caller checks z > 0.
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p_C) const {
    const Eigen::Vector2d d = distort(Eigen::Vector2d(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
    return {fx * d.x() + cx, fy * d.y() + cy};
  }
  /// Undistorted normalised coordinates of a pixel (fixed-point iteration; fine for mild lenses).
  [[nodiscard]] Eigen::Vector2d unproject_normalised(const Eigen::Vector2d& uv) const {
    const Eigen::Vector2d xd((uv.x() - cx) / fx, (uv.y() - cy) / fy);
    Eigen::Vector2d xy = xd;
    for (int i = 0; i < 20; ++i) xy += xd - distort(xy);
    return xy;
  }
};

/// Sign convention of the Doppler values a radar driver publishes.
enum class DopplerSign {
  kRangeRate = 0,         ///< positive when the target recedes (a static point gives −u·v_R)
  kNegativeRangeRate = 1  ///< positive when the target approaches (paper eq. (8)'s sign)
};

/// Noise figures of the exteroceptive and wheel sensors (1σ values).
struct SensorNoise {
  double lidar_range_m = 0.02;         ///< LiDAR range noise [m]
  double lidar_bearing_rad = 8.7e-4;   ///< LiDAR bearing noise [rad] (0.05°)
  double radar_range_m = 0.05;         ///< radar range noise [m]
  double radar_azimuth_rad = 0.009;    ///< radar azimuth noise [rad]
  double radar_elevation_rad = 0.017;  ///< radar elevation noise [rad]
  double radar_doppler_mps = 0.05;     ///< radar Doppler noise [m/s]
  double wheel_speed_mps = 0.02;       ///< wheel forward-speed noise [m/s]
  double wheel_yaw_rate_radps = 0.01;  ///< wheel yaw-rate noise [rad/s]
  double camera_intensity = 2.0;       ///< image read noise [grey levels]
};

/// Everything a pipeline needs to know about a rig. Frames: I (IMU = body), L, R, C, W;
/// `T_A_B` maps coordinates in B into A.
struct Calibration {
  CameraIntrinsics camera;                                  ///< camera intrinsics
  Eigen::Isometry3d T_I_L = Eigen::Isometry3d::Identity();  ///< LiDAR → IMU
  Eigen::Isometry3d T_I_R = Eigen::Isometry3d::Identity();  ///< radar → IMU
  Eigen::Isometry3d T_I_C = Eigen::Isometry3d::Identity();  ///< camera → IMU
  Eigen::Matrix3d R_I_W = Eigen::Matrix3d::Identity();      ///< wheel frame → IMU rotation
  Eigen::Vector3d p_I_W = Eigen::Vector3d::Zero();          ///< wheel-frame origin in I [m]
  ImuNoise imu;                                             ///< IMU noise densities
  SensorNoise noise;                                        ///< other sensors' noise
  double gravity_mps2 = 9.81;                               ///< gravity magnitude [m/s²]
  double wheel_scale = 1.0;  ///< nominal wheel scale (measured = scale·true)
  DopplerSign doppler_sign = DopplerSign::kRangeRate;  ///< sign the radar driver publishes
  double lidar_rate_hz = 10.0;                         ///< LiDAR scan rate [Hz]
  double radar_rate_hz = 12.5;                         ///< radar scan rate [Hz]
  double camera_rate_hz = 10.0;                        ///< camera frame rate [Hz]
  double imu_rate_hz = 200.0;                          ///< IMU rate [Hz]
  double wheel_rate_hz = 50.0;                         ///< wheel odometry rate [Hz]
};

}  // namespace fire_livwo
