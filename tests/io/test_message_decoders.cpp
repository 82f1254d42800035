// The decoders of recorded ROS1 messages (io/message_decoders.hpp) on synthesised messages:
// every per-point time field and unit, the scan stamp at start or end, Livox CustomMsg (and its
// md5sum recomputed from the definition text with the genmsg algorithm), every image encoding,
// compressed images, g vs m/s², the wheel messages and a left/right pair; and malformed inputs
// (geometry, field types, truncated bytes) giving errors that name the field and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud.h>
#include <sensor_msgs/PointCloud2.h>
#include <boost/uuid/detail/md5.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fire_livwo/io/message_decoders.hpp>

#include "io/io_test_utils.hpp"
#include "livox_custom_msg.hpp"

namespace fire_livwo {
namespace {

using sensor_msgs::PointField;
using test::error_of;

template <typename Msg>
std::vector<std::uint8_t> bytes_of(const Msg& m) {
  std::vector<std::uint8_t> b(ros::serialization::serializationLength(m));
  ros::serialization::OStream out(b.data(), static_cast<std::uint32_t>(b.size()));
  ros::serialization::serialize(out, m);
  return b;
}

// ---- clouds -----------------------------------------------------------------------------------

struct FieldSpec {
  const char* name;
  std::uint32_t offset;
  std::uint8_t type;
};

/// A one-row cloud of `n` points of `step` bytes; `fill(i, bytes)` writes point i.
sensor_msgs::PointCloud2 make_cloud(double stamp, std::vector<FieldSpec> fields, std::uint32_t step,
                                    std::uint32_t n,
                                    const std::function<void(std::uint32_t, std::uint8_t*)>& fill) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp.fromSec(stamp);
  c.height = 1;
  c.width = n;
  for (const auto& f : fields) {
    PointField p;
    p.name = f.name;
    p.offset = f.offset;
    p.datatype = f.type;
    p.count = 1;
    c.fields.push_back(p);
  }
  c.point_step = step;
  c.row_step = step * n;
  c.data.assign(static_cast<std::size_t>(c.row_step), 0);
  for (std::uint32_t i = 0; i < n; ++i) fill(i, c.data.data() + static_cast<std::size_t>(i) * step);
  return c;
}

template <typename T>
void put(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

/// x y z float32 at 0, 4, 8 plus a time field at offset 12 of type T; point_step 12 + sizeof(T).
template <typename T>
sensor_msgs::PointCloud2 timed_cloud(double stamp, const char* time_name, std::uint8_t type,
                                     const std::vector<T>& times) {
  const auto step = static_cast<std::uint32_t>(12 + sizeof(T));
  return make_cloud(stamp,
                    {{"x", 0, PointField::FLOAT32},
                     {"y", 4, PointField::FLOAT32},
                     {"z", 8, PointField::FLOAT32},
                     {time_name, 12, type}},
                    step, static_cast<std::uint32_t>(times.size()),
                    [&](std::uint32_t i, std::uint8_t* p) {
                      put<float>(p, static_cast<float>(i) + 1.0f);
                      put<float>(p + 4, 2.0f);
                      put<float>(p + 8, -0.5f);
                      put<T>(p + 12, times[i]);
                    });
}

LidarScan lidar(const sensor_msgs::PointCloud2& c, const LidarCloudFormat& f = {}) {
  const auto b = bytes_of(c);
  PointCloudMessage m = decode_pointcloud2(b.data(), b.size());
  LidarScan scan;
  decode_lidar_cloud(m, f, scan, "test cloud");
  return scan;
}

std::string lidar_error(const sensor_msgs::PointCloud2& c, const LidarCloudFormat& f = {}) {
  return error_of<std::invalid_argument>([&] { lidar(c, f); });
}

TEST(LidarCloudDecoder, VelodyneTimeInSecondsIsCopiedBitForBit) {
  const std::vector<float> t{0.0f, 0.0123456f, 0.0999f};
  const LidarScan s = lidar(timed_cloud<float>(100.25, "time", PointField::FLOAT32, t));
  EXPECT_EQ(s.t, 100.25);
  ASSERT_EQ(s.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(s.points[i].time_offset, t[i]);
  EXPECT_EQ(s.points[1].p_L, Eigen::Vector3f(2.0f, 2.0f, -0.5f));
}

TEST(LidarCloudDecoder, OusterTInNanoseconds) {
  const LidarScan s =
      lidar(timed_cloud<std::uint32_t>(5.0, "t", PointField::UINT32, {0u, 50000000u, 99999999u}));
  EXPECT_EQ(s.t, 5.0);
  EXPECT_FLOAT_EQ(s.points[1].time_offset, 0.05f);
  EXPECT_FLOAT_EQ(s.points[2].time_offset, 0.099999999f);
}

TEST(LidarCloudDecoder, LivoxOffsetTimeInNanoseconds) {
  const LidarScan s = lidar(
      timed_cloud<std::uint32_t>(7.0, "offset_time", PointField::UINT32, {0u, 1000u, 20000000u}));
  EXPECT_FLOAT_EQ(s.points[1].time_offset, 1e-6f);
  EXPECT_FLOAT_EQ(s.points[2].time_offset, 0.02f);
}

TEST(LidarCloudDecoder, HesaiAbsoluteTimestampInSeconds) {
  const double t0 = 1700000000.0;
  const LidarScan s = lidar(
      timed_cloud<double>(t0, "timestamp", PointField::FLOAT64, {t0, t0 + 0.025, t0 + 0.0995}));
  EXPECT_EQ(s.t, t0);
  EXPECT_NEAR(s.points[1].time_offset, 0.025, 1e-6);
  EXPECT_NEAR(s.points[2].time_offset, 0.0995, 1e-6);
}

TEST(LidarCloudDecoder, LivoxAbsoluteTimestampInNanosecondsByMagnitude) {
  const double t0 = 1700000000.0;
  const double ns0 = t0 * 1e9;
  const LidarScan s =
      lidar(timed_cloud<double>(t0, "timestamp", PointField::FLOAT64, {ns0, ns0 + 3e7, ns0 + 9e7}));
  EXPECT_EQ(s.t, t0);
  EXPECT_NEAR(s.points[1].time_offset, 0.03, 1e-6);
  EXPECT_NEAR(s.points[2].time_offset, 0.09, 1e-6);
}

TEST(LidarCloudDecoder, NamedFieldWithUnitAndReference) {
  LidarCloudFormat f;
  f.time_field = "stamp_us";
  f.time_unit = PointTimeUnit::kMicroseconds;
  f.time_reference = PointTimeReference::kRelative;
  const LidarScan s =
      lidar(timed_cloud<float>(1.0, "stamp_us", PointField::FLOAT32, {0.0f, 500.0f, 80000.0f}), f);
  EXPECT_FLOAT_EQ(s.points[1].time_offset, 5e-4f);
  EXPECT_FLOAT_EQ(s.points[2].time_offset, 0.08f);
  f.time_unit = PointTimeUnit::kMilliseconds;
  const LidarScan ms =
      lidar(timed_cloud<float>(1.0, "stamp_us", PointField::FLOAT32, {0.0f, 5.0f, 80.0f}), f);
  EXPECT_FLOAT_EQ(ms.points[2].time_offset, 0.08f);
  f.time_unit = PointTimeUnit::kAuto;  // a named field needs its unit
  EXPECT_NE(lidar_error(timed_cloud<float>(1.0, "stamp_us", PointField::FLOAT32, {0.0f}), f)
                .find("unit and reference must be given"),
            std::string::npos);
}

TEST(LidarCloudDecoder, NoTimeFieldOrNoneGivesOffsetZero) {
  const LidarScan a = lidar(timed_cloud<float>(2.0, "other", PointField::FLOAT32, {0.5f, 0.7f}));
  EXPECT_EQ(a.t, 2.0);
  EXPECT_EQ(a.points[1].time_offset, 0.0f);
  LidarCloudFormat f;
  f.time_field = "none";
  const LidarScan b = lidar(timed_cloud<float>(2.0, "time", PointField::FLOAT32, {0.5f, 0.7f}), f);
  EXPECT_EQ(b.points[1].time_offset, 0.0f);
}

TEST(LidarCloudDecoder, ScanStampAtTheEnd) {
  LidarCloudFormat f;
  f.stamp = ScanStampReference::kEnd;
  // Relative times from the scan start, header at the end: the start is 10.1 − 0.1.
  const LidarScan s =
      lidar(timed_cloud<float>(10.1, "time", PointField::FLOAT32, {0.0f, 0.05f, 0.1f}), f);
  EXPECT_NEAR(s.t, 10.0, 1e-7);
  EXPECT_NEAR(s.points[2].time_offset, 0.1, 1e-7);
  // Relative times ≤ 0 counted back from the end: offsets become ≥ 0 from the earliest point.
  const LidarScan back =
      lidar(timed_cloud<float>(10.1, "time", PointField::FLOAT32, {-0.1f, -0.05f, 0.0f}), f);
  EXPECT_NEAR(back.t, 10.0, 1e-7);
  EXPECT_NEAR(back.points[0].time_offset, 0.0, 1e-7);
  EXPECT_NEAR(back.points[2].time_offset, 0.1, 1e-7);
  // Absolute times: the header stamp does not matter.
  const LidarScan abs =
      lidar(timed_cloud<double>(10.1, "timestamp", PointField::FLOAT64, {10.0, 10.05, 10.1}), f);
  EXPECT_NEAR(abs.t, 10.0, 1e-9);
  EXPECT_NEAR(abs.points[1].time_offset, 0.05, 1e-6);
  // Without point times: the scan period before the stamp.
  f.scan_period_s = 0.05;
  EXPECT_NEAR(lidar(timed_cloud<float>(10.1, "other", PointField::FLOAT32, {0.0f}), f).t, 10.05,
              1e-12);
}

TEST(LidarCloudDecoder, IntensityRingAndTheirSettings) {
  auto c = make_cloud(1.0,
                      {{"x", 0, PointField::FLOAT32},
                       {"y", 4, PointField::FLOAT32},
                       {"z", 8, PointField::FLOAT32},
                       {"reflectivity", 12, PointField::UINT16},
                       {"line", 14, PointField::UINT8}},
                      16, 2, [](std::uint32_t i, std::uint8_t* p) {
                        put<std::uint16_t>(p + 12, static_cast<std::uint16_t>(100 + i));
                        p[14] = static_cast<std::uint8_t>(5 + i);
                      });
  const LidarScan s = lidar(c);
  EXPECT_EQ(s.points[1].intensity, 101.0f);
  EXPECT_EQ(s.points[1].ring, 6);
  LidarCloudFormat none;
  none.intensity_field = "none";
  none.ring_field = "none";
  EXPECT_EQ(lidar(c, none).points[1].intensity, 0.0f);
  EXPECT_EQ(lidar(c, none).points[1].ring, 0);
  LidarCloudFormat named;
  named.intensity_field = "signal";
  const std::string e = lidar_error(c, named);
  EXPECT_NE(e.find("no intensity field 'signal' (the cloud has: x y z reflectivity line)"),
            std::string::npos)
      << e;
}

TEST(LidarCloudDecoder, MalformedCloudsGiveClearErrors) {
  auto good = timed_cloud<float>(1.0, "time", PointField::FLOAT32, {0.0f, 0.1f});
  {  // point_step smaller than the fields
    auto c = good;
    c.point_step = 12;
    c.row_step = 24;
    c.data.resize(24);
    const std::string e = lidar_error(c);
    EXPECT_NE(e.find("field 'time' (offset 12, 4 bytes) does not fit in point_step 12"),
              std::string::npos)
        << e;
  }
  {  // width × height × point_step ≠ data size
    auto c = good;
    c.width = 3;
    c.row_step = 48;
    const std::string e = lidar_error(c);
    EXPECT_NE(e.find("data holds 32 bytes, but row_step 48 x height 1 = 48"), std::string::npos)
        << e;
  }
  {  // wrong coordinate type
    auto c = good;
    c.fields[0].datatype = PointField::UINT8;
    const std::string e = lidar_error(c);
    EXPECT_NE(e.find("field 'x' has datatype uint8, expected float32 or float64"),
              std::string::npos)
        << e;
  }
  {  // unknown datatype code
    auto c = good;
    c.fields[3].datatype = 42;
    EXPECT_NE(lidar_error(c).find("field 'time' has unknown datatype 42"), std::string::npos);
  }
  {  // missing coordinate
    auto c = good;
    c.fields[2].name = "q";
    EXPECT_NE(lidar_error(c).find("no coordinate field 'z' (the cloud has: x y q time)"),
              std::string::npos);
  }
  {  // non-finite time
    auto c = timed_cloud<float>(1.0, "time", PointField::FLOAT32, {0.0f, NAN});
    EXPECT_NE(lidar_error(c).find("point 1: time field 'time' = nan"), std::string::npos);
  }
  {  // truncated bytes: every prefix refused, never a crash
    const auto b = bytes_of(good);
    for (std::size_t n = 0; n < b.size(); ++n) {
      const std::string e =
          error_of<std::invalid_argument>([&] { decode_pointcloud2(b.data(), n, "cut"); });
      ASSERT_NE(e.find("do not match the message layout"), std::string::npos) << n << ": " << e;
    }
  }
  {  // escaped names in errors
    auto c = good;
    c.fields[0].name = std::string("x\n\x01", 3);
    EXPECT_NE(lidar_error(c).find("x\\x0a\\x01"), std::string::npos);
  }
}

// ---- Livox CustomMsg ----------------------------------------------------------------------------

io_detail::livox::CustomMsg livox_msg() {
  io_detail::livox::CustomMsg m;
  m.header.stamp.fromSec(3.0);
  m.timebase = 1700000000123456789ull;
  for (std::uint32_t i = 0; i < 4; ++i) {
    io_detail::livox::CustomPoint p;
    p.offset_time = i * 25000000u;
    p.x = 1.0f + static_cast<float>(i);
    p.y = -2.0f;
    p.z = 0.25f;
    p.reflectivity = static_cast<std::uint8_t>(10 * i);
    p.tag = 0x10;
    p.line = static_cast<std::uint8_t>(i % 6);
    m.points.push_back(p);
  }
  m.point_num = 4;
  return m;
}

TEST(LivoxCustomMsg, DecodesTimebaseOffsetsReflectivityAndLine) {
  const auto b = bytes_of(livox_msg());
  EXPECT_EQ(b.size(), 4 + 8 + 4 + 0 + 8 + 4 + 1 + 3 + 4 + 4 * 19u);  // header: seq, stamp, ""
  LidarScan s;
  decode_livox_custom_msg(b.data(), b.size(), s);
  EXPECT_EQ(s.t, 1700000000123456789.0 / 1e9);
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_FLOAT_EQ(s.points[2].time_offset, 0.05f);
  EXPECT_EQ(s.points[3].p_L, Eigen::Vector3f(4.0f, -2.0f, 0.25f));
  EXPECT_EQ(s.points[3].intensity, 30.0f);
  EXPECT_EQ(s.points[3].ring, 3);
  auto zero = livox_msg();
  zero.timebase = 0;  // falls back to the header stamp
  const auto bz = bytes_of(zero);
  decode_livox_custom_msg(bz.data(), bz.size(), s);
  EXPECT_EQ(s.t, 3.0);
}

TEST(LivoxCustomMsg, MalformedMessages) {
  auto m = livox_msg();
  m.point_num = 5;
  const auto b = bytes_of(m);
  LidarScan s;
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_livox_custom_msg(b.data(), b.size(), s);
            }).find("point_num 5 but 4 points"),
            std::string::npos);
  const auto good = bytes_of(livox_msg());
  for (std::size_t n = 0; n < good.size(); ++n) {
    ASSERT_NE(error_of<std::invalid_argument>([&] { decode_livox_custom_msg(good.data(), n, s); }),
              "");
  }
  auto huge = good;  // a point count far beyond the bytes
  const std::size_t count_at = 4 + 8 + 4 + 8 + 4 + 1 + 3;
  huge[count_at + 3] = 0x7f;
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_livox_custom_msg(huge.data(), huge.size(), s);
            }).find("do not match the message layout"),
            std::string::npos);
}

