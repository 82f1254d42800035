#pragma once
/// @file Decoders of the ROS1 messages real robots record, from their serialised bytes (as a
/// bag or a subscriber holds them) to the library's measurements, without ROS in the interface:
///
/// - LiDAR: sensor_msgs/PointCloud2 of any driver (per-point time from any common field and
///   unit, LidarCloudFormat) and livox_ros_driver/CustomMsg;
/// - radar: sensor_msgs/PointCloud2 and sensor_msgs/PointCloud (v1) to a PointCloudMessage,
///   whose fields radar/radar_cloud_decoder.hpp maps;
/// - camera: sensor_msgs/Image (mono8, rgb8, bgr8, rgba8, bgra8, mono16, Bayer) and
///   sensor_msgs/CompressedImage (JPEG, PNG);
/// - IMU: sensor_msgs/Imu, accelerometer in m/s² or g;
/// - wheel: nav_msgs/Odometry, geometry_msgs/TwistStamped, TwistWithCovarianceStamped, and a
///   left/right wheel-speed pair combined with the track width.
///
/// The bytes are untrusted: every length is checked against the message's layout before it is
/// decoded, cloud and image geometries are checked before a byte is read, and every failure
/// throws std::invalid_argument naming the message (`what`), the field and the value (strings
/// from the message escaped). Stamps: each result carries the message's header stamp (for a
/// CustomMsg its timebase); readers replace it as their clock settings say. Keys and defaults of
/// the options: docs/bags.md.

#include <cstddef>
#include <cstdint>
#include <string>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>
#include <fire_livwo/sensors/wheel_twist.hpp>

