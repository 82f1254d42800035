#pragma once
/// @file The configuration of a multi-sensor ROS1 bag (a preset, config/presets/*.yaml): per
/// sensor its topic, message type, field layout and clock. Read by SensorBagReader
/// (sensor_bag_reader.hpp). Every key, its unit and default: docs/bags.md. Strict YAML: an
/// unknown key, a missing required key or an impossible value is an error naming the file, the
/// key and the value.

#include <optional>
#include <string>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/io/message_decoders.hpp>
#include <fire_livwo/io/radar_config_io.hpp>

namespace fire_livwo {

/// Which time a sensor's measurements take.
enum class StampSource {
  kHeader,  ///< the message's header stamp (the sensor's clock; a CustomMsg's timebase)
  kRecord   ///< the bag's record time (the recording computer's clock)
};

/// A sensor's clock settings.
struct SensorClock {
  StampSource stamp = StampSource::kHeader;  ///< key `stamp`: header | record
  double time_offset_s = 0.0;                ///< key `time_offset_s`: added to every stamp [s]
};

/// Section `sensors.imu`.
struct ImuTopicConfig {
  std::string topic;              ///< sensor_msgs/Imu
  SensorClock clock;              ///< `stamp`, `time_offset_s`
  ImuDecodeOptions decode;        ///< `acc_unit` (m/s2 | g), `g_mps2`
  std::optional<ImuNoise> noise;  ///< sub-section `noise` (ImuNoise's keys)
};

/// Message types of a LiDAR topic. livox_ros_driver2/CustomMsg (Livox's driver for the HAP and
/// Mid-360) has the layout of livox_ros_driver/CustomMsg under another package, hence the same
/// md5sum (ROS1 hashes nested types by their md5sum, not their name): one decoder for both.
enum class LidarMessageType { kPointCloud2, kLivoxCustomMsg, kLivox2CustomMsg };

/// Section `sensors.lidar`.
struct LidarTopicConfig {
  std::string topic;
  LidarMessageType type = LidarMessageType::kPointCloud2;  ///< `type`
  SensorClock clock;                                       ///< `stamp`, `time_offset_s`
  LidarCloudFormat format;  ///< `time_field`, `time_unit`, `time_reference`, `intensity_field`,
                            ///< `ring_field`, `scan_stamp`, `scan_period_s` (PointCloud2 only)
};

/// Message types of a radar topic.
enum class RadarMessageType { kPointCloud2, kPointCloud };

/// Section `sensors.radar`: where the radar is and its front end, in the keys of the radar
/// configuration file (radar_config_io.hpp; `fields`, `filter`, `ego_velocity`, `odometry`,
/// `extrinsic`). `front_end.bag` holds `topic`, `trigger_topic`, `trigger_max_age_s` and
/// `time_offset_s` (as stamp_offset_s).
struct RadarTopicConfig {
  RadarMessageType type = RadarMessageType::kPointCloud2;  ///< `type`
  SensorClock clock;      ///< `stamp`, `time_offset_s` (also in front_end.bag.stamp_offset_s)
  RadarConfig front_end;  ///< the radar front end (topic, fields, filter, estimator, extrinsic)
  /// True when the section has an `odometry` sub-section: the odometry then takes the filter,
  /// estimator and Doppler noise from here (real radars); else from the calibration (the
  /// simulator's bags).
  bool odometry_from_preset = false;
};

/// Message types of a camera topic.
enum class CameraMessageType { kImage, kCompressedImage };

/// Section `sensors.camera`.
struct CameraTopicConfig {
  std::string topic;
  CameraMessageType type = CameraMessageType::kImage;  ///< `type`
  SensorClock clock;                                   ///< `stamp`, `time_offset_s`
  ImageDecodeOptions decode;                           ///< `grey`, `mono16_max`
  std::string exposure_topic;  ///< std_msgs/Float64 matched by record time; "" = none
};

/// Message types of a wheel odometer.
enum class WheelSource {
  kOdometry,                    ///< nav_msgs/Odometry on `topic`
  kTwistStamped,                ///< geometry_msgs/TwistStamped on `topic`
  kTwistWithCovarianceStamped,  ///< geometry_msgs/TwistWithCovarianceStamped on `topic`
  kLeftRight  ///< two geometry_msgs/TwistStamped (`left_topic`, `right_topic`), linear.x each
};

/// Section `sensors.wheel`.
struct WheelTopicConfig {
  WheelSource type = WheelSource::kOdometry;  ///< `type`
  std::string topic;                          ///< one-topic types
  std::string left_topic, right_topic;        ///< kLeftRight
  double track_width_m = 0.0;                 ///< kLeftRight: distance between the wheels [m]
  double pair_max_dt_s = 0.02;  ///< kLeftRight: largest stamp gap of a left/right pair [s]
  bool yaw_rate = true;         ///< one-topic types: read angular.z as the yaw rate
  SensorClock clock;            ///< `stamp`, `time_offset_s`
};

/// A whole preset.
struct SensorBagConfig {
  std::string source;  ///< the file (or name) it was read from, for messages
  std::string name;    ///< `name`: what the preset is for
  /// `calibration`: a calibration.yaml (relative to the preset's folder), `beside_bag` (the
  /// calibration.yaml in the bag's folder) or "" (none: the sensors' own sections).
  std::string calibration;
  double reorder_window_s = 1.0;  ///< `reorder_window_s`: out-of-order tolerance [s]
  std::optional<ImuTopicConfig> imu;
  std::optional<LidarTopicConfig> lidar;
  std::optional<RadarTopicConfig> radar;
  std::optional<CameraTopicConfig> camera;
  std::optional<WheelTopicConfig> wheel;
};

/// Loads a preset. @throws std::runtime_error naming the path when it cannot be read or is not
/// YAML; std::invalid_argument naming the file, the key and the value for an unknown key, a
/// missing required key or an impossible value.
SensorBagConfig load_sensor_bag_config(const std::string& path);

/// Parses a preset held in a string (`source` names it in errors). @throws as
/// load_sensor_bag_config().
SensorBagConfig parse_sensor_bag_config(const std::string& yaml, const std::string& source);

/// True when the YAML file at `path` is a preset (has a top-level `sensors` map) rather than a
/// radar configuration file. @throws std::runtime_error when it cannot be read or parsed.
bool is_sensor_bag_config(const std::string& path);

/// The preset of a radar configuration file (its radar and IMU topics; the IMU noise from its
/// `imu` section): what `--radar-config FILE` means.
SensorBagConfig sensor_bag_config_of(const RadarConfig& radar, const std::string& source);

}  // namespace fire_livwo
