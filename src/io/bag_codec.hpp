#pragma once
// The message codec of the ROS bags: ROS messages <-> fire_livwo measurements, stamps <-> ROS
// time, and the checked decoding of a bag's message (type, md5sum and serialised layout checked
// before ros::serialization runs). Layouts in bag_io.hpp. Private to the io module.

#include <cstddef>
#include <cstdint>
#include <string>

#include <nav_msgs/Odometry.h>
#include <rosbag/message_instance.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <boost/shared_ptr.hpp>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/sensors/measurement.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>

namespace fire_livwo::io_detail {

// ---- time -------------------------------------------------------------------------------------

/// The double nearest to a ROS time (one correctly rounded division, so that a stamp that is
/// an integer number of nanoseconds reads back exactly).
double to_seconds(const ros::Time& t);
/// Bag record time of a stamp: rosbag refuses times below ros::TIME_MIN (1 ns).
ros::Time bag_time(const ros::Time& stamp);
/// A ROS time in integer nanoseconds (the key of time-ordered maps).
long long time_key(const ros::Time& t);
/// Sibling topic holding the camera exposure: "/camera/image_raw" → "/camera/exposure".
std::string exposure_topic(const std::string& camera_topic);
/// The topic of a sensor.
const std::string& topic_of(const BagTopics& topics, SensorKind kind);

// ---- measurement -> message (the writer) ------------------------------------------------------
// Each @throws std::runtime_error for a stamp that cannot be a ROS time (negative, non-finite).

/// Velodyne-layout cloud (x y z intensity ring time; point_step 22).
sensor_msgs::PointCloud2 to_message(const LidarScan& scan);
/// Radar cloud (x y z doppler power; point_step 20).
sensor_msgs::PointCloud2 to_message(const RadarScan& scan);
/// sensor_msgs/Imu without orientation (orientation_covariance[0] = −1).
sensor_msgs::Imu to_message(const ImuSample& s);
/// sensor_msgs/Image (mono8, rgb8 or bgr8; the exposure goes to its own topic).
/// @throws std::runtime_error for an invalid Image.
sensor_msgs::Image to_message(const Image& img);
/// nav_msgs/Odometry carrying the twist only (twist.covariance[35] = −1: no yaw rate).
nav_msgs::Odometry to_message(const WheelTwist& w);

// ---- message -> measurement (the reader) ------------------------------------------------------

/// The message of `mi` when its type and md5sum are Msg's and its bytes walk Msg's layout; else
/// null with the reason in `why`. Never throws. Instantiated for std_msgs/Header, std_msgs/Float64,
/// sensor_msgs/Imu, sensor_msgs/PointCloud2, sensor_msgs/Image and nav_msgs/Odometry.
template <typename Msg>
boost::shared_ptr<Msg> instantiate(const rosbag::MessageInstance& mi, std::string& why);
/// The message serialised in `size` bytes at `data` when they walk Msg's layout exactly; else
/// null with the reason in `why`. Never throws. Instantiated for the types of instantiate().
template <typename Msg>
boost::shared_ptr<Msg> deserialize_checked(const std::uint8_t* data, std::size_t size,
                                           std::string& why);

/// IMU sample of a sensor_msgs/Imu (angular velocity, linear acceleration; the stamp).
ImuSample decode_imu(const sensor_msgs::Imu& msg);
/// LiDAR scan of a cloud of any layout (fields by name, see bag_io.hpp); false with the reason
/// in `why` when the cloud's geometry is inconsistent or x, y, z are missing.
bool decode_lidar(const sensor_msgs::PointCloud2& c, LidarScan& scan, std::string& why);
/// Radar scan of a cloud of any layout; false with the reason as for decode_lidar.
bool decode_radar(const sensor_msgs::PointCloud2& c, RadarScan& scan, std::string& why);
/// Image of a sensor_msgs/Image (padding removed; exposure left 0); false with the reason for an
/// unsupported encoding or inconsistent sizes.
bool decode_image(const sensor_msgs::Image& msg, Image& img, std::string& why);
/// A cloud with every field kept, as the driver published it (stamps t = header_stamp).
PointCloudMessage to_point_cloud_message(const sensor_msgs::PointCloud2& c);
/// The same, taking the message's buffers instead of copying them.
PointCloudMessage to_point_cloud_message(sensor_msgs::PointCloud2&& c);
/// Wheel twist of a nav_msgs/Odometry (twist.covariance[35] < 0: no yaw rate).
WheelTwist decode_wheel(const nav_msgs::Odometry& msg);

}  // namespace fire_livwo::io_detail
