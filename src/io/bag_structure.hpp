#pragma once
// Structural checks of a ROS bag, made before librosbag-storage or ros::serialization trust a
// length or an offset in it: the file's records (check_bag_structure) and one message's
// serialised layout (Walker, walk<Msg>). Private to the io module.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>

namespace fire_livwo::io_detail {

/// Damaged messages found by the check: (topic, record time [ns]) → reason.
using DamagedMessages = std::map<std::pair<std::string, long long>, std::string>;

/// Checks a bag's structure. @throws std::runtime_error (naming the path) when librosbag-storage
/// could not read it safely; returns the individually damaged messages.
DamagedMessages check_bag_structure(const std::string& path);

/// Walks a ROS1 serialised message with bounds checks, so that a corrupted array length is
/// caught before ros::serialization resizes a vector to it (gigabytes, or bad_alloc).
class Walker {
 public:
  Walker(const std::uint8_t* data, std::size_t size) : p_(data), left_(size) {}
  bool skip(std::size_t n) {
    if (!ok_ || n > left_) return ok_ = false;
    p_ += n;
    left_ -= n;
    return true;
  }
  bool u32(std::uint32_t& v) {
    if (!ok_ || left_ < 4) return ok_ = false;
    std::memcpy(&v, p_, 4);
    return skip(4);
  }
  /// A length-prefixed array of `elem` bytes per element (strings: elem 1).
  bool array(std::size_t elem) {
    std::uint32_t n = 0;
    return u32(n) && skip(static_cast<std::size_t>(n) * elem);
  }
  bool header() { return skip(12) && array(1); }  // seq, stamp, frame_id
  [[nodiscard]] bool done() const { return ok_ && left_ == 0; }

 private:
  const std::uint8_t* p_;
  std::size_t left_;
  bool ok_ = true;
};

/// True when the walk over one message of type Msg stayed within its bytes.
template <typename Msg>
bool walk(Walker& w);
template <>
inline bool walk<std_msgs::Float64>(Walker& w) {
  return w.skip(8);
}
template <>
inline bool walk<std_msgs::Header>(Walker& w) {
  return w.header();
}
template <>
inline bool walk<sensor_msgs::Imu>(Walker& w) {
  return w.header() && w.skip(32 + 72 + 24 + 72 + 24 + 72);
}
template <>
inline bool walk<nav_msgs::Odometry>(Walker& w) {
  return w.header() && w.array(1) && w.skip(24 + 32 + 288) && w.skip(48 + 288);
}
template <>
inline bool walk<sensor_msgs::Image>(Walker& w) {
  return w.header() && w.skip(8) && w.array(1) && w.skip(1 + 4) && w.array(1);
}
template <>
inline bool walk<sensor_msgs::PointCloud2>(Walker& w) {
  std::uint32_t fields = 0;
  if (!(w.header() && w.skip(8) && w.u32(fields))) return false;
  for (std::uint32_t i = 0; i < fields; ++i) {
    if (!(w.array(1) && w.skip(4 + 1 + 4))) return false;
  }
  return w.skip(1 + 4 + 4) && w.array(1) && w.skip(1);
}

}  // namespace fire_livwo::io_detail