/// ROS's md5sum of a message from its full definition (genmsg's algorithm: comments and blank
/// lines dropped, constants first, a nested type's name replaced by its own md5sum).
class RosMd5 {
 public:
  explicit RosMd5(const std::string& full, const std::string& package) : package_(package) {
    std::stringstream in(full);
    std::string line, current = "<main>";
    while (std::getline(in, line)) {
      if (line.rfind("====", 0) == 0) continue;
      if (line.rfind("MSG: ", 0) == 0) {
        current = line.substr(5);
        continue;
      }
      texts_[current] += line + "\n";
    }
  }
  std::string of_main() { return md5_of_text(texts_.at("<main>"), package_); }
  static std::string hex(const std::string& s) {
    boost::uuids::detail::md5 h;
    h.process_bytes(s.data(), s.size());
    boost::uuids::detail::md5::digest_type d;
    h.get_digest(d);
    char out[33];
    for (int i = 0; i < 4; ++i) std::snprintf(out + 8 * i, 9, "%08x", d[i]);
    return out;
  }

 private:
  /// `package`: the package of the message whose text this is (relative type names).
  std::string md5_of_text(const std::string& text, const std::string& package) {
    static const char* const kBuiltin[] = {
        "bool",   "int8",    "uint8",   "int16",  "uint16", "int32",    "uint32", "int64",
        "uint64", "float32", "float64", "string", "time",   "duration", "char",   "byte"};
    std::vector<std::string> constants, fields;
    std::stringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      line = line.substr(0, line.find('#'));
      std::stringstream words(line);
      std::string type, name;
      if (!(words >> type)) continue;
      std::string rest;
      std::getline(words, rest);
      rest.erase(0, rest.find_first_not_of(" \t"));
      rest.erase(rest.find_last_not_of(" \t\r") + 1);
      if (rest.find('=') != std::string::npos) {  // constant: "type NAME=value"
        const auto eq = rest.find('=');
        std::string n = rest.substr(0, eq), v = rest.substr(eq + 1);
        n.erase(n.find_last_not_of(" \t") + 1);
        v.erase(0, v.find_first_not_of(" \t"));
        constants.push_back(type + " " + n + "=" + v);
        continue;
      }
      const std::string base = type.substr(0, type.find('['));
      bool builtin = false;
      for (const char* b : kBuiltin) builtin = builtin || base == b;
      if (builtin) {
        fields.push_back(type + " " + rest);
      } else {
        const std::string full = base == "Header"                      ? "std_msgs/Header"
                                 : base.find('/') == std::string::npos ? package + "/" + base
                                                                       : base;
        const auto it = texts_.find(full);
        if (it == texts_.end()) throw std::runtime_error("no definition of " + full);
        fields.push_back(md5_of_text(it->second, full.substr(0, full.find('/'))) + " " + rest);
      }
    }
    std::string joined;
    for (const auto& c : constants) joined += (joined.empty() ? "" : "\n") + c;
    for (const auto& f : fields) joined += (joined.empty() ? "" : "\n") + f;
    return hex(joined);
  }

  std::string package_;
  std::map<std::string, std::string> texts_;
};

