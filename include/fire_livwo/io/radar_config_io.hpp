#pragma once
/// @file The radar front-end configuration file (YAML): where the radar is in a bag, how its
/// cloud's fields map, the scan filter and the ego-velocity estimator. Every section and key is
/// optional except `bag.radar_topic` and `fields.doppler`; unknown keys and impossible values are
/// errors naming the file, the key and the value. Keys, units and defaults: docs/radar.md.

#include <string>

#include <Eigen/Geometry>

#include <fire_livwo/core/imu_sample.hpp>

#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/radar/ego_velocity_estimator.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>
#include <fire_livwo/radar/radar_scan_filter.hpp>

namespace fire_livwo {

/// One radar's front end as configured.
struct RadarConfig {
  RadarBagOptions bag;             ///< section `bag`
  RadarFieldMapping fields;        ///< section `fields`
  RadarFilterConfig filter;        ///< section `filter`
  EgoVelocityConfig ego_velocity;  ///< section `ego_velocity`
  /// Section `extrinsic` (optional; the radar–inertial odometry needs it): radar → IMU,
  /// `R_I_R` (3 rows of 3, orthonormal, det +1) and `p_I_R_m` (radar origin in I).
  bool has_extrinsic = false;
  Eigen::Isometry3d T_I_R = Eigen::Isometry3d::Identity();  ///< radar → IMU
  /// Section `imu` (optional): the IMU's noise densities (keys as ImuNoise's members).
  ImuNoise imu;
  /// Section `odometry` (optional): what the odometry's radar channels take from this file —
  /// `doppler_sigma_mps`, the per-point Doppler σ floor [m/s], and `time_offset_s`, added to
  /// every scan stamp on top of bag.stamp_offset_s [s] (RadarChannelConfig's keys).
  double doppler_sigma_mps = 0.05;
  double time_offset_s = 0.0;  ///< see doppler_sigma_mps
};

/// Loads a radar configuration.
/// @throws std::runtime_error naming the path when the file cannot be read or is not YAML;
///         std::invalid_argument naming the file, the key and the value for a missing required
///         key, an unknown key or an impossible value.
RadarConfig load_radar_config(const std::string& path);

/// Parses a radar configuration held in a string (`source` names it in errors).
/// @throws as load_radar_config().
RadarConfig parse_radar_config(const std::string& yaml, const std::string& source);

}  // namespace fire_livwo