namespace fire_livwo {

// ---- LiDAR ----------------------------------------------------------------------------------

/// Unit of a per-point time field.
enum class PointTimeUnit { kAuto, kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };
/// What a per-point time counts from.
enum class PointTimeReference {
  kAuto,      ///< from the known-field table (LidarCloudFormat::time_field)
  kRelative,  ///< an offset from the scan's reference stamp (see ScanStampReference)
  kAbsolute   ///< an absolute time in the sensor's clock (the clock of header.stamp)
};
/// What a LiDAR cloud's header stamp marks.
enum class ScanStampReference {
  kStart,  ///< the scan start; relative point times count from it
  kEnd     ///< the scan end; relative point times count from the scan start, which is the
           ///< header stamp minus the largest relative time (scan_period_s without point times)
};

/// How a LiDAR cloud carries its per-point times and intensities.
struct LidarCloudFormat {
  /// "auto": the first known field present — `time` (float s, relative: Velodyne), `t` (uint32
  /// ns, relative: Ouster), `offset_time` (uint32 ns, relative: Livox), `timestamp` (float64,
  /// absolute: s for Hesai, ns for Livox — told apart by magnitude, > 1e12 means ns); none
  /// present gives every point offset 0. "none": ignore point times. Else a field name, read
  /// with time_unit and time_reference (both required then).
  std::string time_field = "auto";
  PointTimeUnit time_unit = PointTimeUnit::kAuto;                 ///< for a named field
  PointTimeReference time_reference = PointTimeReference::kAuto;  ///< for a named field
  /// "auto": `intensity`, else `reflectivity`, else 0; "none": 0; else a field name (required).
  std::string intensity_field = "auto";
  /// "auto": `ring`, else `line`, else 0; "none": 0; else a field name (required).
  std::string ring_field = "auto";
  ScanStampReference stamp = ScanStampReference::kStart;  ///< what header.stamp marks
  /// Scan length [s], used only for ScanStampReference::kEnd clouds without point times.
  double scan_period_s = 0.1;
};

/// A cloud → LidarScan. `cloud.t` is the scan's reference stamp as the reader resolved it
/// (`cloud.header_stamp` the stamp of absolute point times). The scan stamp is the scan start:
/// `cloud.t` for kStart, earlier for kEnd; when some point lies before it (a relative time < 0,
/// an absolute time before the stamp), the scan start moves to the earliest point, so that every
/// offset is ≥ 0. A `label` field (simulator ground truth) is read when present.
/// @throws std::invalid_argument naming `what` when the layout is inconsistent (point_step,
///         row_step, data size, a field outside point_step, an unknown datatype), x/y/z or a
///         named field is missing (the fields present listed), x/y/z are not float32/float64, a
///         time field is not numeric with a count ≥ 1, or a point time is not finite.
void decode_lidar_cloud(const PointCloudMessage& cloud, const LidarCloudFormat& format,
                        LidarScan& scan, const std::string& what = "LiDAR cloud");

/// A serialised livox_ros_driver/CustomMsg → LidarScan: stamp = timebase (ns; the header stamp
/// when timebase is 0), offsets = offset_time [ns], intensity = reflectivity, ring = line.
/// @throws std::invalid_argument naming `what` when the bytes are not such a message or
///         point_num disagrees with the points.
void decode_livox_custom_msg(const std::uint8_t* data, std::size_t size, LidarScan& scan,
                             const std::string& what = "livox_ros_driver/CustomMsg");

// ---- point clouds (radar, LiDAR) -------------------------------------------------------------

/// A serialised sensor_msgs/PointCloud2 → PointCloudMessage (every field kept; t = header_stamp).
/// @throws std::invalid_argument naming `what` when the bytes are not a PointCloud2.
PointCloudMessage decode_pointcloud2(const std::uint8_t* data, std::size_t size,
                                     const std::string& what = "sensor_msgs/PointCloud2");

/// A serialised sensor_msgs/PointCloud (v1) → PointCloudMessage with float32 fields x, y, z
/// and, for channel i, a float32 field named as the channel and the same values under the name
/// `channel<i>` (NTU4DRadLM's radar: Doppler in channel0, power in channel2).
/// @throws std::invalid_argument when the bytes are not a PointCloud, a channel's value count
/// differs from the point count, or a channel name repeats or is x, y, z or channel<i>.
PointCloudMessage decode_pointcloud_v1(const std::uint8_t* data, std::size_t size,
                                       const std::string& what = "sensor_msgs/PointCloud");

// ---- camera ---------------------------------------------------------------------------------

/// How images are delivered.
struct ImageDecodeOptions {
  bool grey = false;  ///< convert colour to mono8 (else colour stays rgb8 / bgr8)
  /// mono16 / 16UC1 pixel value that maps to 255 (v·255/mono16_max, rounded, clamped).
  double mono16_max = 65535.0;
};

/// A serialised sensor_msgs/Image → Image (padding removed; exposure 0). Encodings: mono8,
/// 8UC1, rgb8, bgr8, 8UC3, rgba8, bgra8 (alpha dropped), mono16, 16UC1 (scaled to 8 bit),
/// bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8 (demosaiced to bgr8).
/// @throws std::invalid_argument naming `what` for an unknown encoding (quoted escaped), a size
///         of 0 or above 65535, step < width × bytes per pixel, data ≠ step × height, a Bayer
///         image with an odd size, or bytes that are not an Image.
void decode_image(const std::uint8_t* data, std::size_t size, const ImageDecodeOptions& options,
                  Image& img, const std::string& what = "sensor_msgs/Image");

/// A serialised sensor_msgs/CompressedImage (JPEG or PNG, recognised by their signatures) →
/// Image (1 channel → mono8, 3 → bgr8, 4 → bgr8 without alpha, 16 bit scaled as mono16). The
/// size in the file header is checked (≤ 65535 per side, ≤ 64 Mpixel) before anything is decoded.
/// @throws std::invalid_argument naming `what` for another format, a damaged header or data
///         that do not decode.
void decode_compressed_image(const std::uint8_t* data, std::size_t size,
                             const ImageDecodeOptions& options, Image& img,
                             const std::string& what = "sensor_msgs/CompressedImage");

// ---- IMU ------------------------------------------------------------------------------------

/// Unit of an IMU's linear_acceleration.
enum class AccelerationUnit { kMps2, kG };

/// How an IMU reports.
struct ImuDecodeOptions {
  AccelerationUnit acc_unit = AccelerationUnit::kMps2;  ///< Livox's built-in IMU reports g
  double g_mps2 = 9.80665;  ///< one g [m/s²] (the standard gravity) for AccelerationUnit::kG
};

/// A serialised sensor_msgs/Imu → ImuSample (acc in m/s²).
/// @throws std::invalid_argument naming `what` when the bytes are not an Imu.
ImuSample decode_imu(const std::uint8_t* data, std::size_t size, const ImuDecodeOptions& options,
                     const std::string& what = "sensor_msgs/Imu");

// ---- wheel ----------------------------------------------------------------------------------

/// Message types that carry a wheel odometer's twist.
enum class WheelMessageType {
  kOdometry,                    ///< nav_msgs/Odometry: twist.twist (covariance[35] < 0: no yaw)
  kTwistStamped,                ///< geometry_msgs/TwistStamped: twist
  kTwistWithCovarianceStamped,  ///< geometry_msgs/TwistWithCovarianceStamped: twist.twist
};

/// A serialised twist message → WheelTwist: linear = v_W, angular.z = yaw rate (unless
/// `yaw_rate` is false, or an Odometry marks it unmeasured with twist.covariance[35] < 0).
/// @throws std::invalid_argument naming `what` when the bytes are not of that type or the
///         twist is not finite.
WheelTwist decode_wheel_twist(const std::uint8_t* data, std::size_t size, WheelMessageType type,
                              bool yaw_rate = true, const std::string& what = "wheel twist");

/// The forward speed [m/s] (twist.linear.x) and header stamp of one wheel's
/// geometry_msgs/TwistStamped (a left/right pair, e.g. MSC-RAD4R).
/// @throws as decode_wheel_twist().
WheelTwist decode_wheel_speed(const std::uint8_t* data, std::size_t size,
                              const std::string& what = "wheel speed");

/// The chassis twist of a differential (skid-steer) pair: v = (v_left + v_right)/2 forward,
/// yaw rate = (v_right − v_left)/track_width (z up, x forward, y left), at time t.
/// @throws std::invalid_argument when track_width_m is not > 0 or a speed is not finite.
WheelTwist combine_wheel_pair(double t, double v_left_mps, double v_right_mps,
                              double track_width_m);

// ---- other ----------------------------------------------------------------------------------

/// The stamp [s] of a serialised std_msgs/Header (a trigger topic).
/// @throws std::invalid_argument naming `what` when the bytes are not a Header.
double decode_header_stamp(const std::uint8_t* data, std::size_t size,
                           const std::string& what = "std_msgs/Header");

/// The value of a serialised std_msgs/Float64 (an exposure topic).
/// @throws std::invalid_argument naming `what` when the bytes are not a Float64.
double decode_float64(const std::uint8_t* data, std::size_t size,
                      const std::string& what = "std_msgs/Float64");

}  // namespace fire_livwo