TEST(LivoxCustomMsg, Md5SumIsTheOneRosComputesFromTheDefinition) {
  ASSERT_EQ(RosMd5::hex(""), "d41d8cd98f00b204e9800998ecf8427e");  // the helper itself
  // The algorithm reproduces the md5sums ROS generated for messages with nested types.
  EXPECT_EQ(
      RosMd5(ros::message_traits::definition<sensor_msgs::PointCloud2>(), "sensor_msgs").of_main(),
      ros::message_traits::md5sum<sensor_msgs::PointCloud2>());
  EXPECT_EQ(RosMd5(ros::message_traits::definition<nav_msgs::Odometry>(), "nav_msgs").of_main(),
            ros::message_traits::md5sum<nav_msgs::Odometry>());
  using io_detail::livox::CustomMsg;
  using io_detail::livox::CustomPoint;
  EXPECT_EQ(RosMd5(ros::message_traits::definition<CustomMsg>(), "livox_ros_driver").of_main(),
            ros::message_traits::md5sum<CustomMsg>());
  EXPECT_EQ(RosMd5(ros::message_traits::definition<CustomPoint>(), "livox_ros_driver").of_main(),
            ros::message_traits::md5sum<CustomPoint>());
  EXPECT_STREQ(ros::message_traits::datatype<CustomMsg>(), "livox_ros_driver/CustomMsg");
}

