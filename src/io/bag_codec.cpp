// The message codec of the ROS bags (see bag_codec.hpp).
#include "bag_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>
#include <boost/make_shared.hpp>

#include <fire_livwo/core/detail/escape.hpp>

#include "bag_structure.hpp"
#include "text_util.hpp"

namespace fire_livwo::io_detail {
namespace {

using detail::escape_bytes;

using sensor_msgs::PointField;

/// Nearest ROS time (1 ns resolution). @throws std::runtime_error for negative/non-finite t.
ros::Time to_ros_time(double t, const char* what) {
  if (!std::isfinite(t) || t < 0.0 || t > 4.0e9) {
    throw std::runtime_error(std::string("BagWriter: ") + what + " stamp " + format_double(t) +
                             " cannot be a ROS time (must be finite, in [0, 4e9] s)");
  }
  const double sec = std::floor(t);
  long long nsec = std::llround((t - sec) * 1e9);
  auto s = static_cast<long long>(sec);
  if (nsec >= 1000000000LL) {
    nsec -= 1000000000LL;
    ++s;
  }
  return ros::Time(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(nsec));
}

// ---- PointCloud2 layouts ------------------------------------------------------------------------

using sensor_msgs::PointField;

sensor_msgs::PointField make_field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

int type_size(std::uint8_t datatype) {
  switch (datatype) {
    case PointField::INT8:
    case PointField::UINT8:
      return 1;
    case PointField::INT16:
    case PointField::UINT16:
      return 2;
    case PointField::INT32:
    case PointField::UINT32:
    case PointField::FLOAT32:
      return 4;
    case PointField::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

template <typename T>
T load(const std::uint8_t* p, bool swap) {
  std::uint8_t b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

/// One field of a cloud, resolved by name.
struct FieldReader {
  int offset = -1;  // -1: absent
  std::uint8_t datatype = 0;

  [[nodiscard]] bool present() const { return offset >= 0; }
  [[nodiscard]] double as_double(const std::uint8_t* point, bool swap) const {
    const std::uint8_t* p = point + offset;
    switch (datatype) {
      case PointField::INT8:
        return load<std::int8_t>(p, swap);
      case PointField::UINT8:
        return load<std::uint8_t>(p, swap);
      case PointField::INT16:
        return load<std::int16_t>(p, swap);
      case PointField::UINT16:
        return load<std::uint16_t>(p, swap);
      case PointField::INT32:
        return load<std::int32_t>(p, swap);
      case PointField::UINT32:
        return load<std::uint32_t>(p, swap);
      case PointField::FLOAT32:
        return static_cast<double>(load<float>(p, swap));
      case PointField::FLOAT64:
        return load<double>(p, swap);
      default:
        return 0.0;
    }
  }
  /// float32 fields are copied bit for bit (NaN payloads included); others are converted.
  [[nodiscard]] float as_float(const std::uint8_t* point, bool swap) const {
    if (datatype == PointField::FLOAT32) return load<float>(point + offset, swap);
    return static_cast<float>(as_double(point, swap));
  }
};

/// Checks the geometry of a cloud; returns "" when consistent, else the reason.
std::string check_cloud(const sensor_msgs::PointCloud2& c) {
  std::ostringstream why;
  const std::uint64_t n = static_cast<std::uint64_t>(c.width) * c.height;
  if (c.point_step == 0 && n > 0) return "point_step is 0";
  if (static_cast<std::uint64_t>(c.row_step) < static_cast<std::uint64_t>(c.width) * c.point_step) {
    why << "row_step " << c.row_step << " < width " << c.width << " × point_step " << c.point_step;
    return why.str();
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(c.row_step) * c.height;
  if (c.data.size() != expected) {
    why << "data holds " << c.data.size() << " bytes, but row_step " << c.row_step << " × height "
        << c.height << " = " << expected << " (width " << c.width << ", point_step " << c.point_step
        << ")";
    return why.str();
  }
  for (const auto& f : c.fields) {
    const int size = type_size(f.datatype);
    if (size == 0) {
      why << "field '" << escape_bytes(f.name) << "' has unknown datatype "
          << static_cast<int>(f.datatype);
      return why.str();
    }
    const std::uint64_t end =
        static_cast<std::uint64_t>(f.offset) +
        static_cast<std::uint64_t>(size) * std::max<std::uint32_t>(1, f.count);
    if (n > 0 && end > c.point_step) {
      why << "field '" << escape_bytes(f.name) << "' (offset " << f.offset << ", " << size
          << " bytes × count " << f.count << ") does not fit in point_step " << c.point_step;
      return why.str();
    }
  }
  return "";
}

FieldReader find_field(const sensor_msgs::PointCloud2& c,
                       std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : c.fields) {
      if (f.name == name) return FieldReader{static_cast<int>(f.offset), f.datatype};
    }
  }
  return {};
}

/// The coordinate fields of a cloud.
struct XyzFields {
  FieldReader x, y, z;
  [[nodiscard]] Eigen::Vector3f at(const std::uint8_t* point, bool swap) const {
    return Eigen::Vector3f(x.as_float(point, swap), y.as_float(point, swap),
                           z.as_float(point, swap));
  }
};

/// Checks a cloud's geometry and finds x, y, z; false with the reason in `why`.
bool open_cloud(const sensor_msgs::PointCloud2& c, XyzFields& xyz, std::string& why) {
  why = check_cloud(c);
  if (!why.empty()) return false;
  xyz = XyzFields{find_field(c, {"x"}), find_field(c, {"y"}), find_field(c, {"z"})};
  if (!xyz.x.present() || !xyz.y.present() || !xyz.z.present()) {
    why = "the cloud lacks one of the fields x, y, z";
    return false;
  }
  return true;
}

/// Empties `points` and reserves room for the cloud's points.
template <typename Point>
void start_points(const sensor_msgs::PointCloud2& c, std::vector<Point>& points) {
  points.clear();
  points.reserve(static_cast<std::size_t>(c.width) * c.height);
}

/// Visits every point of a checked cloud (row by row, honouring row_step padding).
template <typename Fn>
void for_each_point(const sensor_msgs::PointCloud2& c, Fn fn) {
  for (std::uint32_t r = 0; r < c.height; ++r) {
    const std::uint8_t* row = c.data.data() + static_cast<std::size_t>(r) * c.row_step;
    for (std::uint32_t i = 0; i < c.width; ++i)
      fn(row + static_cast<std::size_t>(i) * c.point_step);
  }
}

void put_f32(std::uint8_t* p, float v) { std::memcpy(p, &v, 4); }
void put_u16(std::uint8_t* p, std::uint16_t v) { std::memcpy(p, &v, 2); }

// ---- message <-> measurement ----------------------------------------------------------------

constexpr std::uint32_t kLidarStep = 23;  // x y z intensity (f32) ring (u16) time (f32) label (u8)
constexpr std::uint32_t kRadarStep = 21;  // x y z doppler power (f32) label (u8)

/// x, y, z (float32 at offsets 0, 4, 8) followed by `more`: the head of both clouds' layouts.
std::vector<PointField> xyz_and(std::initializer_list<PointField> more) {
  std::vector<PointField> fields = {make_field("x", 0, PointField::FLOAT32),
                                    make_field("y", 4, PointField::FLOAT32),
                                    make_field("z", 8, PointField::FLOAT32)};
  fields.insert(fields.end(), more);
  return fields;
}

/// Writes x, y, z at offsets 0, 4, 8; returns whether they are finite.
bool put_xyz(std::uint8_t* p, const Eigen::Vector3f& v) {
  put_f32(p + 0, v.x());
  put_f32(p + 4, v.y());
  put_f32(p + 8, v.z());
  return v.allFinite();
}

/// An unordered (height 1), little-endian cloud of `points`, each written by `put(bytes, point)`
/// into `step` bytes; `put` returns whether the point's coordinates are finite (is_dense).
template <typename Point, typename Put>
sensor_msgs::PointCloud2 cloud_message(double t, const char* sensor, const char* frame_id,
                                       std::vector<PointField> fields, std::uint32_t step,
                                       const std::vector<Point>& points, Put put) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = to_ros_time(t, sensor);
  msg.header.frame_id = frame_id;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points.size());
  msg.fields = std::move(fields);
  msg.is_bigendian = false;
  msg.point_step = step;
  msg.row_step = step * msg.width;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  bool dense = true;
  std::uint8_t* p = msg.data.data();
  for (const Point& q : points) {
    dense = put(p, q) && dense;
    p += step;
  }
  msg.is_dense = dense;
  return msg;
}

const char* encoding_of(PixelFormat f) {
  switch (f) {
    case PixelFormat::kRgb8:
      return "rgb8";
    case PixelFormat::kBgr8:
      return "bgr8";
    default:
      return "mono8";
  }
}

}  // namespace

// ---- time -------------------------------------------------------------------------------------

double to_seconds(const ros::Time& t) { return static_cast<double>(time_key(t)) / 1e9; }

ros::Time bag_time(const ros::Time& stamp) { return stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp; }

long long time_key(const ros::Time& t) {
  return static_cast<long long>(t.sec) * 1000000000LL + static_cast<long long>(t.nsec);
}

std::string exposure_topic(const std::string& camera_topic) {
  const auto slash = camera_topic.find_last_of('/');
  const std::string ns = slash == std::string::npos ? std::string() : camera_topic.substr(0, slash);
  return ns + "/exposure";
}

const std::string& topic_of(const BagTopics& topics, SensorKind kind) {
  const std::string* names[] = {&topics.imu, &topics.lidar, &topics.radar, &topics.camera,
                                &topics.wheel};
  return *names[static_cast<int>(kind)];
}

// ---- measurement -> message -------------------------------------------------------------------

sensor_msgs::PointCloud2 to_message(const LidarScan& scan) {
  return cloud_message(scan.t, "LiDAR", "lidar",
                       xyz_and({make_field("intensity", 12, PointField::FLOAT32),
                                make_field("ring", 16, PointField::UINT16),
                                make_field("time", 18, PointField::FLOAT32),
                                make_field("label", 22, PointField::UINT8)}),
                       kLidarStep, scan.points, [](std::uint8_t* p, const LidarPoint& q) {
                         put_f32(p + 12, q.intensity);
                         put_u16(p + 16, q.ring);
                         put_f32(p + 18, q.time_offset);
                         p[22] = q.label;
                         return put_xyz(p, q.p_L);
                       });
}

sensor_msgs::PointCloud2 to_message(const RadarScan& scan) {
  return cloud_message(scan.t, "radar", "radar",
                       xyz_and({make_field("doppler", 12, PointField::FLOAT32),
                                make_field("power", 16, PointField::FLOAT32),
                                make_field("label", 20, PointField::UINT8)}),
                       kRadarStep, scan.points, [](std::uint8_t* p, const RadarPoint& q) {
                         put_f32(p + 12, q.doppler);
                         put_f32(p + 16, q.power);
                         p[20] = q.label;
                         return put_xyz(p, q.p_R);
                       });
}

sensor_msgs::Imu to_message(const ImuSample& s) {
  sensor_msgs::Imu msg;
  msg.header.stamp = to_ros_time(s.t, "IMU");
  msg.header.frame_id = "imu";
  msg.orientation.w = 1.0;
  msg.orientation_covariance[0] = -1.0;  // no orientation estimate (REP 145)
  msg.angular_velocity.x = s.gyro.x();
  msg.angular_velocity.y = s.gyro.y();
  msg.angular_velocity.z = s.gyro.z();
  msg.linear_acceleration.x = s.acc.x();
  msg.linear_acceleration.y = s.acc.y();
  msg.linear_acceleration.z = s.acc.z();
  return msg;
}

sensor_msgs::Image to_message(const Image& img) {
  if (!img.valid()) {
    throw std::runtime_error("BagWriter: image at " + format_double(img.t) + " s has " +
                             std::to_string(img.data.size()) + " bytes for " +
                             std::to_string(img.width) + "×" + std::to_string(img.height));
  }
  sensor_msgs::Image msg;
  msg.header.stamp = to_ros_time(img.t, "camera");
  msg.header.frame_id = "camera";
  msg.height = static_cast<std::uint32_t>(img.height);
  msg.width = static_cast<std::uint32_t>(img.width);
  msg.encoding = encoding_of(img.format);
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(img.step());
  msg.data = img.data;
  return msg;
}

nav_msgs::Odometry to_message(const WheelTwist& w) {
  nav_msgs::Odometry msg;
  msg.header.stamp = to_ros_time(w.t, "wheel");
  msg.header.frame_id = "odom";
  msg.child_frame_id = "wheel";
  msg.pose.pose.orientation.w = 1.0;
  msg.pose.covariance[0] = -1.0;  // no pose: this message carries the twist only
  msg.twist.twist.linear.x = w.v_W.x();
  msg.twist.twist.linear.y = w.v_W.y();
  msg.twist.twist.linear.z = w.v_W.z();
  msg.twist.twist.angular.z = w.yaw_rate.value_or(0.0);
  msg.twist.covariance[35] = w.yaw_rate ? 0.0 : -1.0;  // −1: no yaw rate measured
  return msg;
}

// ---- message -> measurement -------------------------------------------------------------------

template <typename Msg>
boost::shared_ptr<Msg> deserialize_checked(const std::uint8_t* data, std::size_t size,
                                           std::string& why) {
  const std::string expected = ros::message_traits::datatype<Msg>();
  try {
    Walker w(data, size);
    if (size > std::numeric_limits<std::uint32_t>::max() || !walk<Msg>(w) || !w.done()) {
      why = "cannot be decoded as " + expected + ": its " + std::to_string(size) +
            " bytes do not match the message layout";
      return {};
    }
    auto p = boost::make_shared<Msg>();
    // IStream only reads, but takes a mutable pointer.
    ros::serialization::IStream in(const_cast<std::uint8_t*>(data),
                                   static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(in, *p);
    return p;
  } catch (const std::exception& e) {
    why = std::string("cannot be decoded: ") + e.what();
  } catch (...) {
    why = "cannot be decoded";
  }
  return {};
}

template <typename Msg>
boost::shared_ptr<Msg> instantiate(const rosbag::MessageInstance& mi, std::string& why) {
  const std::string expected = ros::message_traits::datatype<Msg>();
  if (mi.getDataType() != expected) {
    why = "message type '" + escape_bytes(mi.getDataType()) + "', expected '" + expected + "'";
    return {};
  }
  if (mi.getMD5Sum() != ros::message_traits::md5sum<Msg>()) {
    why = "message definition (md5sum " + escape_bytes(mi.getMD5Sum()) + ") differs from " +
          expected + "'s";
    return {};
  }
  try {
    std::vector<std::uint8_t> raw(mi.size());
    ros::serialization::OStream out(raw.data(), static_cast<std::uint32_t>(raw.size()));
    mi.write(out);
    return deserialize_checked<Msg>(raw.data(), raw.size(), why);
  } catch (const std::exception& e) {
    why = std::string("cannot be decoded: ") + e.what();
  } catch (...) {
    why = "cannot be decoded";
  }
  return {};
}

#define FIRE_LIVWO_BAG_MESSAGE(Msg)                                                               \
  template boost::shared_ptr<Msg> instantiate<Msg>(const rosbag::MessageInstance&, std::string&); \
  template boost::shared_ptr<Msg> deserialize_checked<Msg>(const std::uint8_t*, std::size_t,      \
                                                           std::string&);
FIRE_LIVWO_BAG_MESSAGE(std_msgs::Header)
FIRE_LIVWO_BAG_MESSAGE(std_msgs::Float64)
FIRE_LIVWO_BAG_MESSAGE(sensor_msgs::Imu)
FIRE_LIVWO_BAG_MESSAGE(sensor_msgs::PointCloud2)
FIRE_LIVWO_BAG_MESSAGE(sensor_msgs::Image)
FIRE_LIVWO_BAG_MESSAGE(nav_msgs::Odometry)
#undef FIRE_LIVWO_BAG_MESSAGE

ImuSample decode_imu(const sensor_msgs::Imu& msg) {
  ImuSample x;
  x.t = to_seconds(msg.header.stamp);
  x.gyro = Eigen::Vector3d(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  x.acc = Eigen::Vector3d(msg.linear_acceleration.x, msg.linear_acceleration.y,
                          msg.linear_acceleration.z);
  return x;
}

namespace {
/// A `label` field's value as the uint8 ground-truth class (out of range: 0).
std::uint8_t label_of(double v) {
  return v >= 0.0 && v <= 255.0 ? static_cast<std::uint8_t>(v) : std::uint8_t{0};
}
}  // namespace

bool decode_lidar(const sensor_msgs::PointCloud2& c, LidarScan& scan, std::string& why) {
  XyzFields xyz;
  if (!open_cloud(c, xyz, why)) return false;
  const FieldReader &fx = xyz.x, &fy = xyz.y, &fz = xyz.z;
  const FieldReader fi = find_field(c, {"intensity", "reflectivity"});
  const FieldReader fr = find_field(c, {"ring", "line"});
  const FieldReader fl = find_field(c, {"label"});  // simulator ground truth, optional
  // Time offset since the header stamp: Velodyne `time` [s]; Ouster `t` and Livox `offset_time`
  // [ns]; Hesai-style `timestamp` is absolute [s].
  FieldReader ft = find_field(c, {"time"});
  double time_scale = 1.0;
  bool absolute = false;
  if (!ft.present()) {
    ft = find_field(c, {"t", "offset_time"});
    time_scale = 1e-9;
  }
  if (!ft.present()) {
    ft = find_field(c, {"timestamp"});
    time_scale = 1.0;
    absolute = ft.present();
  }
  const double stamp = to_seconds(c.header.stamp);
  const bool swap = c.is_bigendian != 0;
  const bool fast = !swap && fx.datatype == PointField::FLOAT32 &&
                    fy.datatype == PointField::FLOAT32 && fz.datatype == PointField::FLOAT32;
  scan.t = stamp;
  start_points(c, scan.points);
  for_each_point(c, [&](const std::uint8_t* p) {
    LidarPoint q;
    if (fast) {
      q.p_L = Eigen::Vector3f(load<float>(p + fx.offset, false), load<float>(p + fy.offset, false),
                              load<float>(p + fz.offset, false));
    } else {
      q.p_L = xyz.at(p, swap);
    }
    if (fi.present()) q.intensity = fi.as_float(p, swap);
    if (fr.present()) {
      const double ring = fr.as_double(p, swap);
      q.ring = ring >= 0.0 && ring <= 65535.0 ? static_cast<std::uint16_t>(ring) : 0;
    }
    if (fl.present()) q.label = label_of(fl.as_double(p, swap));
    if (ft.present()) {
      if (ft.datatype == PointField::FLOAT32 && !absolute) {
        q.time_offset = ft.as_float(p, swap);
      } else {
        const double v = ft.as_double(p, swap) * time_scale;
        q.time_offset = static_cast<float>(absolute ? v - stamp : v);
      }
    }
    scan.points.push_back(q);
  });
  return true;
}

bool decode_radar(const sensor_msgs::PointCloud2& c, RadarScan& scan, std::string& why) {
  XyzFields xyz;
  if (!open_cloud(c, xyz, why)) return false;
  const FieldReader fd = find_field(c, {"doppler", "velocity", "v_r", "range_rate"});
  const FieldReader fp = find_field(c, {"power", "snr", "rcs", "intensity"});
  const FieldReader fl = find_field(c, {"label"});
  const bool swap = c.is_bigendian != 0;
  scan.t = to_seconds(c.header.stamp);
  start_points(c, scan.points);
  for_each_point(c, [&](const std::uint8_t* p) {
    RadarPoint q;
    q.p_R = xyz.at(p, swap);
    if (fd.present()) q.doppler = fd.as_float(p, swap);
    if (fp.present()) q.power = fp.as_float(p, swap);
    if (fl.present()) q.label = label_of(fl.as_double(p, swap));
    scan.points.push_back(q);
  });
  return true;
}

bool decode_image(const sensor_msgs::Image& msg, Image& img, std::string& why) {
  PixelFormat format;
  if (msg.encoding == "mono8" || msg.encoding == "8UC1") {
    format = PixelFormat::kMono8;
  } else if (msg.encoding == "rgb8") {
    format = PixelFormat::kRgb8;
  } else if (msg.encoding == "bgr8" || msg.encoding == "8UC3") {
    format = PixelFormat::kBgr8;
  } else {
    why = "unsupported image encoding '" + escape_bytes(msg.encoding) + "' (mono8, rgb8, bgr8)";
    return false;
  }
  const std::uint64_t row =
      static_cast<std::uint64_t>(msg.width) * static_cast<std::uint64_t>(bytes_per_pixel(format));
  if (msg.width == 0 || msg.height == 0 || msg.width > 65535 || msg.height > 65535) {
    why = "image size " + std::to_string(msg.width) + "×" + std::to_string(msg.height);
    return false;
  }
  if (msg.step < row || msg.data.size() != static_cast<std::uint64_t>(msg.step) * msg.height) {
    why = "image data holds " + std::to_string(msg.data.size()) + " bytes for step " +
          std::to_string(msg.step) + " × height " + std::to_string(msg.height) + " (width " +
          std::to_string(msg.width) + ", " + escape_bytes(msg.encoding) + ")";
    return false;
  }
  img.t = to_seconds(msg.header.stamp);
  img.width = static_cast<int>(msg.width);
  img.height = static_cast<int>(msg.height);
  img.format = format;
  img.data.resize(static_cast<std::size_t>(row) * msg.height);
  for (std::uint32_t r = 0; r < msg.height; ++r) {
    std::memcpy(img.data.data() + r * row, msg.data.data() + static_cast<std::size_t>(r) * msg.step,
                static_cast<std::size_t>(row));
  }
  return true;
}

PointCloudMessage to_point_cloud_message(const sensor_msgs::PointCloud2& c) {
  return to_point_cloud_message(sensor_msgs::PointCloud2(c));
}

PointCloudMessage to_point_cloud_message(sensor_msgs::PointCloud2&& c) {
  PointCloudMessage m;
  m.header_stamp = to_seconds(c.header.stamp);
  m.t = m.header_stamp;
  m.frame_id = std::move(c.header.frame_id);
  m.height = c.height;
  m.width = c.width;
  m.point_step = c.point_step;
  m.row_step = c.row_step;
  m.is_bigendian = c.is_bigendian != 0;
  m.fields.reserve(c.fields.size());
  for (auto& f : c.fields) m.fields.push_back({std::move(f.name), f.offset, f.datatype, f.count});
  m.data = std::move(c.data);
  return m;
}

WheelTwist decode_wheel(const nav_msgs::Odometry& msg) {
  WheelTwist x;
  x.t = to_seconds(msg.header.stamp);
  const auto& v = msg.twist.twist.linear;
  x.v_W = Eigen::Vector3d(v.x, v.y, v.z);
  if (!(msg.twist.covariance[35] < 0.0)) x.yaw_rate = msg.twist.twist.angular.z;
  return x;
}

}  // namespace fire_livwo::io_detail
