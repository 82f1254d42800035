#pragma once
/// @file Radar clouds (and the IMU) of a ROS1 bag as the driver published them: every field of
/// each sensor_msgs/PointCloud2 is kept (PointCloudMessage), so the per-sensor field mapping
/// (radar/radar_cloud_decoder.hpp) picks Doppler and power by name.
///
/// Scan stamps: by default the cloud's header.stamp. Drivers that leave it unset (the TI mmWave
/// driver: header.stamp = 0) publish a trigger message (std_msgs/Header) just before each scan;
/// with `trigger_topic` set, a cloud takes the header stamp of the newest unused trigger recorded
/// at most `trigger_max_age_s` before it (record times compare trigger and cloud; header stamps,
/// in the sensor's clock, give the stamp). `stamp_offset_s` is added to every stamp (e.g. half
/// the radar frame, to stamp the middle of the frame). A cloud without a usable stamp is skipped,
/// counted and reported, never placed at t = 0.
///
/// Messages come in bag record order. Damaged bags are checked as by BagReader (never a crash).

#include <cstddef>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>

namespace fire_livwo {

/// What RadarBagReader reads.
struct RadarBagOptions {
  std::string radar_topic = "/radar/points";  ///< sensor_msgs/PointCloud2
  std::string trigger_topic;                  ///< std_msgs/Header; "" = header stamps
  std::string imu_topic;                      ///< sensor_msgs/Imu; "" = no IMU
  double trigger_max_age_s = 0.2;             ///< trigger-to-cloud record-time limit [s]
  double stamp_offset_s = 0.0;                ///< added to every scan stamp [s]
};

/// Counts of a RadarBagReader.
struct RadarBagReport {
  std::size_t clouds = 0;             ///< clouds returned
  std::size_t imu = 0;                ///< IMU samples returned
  std::size_t triggers = 0;           ///< trigger messages seen
  std::size_t skipped_no_stamp = 0;   ///< clouds with a zero stamp and no usable trigger
  std::size_t skipped_malformed = 0;  ///< messages that did not decode
  std::vector<std::string> problems;  ///< the first few problems, naming topic and times
};

/// One item of the bag: an IMU sample or a radar cloud.
using RadarBagItem = std::variant<ImuSample, PointCloudMessage>;

/// Streams a bag's radar clouds and IMU samples (see the file comment).
class RadarBagReader {
 public:
  /// @throws std::runtime_error naming the path when the bag cannot be opened or read safely;
  ///         std::invalid_argument for an empty radar topic or a negative trigger age.
  RadarBagReader(const std::string& path, RadarBagOptions options);
  ~RadarBagReader();
  RadarBagReader(const RadarBagReader&) = delete;
  RadarBagReader& operator=(const RadarBagReader&) = delete;

  /// The next item in record order; false at the end.
  bool next(RadarBagItem& item);
  /// Counts and problems so far.
  [[nodiscard]] const RadarBagReport& report() const { return report_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RadarBagReport report_;
};

}  // namespace fire_livwo