// ---- PointCloud v1 --------------------------------------------------------------------------

TEST(PointCloudV1, ChannelsBecomeFieldsByNameAndIndex) {
  sensor_msgs::PointCloud c;
  c.header.stamp.fromSec(4.5);
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::Point32 p;
    p.x = static_cast<float>(i);
    p.y = 1.0f;
    p.z = 2.0f;
    c.points.push_back(p);
  }
  c.channels.resize(3);
  c.channels[0].name = "Doppler";
  c.channels[1].name = "Range";
  c.channels[2].name = "Power";
  for (auto& ch : c.channels) ch.values = {0.1f, -0.2f, 0.3f};
  c.channels[2].values = {10.0f, 20.0f, 30.0f};
  const auto b = bytes_of(c);
  const PointCloudMessage m = decode_pointcloud_v1(b.data(), b.size());
  EXPECT_EQ(m.t, 4.5);
  EXPECT_EQ(m.size(), 3u);
  EXPECT_EQ(m.layout_problem(), "");
  EXPECT_FLOAT_EQ(static_cast<float>(m.value(m.point(1), *m.field("Doppler"))), -0.2f);
  EXPECT_FLOAT_EQ(static_cast<float>(m.value(m.point(1), *m.field("channel0"))), -0.2f);
  EXPECT_FLOAT_EQ(static_cast<float>(m.value(m.point(2), *m.field("channel2"))), 30.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(m.value(m.point(2), *m.field("x"))), 2.0f);
  c.channels[1].values.pop_back();
  const auto bad = bytes_of(c);
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_pointcloud_v1(bad.data(), bad.size());
            }).find("channel 'Range' holds 2 values for 3 points"),
            std::string::npos);
}

