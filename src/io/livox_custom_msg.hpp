#pragma once
// livox_ros_driver/CustomMsg and CustomPoint without the Livox package: the message structs and
// their ROS1 serialization traits (datatype, md5sum, definition, (de)serialiser), so that bags
// recorded by Livox drivers are read like any other message. The md5sums are those ROS computes
// from the definition texts below (tests/io/test_message_decoders.cpp recomputes them with the
// genmsg algorithm). Private to the io module.
//
// Layout (livox_ros_driver msg/CustomMsg.msg, msg/CustomPoint.msg): header, uint64 timebase
// (time of the first point [ns]), uint32 point_num, uint8 lidar_id, uint8[3] rsvd,
// CustomPoint[] points; CustomPoint: uint32 offset_time [ns since timebase], float32 x y z [m],
// uint8 reflectivity, uint8 tag, uint8 line (19 bytes serialised).

#include <cstdint>
#include <string>
#include <vector>

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>
#include <boost/array.hpp>

#include "bag_structure.hpp"

namespace fire_livwo::io_detail::livox {

/// One point of a livox_ros_driver/CustomMsg.
struct CustomPoint {
  std::uint32_t offset_time = 0;  ///< [ns] since CustomMsg::timebase
  float x = 0.0f;                 ///< [m]
  float y = 0.0f;                 ///< [m]
  float z = 0.0f;                 ///< [m]
  std::uint8_t reflectivity = 0;  ///< 0..255
  std::uint8_t tag = 0;           ///< Livox return tag
  std::uint8_t line = 0;          ///< laser line
};

/// livox_ros_driver/CustomMsg.
struct CustomMsg {
  std_msgs::Header header;
  std::uint64_t timebase = 0;  ///< time of the first point [ns]
  std::uint32_t point_num = 0;
  std::uint8_t lidar_id = 0;
  boost::array<std::uint8_t, 3> rsvd{};
  std::vector<CustomPoint> points;
};

/// Serialised size of one CustomPoint.
constexpr std::size_t kCustomPointBytes = 4 + 12 + 3;

/// The definition texts, as the Livox package's .msg files (comments included: rosbag stores
/// the definition in the connection header; the md5sum ignores comments and spacing).
inline const char* custom_point_definition() {
  return "# Livox costom pointcloud format.\n"
         "\n"
         "uint32 offset_time      # offset time relative to the base time\n"
         "float32 x               # X axis, unit:m\n"
         "float32 y               # Y axis, unit:m\n"
         "float32 z               # Z axis, unit:m\n"
         "uint8 reflectivity      # reflectivity, 0~255\n"
         "uint8 tag               # livox tag\n"
         "uint8 line              # laser number in lidar\n";
}
inline const char* custom_msg_own_definition() {
  return "# Livox publish pointcloud msg format.\n"
         "\n"
         "Header header             # ROS standard message header\n"
         "uint64 timebase           # The time of first point\n"
         "uint32 point_num          # Total number of pointclouds\n"
         "uint8  lidar_id           # Lidar device id number\n"
         "uint8[3]  rsvd            # Reserved use\n"
         "CustomPoint[] points      # Pointcloud data\n";
}

}  // namespace fire_livwo::io_detail::livox

namespace ros {
namespace message_traits {

template <>
struct MD5Sum<fire_livwo::io_detail::livox::CustomPoint> {
  static const char* value() { return "109a3cc548bb1f96626be89a5008bd6d"; }
  static const char* value(const fire_livwo::io_detail::livox::CustomPoint&) { return value(); }
  static const uint64_t static_value1 = 0x109a3cc548bb1f96ULL;
  static const uint64_t static_value2 = 0x626be89a5008bd6dULL;
};
template <>
struct DataType<fire_livwo::io_detail::livox::CustomPoint> {
  static const char* value() { return "livox_ros_driver/CustomPoint"; }
  static const char* value(const fire_livwo::io_detail::livox::CustomPoint&) { return value(); }
};
template <>
struct Definition<fire_livwo::io_detail::livox::CustomPoint> {
  static const char* value() { return fire_livwo::io_detail::livox::custom_point_definition(); }
  static const char* value(const fire_livwo::io_detail::livox::CustomPoint&) { return value(); }
};
template <>
struct IsFixedSize<fire_livwo::io_detail::livox::CustomPoint> : TrueType {};
template <>
struct IsMessage<fire_livwo::io_detail::livox::CustomPoint> : TrueType {};

template <>
struct MD5Sum<fire_livwo::io_detail::livox::CustomMsg> {
  static const char* value() { return "e4d6829bdfe657cb6c21a746c86b21a6"; }
  static const char* value(const fire_livwo::io_detail::livox::CustomMsg&) { return value(); }
  static const uint64_t static_value1 = 0xe4d6829bdfe657cbULL;
  static const uint64_t static_value2 = 0x6c21a746c86b21a6ULL;
};
template <>
struct DataType<fire_livwo::io_detail::livox::CustomMsg> {
  static const char* value() { return "livox_ros_driver/CustomMsg"; }
  static const char* value(const fire_livwo::io_detail::livox::CustomMsg&) { return value(); }
};
template <>
struct Definition<fire_livwo::io_detail::livox::CustomMsg> {
  /// The full definition as genmsg writes it: the message, then each dependency after a line
  /// of '=' and "MSG: <type>".
  static const char* value() {
    static const std::string text =
        std::string(fire_livwo::io_detail::livox::custom_msg_own_definition()) +
        "\n================================================================================\n"
        "MSG: std_msgs/Header\n" +
        Definition<std_msgs::Header>::value() +
        "\n================================================================================\n"
        "MSG: livox_ros_driver/CustomPoint\n" +
        fire_livwo::io_detail::livox::custom_point_definition();
    return text.c_str();
  }
  static const char* value(const fire_livwo::io_detail::livox::CustomMsg&) { return value(); }
};
template <>
struct HasHeader<fire_livwo::io_detail::livox::CustomMsg> : TrueType {};
template <>
struct IsMessage<fire_livwo::io_detail::livox::CustomMsg> : TrueType {};

}  // namespace message_traits

namespace serialization {

template <>
struct Serializer<fire_livwo::io_detail::livox::CustomPoint> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.offset_time);
    stream.next(m.x);
    stream.next(m.y);
    stream.next(m.z);
    stream.next(m.reflectivity);
    stream.next(m.tag);
    stream.next(m.line);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

template <>
struct Serializer<fire_livwo::io_detail::livox::CustomMsg> {
  template <typename Stream, typename T>
  inline static void allInOne(Stream& stream, T m) {
    stream.next(m.header);
    stream.next(m.timebase);
    stream.next(m.point_num);
    stream.next(m.lidar_id);
    stream.next(m.rsvd);
    stream.next(m.points);
  }
  ROS_DECLARE_ALLINONE_SERIALIZER
};

}  // namespace serialization
}  // namespace ros

namespace fire_livwo::io_detail {

template <>
inline bool walk<livox::CustomMsg>(Walker& w) {
  return w.header() && w.skip(8 + 4 + 1 + 3) && w.array(livox::kCustomPointBytes);
}

}  // namespace fire_livwo::io_detail
