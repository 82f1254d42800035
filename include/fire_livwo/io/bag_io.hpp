#pragma once
/// @file ROS1 bags of the five sensors (librosbag-storage; no ROS installation needed at run
/// time). Standard messages, so that ROS tools and other odometry systems replay them:
///
/// - ImuSample: sensor_msgs/Imu; angular_velocity, linear_acceleration (orientation unknown:
///   orientation_covariance[0] = −1).
/// - LidarScan: sensor_msgs/PointCloud2, Velodyne layout: float32 x, y, z, intensity, uint16
///   ring, float32 time (s since header.stamp = scan start); point_step 22.
/// - RadarScan: sensor_msgs/PointCloud2: float32 x, y, z, doppler (range rate, positive
///   receding), power; point_step 20.
/// - Image: sensor_msgs/Image, mono8 (rgb8, bgr8 also read); header.stamp = mid-exposure; the
///   exposure time goes to the sibling topic `<camera namespace>/exposure` (std_msgs/Float64,
///   same bag time).
/// - WheelTwist: nav_msgs/Odometry; twist.twist.linear = v_W, twist.twist.angular.z = yaw rate;
///   twist.covariance[35] < 0 marks "no yaw rate".
///
/// The reader accepts other PointCloud2 layouts by field name (any order, point_step with
/// padding, float32/float64/int/uint fields): a LiDAR cloud without `ring` gets ring 0, without
/// `time` (also accepted: `t`, `timestamp`, `offset_time` in ns for Livox) time offset 0; a
/// missing `intensity` (or `reflectivity`) gives 0; a radar cloud without `doppler` (also
/// `velocity`, `v_r`) gives 0 and without `power` (also `snr`, `rcs`, `intensity`) 0. Layouts in
/// docs/file_formats.md.
///
/// Topics are set by BagTopics; frame ids written: imu, lidar, radar, camera, wheel (child),
/// odom (parent of the wheel odometry). Stamps are rounded to 1 ns; a stamp that is a whole
/// number of nanoseconds reads back bit-exactly, and so do all float and double fields.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <fire_livwo/sensors/measurement.hpp>

namespace fire_livwo {

/// Topic names of the five sensors.
struct BagTopics {
  std::string imu = "/imu/data";             ///< sensor_msgs/Imu
  std::string lidar = "/lidar/points";       ///< sensor_msgs/PointCloud2 (Velodyne layout)
  std::string radar = "/radar/points";       ///< sensor_msgs/PointCloud2 (x y z doppler power)
  std::string camera = "/camera/image_raw";  ///< sensor_msgs/Image (mono8)
  std::string wheel = "/wheel/odom";         ///< nav_msgs/Odometry
};

/// Writes measurements into a new bag (an existing file is replaced). Messages go in the order
/// written; each message's bag time is its header stamp. Same input → byte-identical file.
class BagWriter {
 public:
  /// Opens `path` for writing (uncompressed, ROS bag format 2.0).
  /// @throws std::runtime_error naming the path when it cannot be created.
  explicit BagWriter(const std::string& path, BagTopics topics = {});
  /// Appends one measurement. @throws std::runtime_error after close(), or on a write error.
  void write(const Measurement& m);
  /// Finishes the bag (index, chunk info); idempotent. @throws std::runtime_error on failure.
  void close();
  /// Closes the bag if still open (errors are swallowed: call close() to see them).
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What a BagReader met besides good messages.
struct BagReadReport {
  std::size_t messages_read = 0;          ///< measurements returned by next()
  std::size_t skipped_unknown_topic = 0;  ///< messages on topics not in BagTopics (or wrong type)
  std::size_t skipped_malformed = 0;      ///< messages that failed to decode or validate
  std::size_t skipped_backwards = 0;      ///< stamped before the previous one of their topic, or
                                          ///< more than 1 s behind what was already returned
  std::vector<std::string> problems;  ///< the first few problems, each naming topic, stamp, reason
};

/// Reads the five sensors' topics of a bag in header-stamp order (ties: IMU, LiDAR, radar,
/// camera, wheel), re-sorting within a 1 s window so that recorded bags (a scan stored at its
/// end) come out ordered. Never crashes on a corrupt bag: the file's structure is checked with
/// bounds-checked reads before librosbag-storage reads it; a message that fails to decode, has
/// an inconsistent layout (point_step, data size, image step), a zero stamp recorded at a real
/// time, or goes backwards in time is skipped, counted and reported. NaN/Inf point coordinates
/// are data: they pass through unchanged.
class BagReader {
 public:
  /// Opens and indexes the bag.
  /// @throws std::runtime_error naming the path when the file cannot be opened, is not a ROS
  ///         bag 2.0, or its index or records are damaged (e.g. a truncated bag).
  explicit BagReader(const std::string& path, BagTopics topics = {});
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  /// The next measurement in time order; false at the end.
  bool next(Measurement& m);
  /// Counts and problems so far.
  [[nodiscard]] const BagReadReport& report() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  BagReadReport report_;
};

}  // namespace fire_livwo