// ---- images -----------------------------------------------------------------------------------

sensor_msgs::Image make_image(
    const std::string& encoding, std::uint32_t w, std::uint32_t h, std::uint32_t bpp,
    std::uint32_t padding,
    const std::function<std::uint8_t(std::uint32_t, std::uint32_t, std::uint32_t)>& byte) {
  sensor_msgs::Image m;
  m.header.stamp.fromSec(8.0);
  m.encoding = encoding;
  m.width = w;
  m.height = h;
  m.step = w * bpp + padding;
  m.data.assign(static_cast<std::size_t>(m.step) * h, 0xee);
  for (std::uint32_t r = 0; r < h; ++r) {
    for (std::uint32_t c = 0; c < w * bpp; ++c) m.data[r * m.step + c] = byte(r, c / bpp, c % bpp);
  }
  return m;
}

Image decode(const sensor_msgs::Image& m, ImageDecodeOptions o = {}) {
  const auto b = bytes_of(m);
  Image img;
  decode_image(b.data(), b.size(), o, img, "test image");
  return img;
}

std::string image_error(const sensor_msgs::Image& m) {
  return error_of<std::invalid_argument>([&] { decode(m); });
}

TEST(ImageDecoder, EightBitEncodingsKeepColourAndDropPadding) {
  auto pix = [](std::uint32_t r, std::uint32_t c, std::uint32_t k) {
    return static_cast<std::uint8_t>(10 * r + 3 * c + k);
  };
  const Image mono = decode(make_image("mono8", 5, 3, 1, 3, pix));
  EXPECT_EQ(mono.format, PixelFormat::kMono8);
  EXPECT_EQ(mono.t, 8.0);
  EXPECT_TRUE(mono.valid());
  EXPECT_EQ(mono.at(2, 4), 32);
  const Image rgb = decode(make_image("rgb8", 4, 2, 3, 2, pix));
  EXPECT_EQ(rgb.format, PixelFormat::kRgb8);
  EXPECT_EQ(rgb.data[(1 * 4 + 2) * 3 + 1], 10 + 6 + 1);
  const Image bgr = decode(make_image("bgr8", 4, 2, 3, 0, pix));
  EXPECT_EQ(bgr.format, PixelFormat::kBgr8);
  const Image bgra = decode(make_image("bgra8", 4, 2, 4, 0, pix));
  EXPECT_EQ(bgra.format, PixelFormat::kBgr8);
  EXPECT_EQ(bgra.data.size(), 4u * 2u * 3u);
  EXPECT_EQ(bgra.data[3 * 3 + 2], 9 + 2);  // alpha dropped
  ImageDecodeOptions grey;
  grey.grey = true;
  const Image g =
      decode(make_image("rgb8", 4, 2, 3, 0,
                        [](auto, auto, std::uint32_t k) {
                          return static_cast<std::uint8_t>(k == 0 ? 200 : k == 1 ? 100 : 50);
                        }),
             grey);
  EXPECT_EQ(g.format, PixelFormat::kMono8);
  EXPECT_NEAR(g.at(1, 1), 0.299 * 200 + 0.587 * 100 + 0.114 * 50, 1.0);
}

TEST(ImageDecoder, Mono16IsScaledAndByteOrderHonoured) {
  auto m = make_image("mono16", 3, 2, 2, 0, [](std::uint32_t, std::uint32_t c, std::uint32_t k) {
    const std::uint16_t v = c == 0 ? 0 : c == 1 ? 32768 : 65535;
    return static_cast<std::uint8_t>(k == 0 ? v & 0xff : v >> 8);  // little-endian
  });
  Image img = decode(m);
  EXPECT_EQ(img.format, PixelFormat::kMono8);
  EXPECT_EQ(img.at(1, 0), 0);
  EXPECT_EQ(img.at(1, 1), 128);
  EXPECT_EQ(img.at(1, 2), 255);
  ImageDecodeOptions twelve_bit;
  twelve_bit.mono16_max = 4095.0;
  EXPECT_EQ(decode(m, twelve_bit).at(0, 1), 255);  // clamped
  m.is_bigendian = 1;
  m.encoding = "16UC1";
  img = decode(m);
  EXPECT_EQ(img.at(0, 1), static_cast<std::uint8_t>(std::lround(128.0 * 255.0 / 65535.0)));
}

TEST(ImageDecoder, BayerPatternsDemosaicToTheRightColours) {
  // A uniform colour (R 200, G 100, B 50) mosaiced with each pattern must come back as that
  // colour in the interior, in BGR order.
  const std::map<std::string, std::string> patterns{{"bayer_rggb8", "RGGB"},
                                                    {"bayer_bggr8", "BGGR"},
                                                    {"bayer_gbrg8", "GBRG"},
                                                    {"bayer_grbg8", "GRBG"}};
  for (const auto& [encoding, pattern] : patterns) {
    SCOPED_TRACE(encoding);
    const auto m = make_image(encoding, 8, 6, 1, 0, [&](std::uint32_t r, std::uint32_t c, auto) {
      const char ch = pattern[(r % 2) * 2 + (c % 2)];
      return static_cast<std::uint8_t>(ch == 'R' ? 200 : ch == 'G' ? 100 : 50);
    });
    const Image img = decode(m);
    ASSERT_EQ(img.format, PixelFormat::kBgr8);
    const std::size_t at = (3 * 8 + 4) * 3;
    EXPECT_NEAR(img.data[at + 0], 50, 2);
    EXPECT_NEAR(img.data[at + 1], 100, 2);
    EXPECT_NEAR(img.data[at + 2], 200, 2);
  }
  EXPECT_NE(image_error(make_image("bayer_rggb8", 7, 6, 1, 0, [](auto, auto, auto) { return 0; }))
                .find("must be even"),
            std::string::npos);
}

TEST(ImageDecoder, MalformedImages) {
  auto zero = [](auto, auto, auto) { return std::uint8_t{0}; };
  EXPECT_NE(image_error(make_image("yuv422\x01", 2, 2, 2, 0, zero))
                .find("unsupported image encoding 'yuv422\\x01'"),
            std::string::npos);
  auto m = make_image("rgb8", 4, 2, 3, 0, zero);
  m.step = 11;  // < 4 × 3
  m.data.resize(22);
  EXPECT_NE(image_error(m).find("step ≥ 12"), std::string::npos);
  m = make_image("mono8", 4, 2, 1, 0, zero);
  m.data.pop_back();
  EXPECT_NE(image_error(m).find("image data holds 7 bytes for step 4 × height 2"),
            std::string::npos);
  m = make_image("mono8", 1, 1, 1, 0, zero);
  m.width = 70000;
  EXPECT_NE(image_error(m).find("image size 70000×1"), std::string::npos);
  const auto b = bytes_of(make_image("mono8", 4, 2, 1, 0, zero));
  Image img;
  for (std::size_t n = 0; n < b.size(); ++n) {
    ASSERT_NE(error_of<std::invalid_argument>([&] { decode_image(b.data(), n, {}, img); }), "");
  }
}

TEST(CompressedImageDecoder, JpegAndPng) {
  cv::Mat colour(24, 32, CV_8UC3, cv::Scalar(40, 120, 220));
  cv::Mat grey(24, 32, CV_8UC1, cv::Scalar(77));
  sensor_msgs::CompressedImage m;
  m.header.stamp.fromSec(9.5);
  m.format = "bgr8; png compressed bgr8";
  cv::imencode(".png", colour, m.data);
  auto b = bytes_of(m);
  Image img;
  decode_compressed_image(b.data(), b.size(), {}, img);
  EXPECT_EQ(img.t, 9.5);
  EXPECT_EQ(img.width, 32);
  EXPECT_EQ(img.height, 24);
  EXPECT_EQ(img.format, PixelFormat::kBgr8);
  EXPECT_EQ(img.data[0], 40);
  EXPECT_EQ(img.data[2], 220);
  m.format = "jpeg";
  cv::imencode(".jpg", grey, m.data);
  b = bytes_of(m);
  decode_compressed_image(b.data(), b.size(), {}, img);
  EXPECT_EQ(img.format, PixelFormat::kMono8);
  EXPECT_NEAR(img.at(10, 10), 77, 2);
  cv::Mat deep(8, 8, CV_16UC1, cv::Scalar(65535));
  cv::imencode(".png", deep, m.data);
  b = bytes_of(m);
  decode_compressed_image(b.data(), b.size(), {}, img);
  EXPECT_EQ(img.format, PixelFormat::kMono8);
  EXPECT_EQ(img.at(3, 3), 255);
}

TEST(CompressedImageDecoder, HostileHeadersAreRefusedBeforeDecoding) {
  sensor_msgs::CompressedImage m;
  m.format = "bmp";
  m.data = {'B', 'M', 0, 0};
  auto err = [&] {
    const auto b = bytes_of(m);
    Image img;
    return error_of<std::invalid_argument>(
        [&] { decode_compressed_image(b.data(), b.size(), {}, img); });
  };
  EXPECT_NE(err().find("neither JPEG nor PNG (first bytes BM\\x00\\x00)"), std::string::npos);
  cv::Mat small(4, 4, CV_8UC1, cv::Scalar(1));
  cv::imencode(".png", small, m.data);
  m.data[16] = 0x00, m.data[17] = 0x10;  // width 1 Mi
  m.data[18] = m.data[19] = 0;
  EXPECT_NE(err().find("compressed image size 1048576×4"), std::string::npos) << err();
  cv::imencode(".png", small, m.data);
  m.data.resize(m.data.size() / 2);  // truncated payload
  EXPECT_NE(err().find("does not decode"), std::string::npos) << err();
  m.data = {0xff, 0xd8, 0xff, 0xda, 0, 2};
  EXPECT_NE(err().find("JPEG without a frame header"), std::string::npos) << err();
}

// ---- IMU and wheel ----------------------------------------------------------------------------

TEST(ImuDecoder, AccelerationInGOrMetresPerSecondSquared) {
  sensor_msgs::Imu m;
  m.header.stamp.fromSec(12.0);
  m.angular_velocity.z = 0.5;
  m.linear_acceleration.x = 0.01;
  m.linear_acceleration.z = 1.0;
  const auto b = bytes_of(m);
  const ImuSample si = decode_imu(b.data(), b.size(), {});
  EXPECT_EQ(si.t, 12.0);
  EXPECT_EQ(si.acc.z(), 1.0);
  EXPECT_EQ(si.gyro.z(), 0.5);
  ImuDecodeOptions g;
  g.acc_unit = AccelerationUnit::kG;
  const ImuSample sg = decode_imu(b.data(), b.size(), g);
  EXPECT_DOUBLE_EQ(sg.acc.z(), 9.80665);
  EXPECT_DOUBLE_EQ(sg.acc.x(), 0.0980665);
  EXPECT_EQ(sg.gyro.z(), 0.5);  // the gyro is not scaled
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_imu(b.data(), b.size() - 1, {}, "imu");
            }).find("imu: cannot be decoded as sensor_msgs/Imu"),
            std::string::npos);
}

TEST(WheelDecoder, OdometryTwistStampedAndTwistWithCovariance) {
  nav_msgs::Odometry o;
  o.header.stamp.fromSec(1.5);
  o.twist.twist.linear.x = 0.8;
  o.twist.twist.angular.z = 0.1;
  auto b = bytes_of(o);
  WheelTwist w = decode_wheel_twist(b.data(), b.size(), WheelMessageType::kOdometry);
  EXPECT_EQ(w.t, 1.5);
  EXPECT_EQ(w.v_W.x(), 0.8);
  ASSERT_TRUE(w.yaw_rate);
  EXPECT_EQ(*w.yaw_rate, 0.1);
  o.twist.covariance[35] = -1.0;  // no yaw rate measured
  b = bytes_of(o);
  EXPECT_FALSE(decode_wheel_twist(b.data(), b.size(), WheelMessageType::kOdometry).yaw_rate);

  geometry_msgs::TwistStamped t;
  t.header.stamp.fromSec(2.0);
  t.twist.linear.x = 1.25;
  t.twist.angular.z = -0.3;
  b = bytes_of(t);
  w = decode_wheel_twist(b.data(), b.size(), WheelMessageType::kTwistStamped);
  EXPECT_EQ(w.v_W.x(), 1.25);
  EXPECT_EQ(*w.yaw_rate, -0.3);
  EXPECT_FALSE(
      decode_wheel_twist(b.data(), b.size(), WheelMessageType::kTwistStamped, false).yaw_rate);
  // The wrong type for the bytes is refused.
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_wheel_twist(b.data(), b.size(), WheelMessageType::kOdometry, true, "w");
            }).find("w: cannot be decoded as nav_msgs/Odometry"),
            std::string::npos);

  geometry_msgs::TwistWithCovarianceStamped c;
  c.header.stamp.fromSec(3.0);
  c.twist.twist.linear.x = -0.5;
  b = bytes_of(c);
  w = decode_wheel_twist(b.data(), b.size(), WheelMessageType::kTwistWithCovarianceStamped);
  EXPECT_EQ(w.t, 3.0);
  EXPECT_EQ(w.v_W.x(), -0.5);

  t.twist.linear.y = std::numeric_limits<double>::infinity();
  b = bytes_of(t);
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              decode_wheel_twist(b.data(), b.size(), WheelMessageType::kTwistStamped);
            }).find("twist value inf is not finite"),
            std::string::npos);
}

TEST(WheelDecoder, LeftRightPair) {
  geometry_msgs::TwistStamped l;
  l.header.stamp.fromSec(4.0);
  l.twist.linear.x = 0.9;
  const auto b = bytes_of(l);
  const WheelTwist side = decode_wheel_speed(b.data(), b.size());
  EXPECT_EQ(side.v_W.x(), 0.9);
  EXPECT_EQ(side.t, 4.0);
  const WheelTwist w = combine_wheel_pair(4.0, 0.9, 1.1, 0.5);
  EXPECT_DOUBLE_EQ(w.v_W.x(), 1.0);
  EXPECT_EQ(w.v_W.y(), 0.0);
  EXPECT_DOUBLE_EQ(*w.yaw_rate, 0.4);  // (1.1 − 0.9) / 0.5, turning left
  EXPECT_THROW(combine_wheel_pair(4.0, 0.9, 1.1, 0.0), std::invalid_argument);
  EXPECT_THROW(combine_wheel_pair(4.0, NAN, 1.1, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace fire_livwo
