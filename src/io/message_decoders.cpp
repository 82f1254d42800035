// Decoders of recorded ROS1 messages from their serialised bytes (message_decoders.hpp).
#include <fire_livwo/io/message_decoders.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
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
#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>

#ifdef FIRE_LIVWO_IO_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#endif

#include <fire_livwo/core/detail/escape.hpp>

#include "bag_codec.hpp"
#include "bag_structure.hpp"
#include "livox_custom_msg.hpp"
#include "text_util.hpp"

namespace fire_livwo {

namespace io_detail {
// Layout walks of the messages bag_structure.hpp does not know.
template <>
inline bool walk<sensor_msgs::PointCloud>(Walker& w) {
  std::uint32_t channels = 0;
  if (!(w.header() && w.array(12) && w.u32(channels))) return false;
  for (std::uint32_t i = 0; i < channels; ++i) {
    if (!(w.array(1) && w.array(4))) return false;
  }
  return true;
}
template <>
inline bool walk<sensor_msgs::CompressedImage>(Walker& w) {
  return w.header() && w.array(1) && w.array(1);
}
template <>
inline bool walk<geometry_msgs::TwistStamped>(Walker& w) {
  return w.header() && w.skip(48);
}
template <>
inline bool walk<geometry_msgs::TwistWithCovarianceStamped>(Walker& w) {
  return w.header() && w.skip(48 + 288);
}
}  // namespace io_detail

namespace {

using detail::escape_bytes;
using io_detail::format_double;

[[noreturn]] void fail(const std::string& what, const std::string& why) {
  throw std::invalid_argument(what + ": " + why);
}

/// The message of type Msg in `size` bytes at `data`, after walking its layout with bounds
/// checks (a corrupted array length cannot make ros::serialization allocate gigabytes).
template <typename Msg>
Msg deserialize(const std::uint8_t* data, std::size_t size, const std::string& what) {
  const char* type = ros::message_traits::datatype<Msg>();
  io_detail::Walker w(data, size);
  if (data == nullptr || size > std::numeric_limits<std::uint32_t>::max() ||
      !io_detail::walk<Msg>(w) || !w.done()) {
    fail(what, std::string("cannot be decoded as ") + type + ": its " + std::to_string(size) +
                   " bytes do not match the message layout");
  }
  Msg msg;
  try {
    ros::serialization::IStream in(const_cast<std::uint8_t*>(data),
                                   static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(in, msg);
  } catch (const std::exception& e) {
    fail(what, std::string("cannot be decoded as ") + type + ": " + e.what());
  }
  return msg;
}

// ---- LiDAR --------------------------------------------------------------------------------

const PointFieldInfo& require_field(const PointCloudMessage& c, const std::string& name,
                                    const char* role, const std::string& what) {
  const PointFieldInfo* f = c.field(name);
  if (f == nullptr) {
    fail(what, std::string("no ") + role + " field '" + escape_bytes(name) +
                   "' (the cloud has: " + c.field_names() + ")");
  }
  if (f->count == 0) fail(what, "field '" + escape_bytes(name) + "' has count 0");
  return *f;
}

const PointFieldInfo* optional_field(const PointCloudMessage& c, const std::string& name,
                                     const std::string& what) {
  const PointFieldInfo* f = c.field(name);
  if (f != nullptr && f->count == 0) fail(what, "field '" + escape_bytes(name) + "' has count 0");
  return f;
}

const char* datatype_name(std::uint8_t t) {
  static const char* const kNames[] = {"?",     "int8",   "uint8",   "int16",  "uint16",
                                       "int32", "uint32", "float32", "float64"};
  return t <= 8 ? kNames[t] : "?";
}

const PointFieldInfo& require_float(const PointCloudMessage& c, const std::string& name,
                                    const std::string& what) {
  const PointFieldInfo& f = require_field(c, name, "coordinate", what);
  if (f.datatype != static_cast<std::uint8_t>(PointFieldType::kFloat32) &&
      f.datatype != static_cast<std::uint8_t>(PointFieldType::kFloat64)) {
    fail(what, "field '" + name + "' has datatype " + datatype_name(f.datatype) +
                   ", expected float32 or float64");
  }
  return f;
}

double unit_scale(PointTimeUnit u) {
  switch (u) {
    case PointTimeUnit::kMilliseconds:
      return 1e-3;
    case PointTimeUnit::kMicroseconds:
      return 1e-6;
    case PointTimeUnit::kNanoseconds:
      return 1e-9;
    default:
      return 1.0;
  }
}

/// The per-point time field of a cloud as the format resolves it.
struct TimeField {
  const PointFieldInfo* field = nullptr;  // nullptr: no point times
  PointTimeUnit unit = PointTimeUnit::kSeconds;
  bool absolute = false;
  bool unit_by_magnitude = false;  // `timestamp` float64: s (Hesai) or ns (Livox)
};

TimeField resolve_time_field(const PointCloudMessage& c, const LidarCloudFormat& f,
                             const std::string& what) {
  TimeField t;
  if (f.time_field == "none") return t;
  if (f.time_field == "auto") {
    struct Known {
      const char* name;
      PointTimeUnit unit;
      bool absolute;
    };
    static const Known kKnown[] = {{"time", PointTimeUnit::kSeconds, false},
                                   {"t", PointTimeUnit::kNanoseconds, false},
                                   {"offset_time", PointTimeUnit::kNanoseconds, false},
                                   {"timestamp", PointTimeUnit::kSeconds, true}};
    for (const Known& k : kKnown) {
      t.field = optional_field(c, k.name, what);
      if (t.field == nullptr) continue;
      t.unit = k.unit;
      t.absolute = k.absolute;
      t.unit_by_magnitude = std::string(k.name) == "timestamp";
      break;
    }
    if (t.field == nullptr) return t;
  } else {
    t.field = &require_field(c, f.time_field, "time", what);
    if (f.time_unit == PointTimeUnit::kAuto || f.time_reference == PointTimeReference::kAuto) {
      fail(what, "time field '" + escape_bytes(f.time_field) +
                     "' is named: its unit and reference must be given (not auto)");
    }
  }
  if (f.time_unit != PointTimeUnit::kAuto) {
    t.unit = f.time_unit;
    t.unit_by_magnitude = false;
  }
  if (f.time_reference != PointTimeReference::kAuto) {
    t.absolute = f.time_reference == PointTimeReference::kAbsolute;
  }
  return t;
}

const PointFieldInfo* resolve_optional(const PointCloudMessage& c, const std::string& setting,
                                       const char* first, const char* second, const char* role,
                                       const std::string& what) {
  if (setting == "none") return nullptr;
  if (setting != "auto") return &require_field(c, setting, role, what);
  const PointFieldInfo* f = optional_field(c, first, what);
  return f != nullptr ? f : optional_field(c, second, what);
}

// ---- images -------------------------------------------------------------------------------

constexpr std::uint32_t kMaxImageSide = 65535;
constexpr std::uint64_t kMaxImagePixels = 64ull << 20;  // 64 Mpixel

std::uint8_t scale16(std::uint16_t v, double max) {
  const double s = std::round(static_cast<double>(v) * 255.0 / max);
  return static_cast<std::uint8_t>(std::clamp(s, 0.0, 255.0));
}

/// Fills `img` with `height` rows of `row` bytes taken every `step` bytes of `src`.
void copy_rows(const std::uint8_t* src, std::size_t step, std::size_t row, std::uint32_t height,
               Image& img) {
  img.data.resize(row * height);
  for (std::uint32_t r = 0; r < height; ++r) {
    std::memcpy(img.data.data() + r * row, src + static_cast<std::size_t>(r) * step, row);
  }
}

#ifdef FIRE_LIVWO_IO_HAVE_OPENCV
/// Colour → mono8 when asked; 3-channel images stay as they are otherwise.
void finish_colour(const ImageDecodeOptions& o, Image& img) {
  if (!o.grey || img.format == PixelFormat::kMono8) return;
  cv::Mat in(img.height, img.width, CV_8UC3, img.data.data());
  cv::Mat grey;
  cv::cvtColor(in, grey,
               img.format == PixelFormat::kRgb8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  img.format = PixelFormat::kMono8;
  img.data.assign(grey.data, grey.data + grey.total());
}

/// A continuous cv::Mat (8UC1 or 8UC3 BGR) into `img`.
void from_mat(const cv::Mat& m, Image& img) {
  img.width = m.cols;
  img.height = m.rows;
  img.format = m.channels() == 1 ? PixelFormat::kMono8 : PixelFormat::kBgr8;
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  img.data.assign(c.data, c.data + c.total() * c.elemSize());
}
#else
void finish_colour(const ImageDecodeOptions& o, Image& img) {
  if (!o.grey || img.format == PixelFormat::kMono8) return;
  // ITU-R BT.601 luma, as OpenCV's RGB2GRAY.
  const bool rgb = img.format == PixelFormat::kRgb8;
  std::vector<std::uint8_t> grey(img.data.size() / 3);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    const double r = img.data[3 * i + (rgb ? 0 : 2)], g = img.data[3 * i + 1],
                 b = img.data[3 * i + (rgb ? 2 : 0)];
    grey[i] = static_cast<std::uint8_t>(std::lround(0.299 * r + 0.587 * g + 0.114 * b));
  }
  img.format = PixelFormat::kMono8;
  img.data = std::move(grey);
}
#endif

std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}
std::uint32_t be16(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 8) | static_cast<std::uint32_t>(p[1]);
}

/// Width and height from a PNG or JPEG header; false with `why` for anything else.
bool compressed_size(const std::vector<std::uint8_t>& d, std::uint32_t& w, std::uint32_t& h,
                     std::string& why) {
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (d.size() >= 8 && std::memcmp(d.data(), kPng, 8) == 0) {
    if (d.size() < 24 || std::memcmp(d.data() + 12, "IHDR", 4) != 0) {
      why = "PNG without an IHDR chunk first";
      return false;
    }
    w = be32(d.data() + 16);
    h = be32(d.data() + 20);
    return true;
  }
  if (d.size() >= 3 && d[0] == 0xff && d[1] == 0xd8) {
    std::size_t i = 2;
    while (i + 4 <= d.size()) {
      if (d[i] != 0xff) {
        why = "JPEG marker expected at byte " + std::to_string(i);
        return false;
      }
      const std::uint8_t m = d[i + 1];
      if (m == 0xff) {  // fill byte
        ++i;
        continue;
      }
      if (m == 0x01 || (m >= 0xd0 && m <= 0xd7)) {  // markers without a length
        i += 2;
        continue;
      }
      if (m == 0xd9 || m == 0xda) break;  // end of image, start of scan: no frame header seen
      const std::size_t len = be16(d.data() + i + 2);
      const bool sof = m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc;
      if (sof) {
        if (len < 8 || i + 2 + len > d.size()) break;
        h = be16(d.data() + i + 5);
        w = be16(d.data() + i + 7);
        return true;
      }
      if (len < 2) break;
      i += 2 + len;
    }
    why = "JPEG without a frame header (SOF) before the scan";
    return false;
  }
  why = "neither JPEG nor PNG (first bytes " +
        escape_bytes(std::string_view(reinterpret_cast<const char*>(d.data()),
                                      std::min<std::size_t>(d.size(), 8))) +
        ")";
  return false;
}

void check_twist(const geometry_msgs::Twist& t, const std::string& what) {
  const double v[6] = {t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z};
  for (double x : v) {
    if (!std::isfinite(x)) fail(what, "twist value " + format_double(x) + " is not finite");
  }
}

WheelTwist twist_of(const std_msgs::Header& h, const geometry_msgs::Twist& t, bool yaw_rate,
                    const std::string& what) {
  check_twist(t, what);
  WheelTwist w;
  w.t = io_detail::to_seconds(h.stamp);
  w.v_W = Eigen::Vector3d(t.linear.x, t.linear.y, t.linear.z);
  if (yaw_rate) w.yaw_rate = t.angular.z;
  return w;
}

}  // namespace

// ---- LiDAR ----------------------------------------------------------------------------------

void decode_lidar_cloud(const PointCloudMessage& c, const LidarCloudFormat& format, LidarScan& scan,
                        const std::string& what) {
  const std::string problem = c.layout_problem();
  if (!problem.empty()) fail(what, problem);
  const PointFieldInfo& fx = require_float(c, "x", what);
  const PointFieldInfo& fy = require_float(c, "y", what);
  const PointFieldInfo& fz = require_float(c, "z", what);
  const TimeField tf = resolve_time_field(c, format, what);
  const PointFieldInfo* fi =
      resolve_optional(c, format.intensity_field, "intensity", "reflectivity", "intensity", what);
  const PointFieldInfo* fr = resolve_optional(c, format.ring_field, "ring", "line", "ring", what);
  const PointFieldInfo* fl = optional_field(c, "label", what);

  const std::size_t n = c.size();
  double scale = unit_scale(tf.unit);
  if (tf.field != nullptr && tf.unit_by_magnitude) {  // Hesai (s) or Livox (ns) `timestamp`
    for (std::size_t i = 0; i < n; ++i) {
      const double v = c.value(c.point(i), *tf.field);
      if (std::isfinite(v) && v != 0.0) {
        scale = std::abs(v) > 1e12 ? 1e-9 : 1.0;
        break;
      }
    }
  }
  // Offsets from c.t first (double), then the scan start chosen and every offset made ≥ 0.
  const bool exact_float =
      tf.field != nullptr && !tf.absolute && scale == 1.0 &&
      tf.field->datatype == static_cast<std::uint8_t>(PointFieldType::kFloat32);
  std::vector<double> offsets(tf.field != nullptr ? n : 0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  scan.points.clear();
  scan.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = c.point(i);
    LidarPoint q;
    q.p_L = Eigen::Vector3f(static_cast<float>(c.value(p, fx)), static_cast<float>(c.value(p, fy)),
                            static_cast<float>(c.value(p, fz)));
    if (fi != nullptr) q.intensity = static_cast<float>(c.value(p, *fi));
    if (fr != nullptr) {
      const double ring = c.value(p, *fr);
      q.ring = ring >= 0.0 && ring <= 65535.0 ? static_cast<std::uint16_t>(ring) : 0;
    }
    if (fl != nullptr) {
      const double label = c.value(p, *fl);
      q.label = label >= 0.0 && label <= 255.0 ? static_cast<std::uint8_t>(label) : 0;
    }
    if (tf.field != nullptr) {
      const double v = c.value(p, *tf.field);
      const double off = tf.absolute ? v * scale - c.header_stamp : v * scale;
      if (!std::isfinite(off) || std::abs(off) > 1e6) {
        fail(what, "point " + std::to_string(i) + ": time field '" + escape_bytes(tf.field->name) +
                       "' = " + format_double(v) + (tf.absolute ? " (absolute)" : " (relative)") +
                       " is not a time within 1e6 s of the stamp");
      }
      offsets[i] = off;
      lo = std::min(lo, off);
      hi = std::max(hi, off);
    }
    scan.points.push_back(q);
  }
  double start = c.t;
  if (format.stamp == ScanStampReference::kEnd) {
    if (tf.field == nullptr) {
      start = c.t - format.scan_period_s;
    } else if (!tf.absolute && n > 0) {
      start = c.t - hi;  // relative times count from the scan start, which ends at the stamp
    }
  }
  // Offsets relative to `start`: relative times already are for kEnd (counted from the start);
  // for kStart and absolute times they are relative to c.t.
  const bool from_start = format.stamp == ScanStampReference::kEnd && !tf.absolute;
  double shift = from_start ? 0.0 : c.t - start;  // add to an offset from c.t
  if (tf.field != nullptr && n > 0) {
    const double min_off = lo + shift;
    if (min_off < 0.0) {  // a point before the start: the scan starts at the earliest point
      start += min_off;
      shift -= min_off;
    }
  }
  scan.t = start;
  if (tf.field == nullptr) return;
  for (std::size_t i = 0; i < n; ++i) {
    if (exact_float && shift == 0.0) {
      scan.points[i].time_offset = static_cast<float>(offsets[i]);  // bit for bit
    } else {
      scan.points[i].time_offset = static_cast<float>(std::max(0.0, offsets[i] + shift));
    }
  }
}

void decode_livox_custom_msg(const std::uint8_t* data, std::size_t size, LidarScan& scan,
                             const std::string& what) {
  const auto msg = deserialize<io_detail::livox::CustomMsg>(data, size, what);
  if (msg.point_num != msg.points.size()) {
    fail(what, "point_num " + std::to_string(msg.point_num) + " but " +
                   std::to_string(msg.points.size()) + " points");
  }
  scan.t = msg.timebase != 0 ? static_cast<double>(msg.timebase) / 1e9
                             : io_detail::to_seconds(msg.header.stamp);
  scan.points.clear();
  scan.points.reserve(msg.points.size());
  for (const auto& p : msg.points) {
    LidarPoint q;
    q.p_L = Eigen::Vector3f(p.x, p.y, p.z);
    q.intensity = static_cast<float>(p.reflectivity);
    q.ring = p.line;
    q.time_offset = static_cast<float>(static_cast<double>(p.offset_time) * 1e-9);
    scan.points.push_back(q);
  }
}

// ---- point clouds -------------------------------------------------------------------------

PointCloudMessage decode_pointcloud2(const std::uint8_t* data, std::size_t size,
                                     const std::string& what) {
  return io_detail::to_point_cloud_message(deserialize<sensor_msgs::PointCloud2>(data, size, what));
}

PointCloudMessage decode_pointcloud_v1(const std::uint8_t* data, std::size_t size,
                                       const std::string& what) {
  auto c = deserialize<sensor_msgs::PointCloud>(data, size, what);
  const std::size_t n = c.points.size();
  std::set<std::string> names{"x", "y", "z"};
  for (std::size_t k = 0; k < c.channels.size(); ++k) names.insert("channel" + std::to_string(k));
  for (const auto& ch : c.channels) {
    if (ch.values.size() != n) {
      fail(what, "channel '" + escape_bytes(ch.name) + "' holds " +
                     std::to_string(ch.values.size()) + " values for " + std::to_string(n) +
                     " points");
    }
    if (!names.insert(ch.name).second) {
      fail(what, "channel name '" + escape_bytes(ch.name) +
                     "' is used twice (or is x, y, z or channel<i>)");
    }
  }
  PointCloudMessage m;
  m.header_stamp = io_detail::to_seconds(c.header.stamp);
  m.t = m.header_stamp;
  m.frame_id = std::move(c.header.frame_id);
  const std::size_t step = 12 + 4 * c.channels.size();
  if (step > std::numeric_limits<std::uint32_t>::max() / std::max<std::size_t>(n, 1)) {
    fail(what, std::to_string(n) + " points × " + std::to_string(c.channels.size()) +
                   " channels is too large");
  }
  m.height = 1;
  m.width = static_cast<std::uint32_t>(n);
  m.point_step = static_cast<std::uint32_t>(step);
  m.row_step = static_cast<std::uint32_t>(step * n);
  const auto f32 = static_cast<std::uint8_t>(PointFieldType::kFloat32);
  m.fields = {{"x", 0, f32, 1}, {"y", 4, f32, 1}, {"z", 8, f32, 1}};
  for (std::size_t k = 0; k < c.channels.size(); ++k) {
    const auto offset = static_cast<std::uint32_t>(12 + 4 * k);
    m.fields.push_back({c.channels[k].name, offset, f32, 1});
    m.fields.push_back({"channel" + std::to_string(k), offset, f32, 1});  // by index
  }
  m.data.resize(step * n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = m.data.data() + i * step;
    const float xyz[3] = {c.points[i].x, c.points[i].y, c.points[i].z};
    std::memcpy(p, xyz, 12);
    for (std::size_t k = 0; k < c.channels.size(); ++k) {
      std::memcpy(p + 12 + 4 * k, &c.channels[k].values[i], 4);
    }
  }
  return m;
}

// ---- camera -------------------------------------------------------------------------------

void decode_image(const std::uint8_t* data, std::size_t size, const ImageDecodeOptions& options,
                  Image& img, const std::string& what) {
  const auto msg = deserialize<sensor_msgs::Image>(data, size, what);
  const std::string& e = msg.encoding;
  int bpp = 0;  // bytes per pixel in the message
  enum class Kind { kCopy, kAlpha, kMono16, kBayer } kind = Kind::kCopy;
  PixelFormat format = PixelFormat::kMono8;
  int bayer_code = 0;
  if (e == "mono8" || e == "8UC1") {
    bpp = 1;
  } else if (e == "rgb8") {
    bpp = 3;
    format = PixelFormat::kRgb8;
  } else if (e == "bgr8" || e == "8UC3") {
    bpp = 3;
    format = PixelFormat::kBgr8;
  } else if (e == "rgba8" || e == "bgra8") {
    bpp = 4;
    kind = Kind::kAlpha;
    format = e == "rgba8" ? PixelFormat::kRgb8 : PixelFormat::kBgr8;
  } else if (e == "mono16" || e == "16UC1") {
    bpp = 2;
    kind = Kind::kMono16;
  } else if (e == "bayer_rggb8" || e == "bayer_bggr8" || e == "bayer_gbrg8" || e == "bayer_grbg8") {
#ifdef FIRE_LIVWO_IO_HAVE_OPENCV
    bpp = 1;
    kind = Kind::kBayer;
    format = PixelFormat::kBgr8;
    bayer_code = e == "bayer_rggb8"   ? cv::COLOR_BayerRGGB2BGR
                 : e == "bayer_bggr8" ? cv::COLOR_BayerBGGR2BGR
                 : e == "bayer_gbrg8" ? cv::COLOR_BayerGBRG2BGR
                                      : cv::COLOR_BayerGRBG2BGR;
#else
    fail(what, "encoding '" + e + "' needs OpenCV, which this build of fire_livwo lacks");
#endif
  } else {
    fail(what, "unsupported image encoding '" + escape_bytes(e) +
                   "' (mono8, 8UC1, rgb8, bgr8, 8UC3, rgba8, bgra8, mono16, 16UC1, "
                   "bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8)");
  }
  if (msg.width == 0 || msg.height == 0 || msg.width > kMaxImageSide ||
      msg.height > kMaxImageSide) {
    fail(what, "image size " + std::to_string(msg.width) + "×" + std::to_string(msg.height) +
                   " (each side must be in [1, 65535])");
  }
  const std::uint64_t row = static_cast<std::uint64_t>(msg.width) * static_cast<std::uint64_t>(bpp);
  if (msg.step < row || msg.data.size() != static_cast<std::uint64_t>(msg.step) * msg.height) {
    fail(what, "image data holds " + std::to_string(msg.data.size()) + " bytes for step " +
                   std::to_string(msg.step) + " × height " + std::to_string(msg.height) +
                   " (width " + std::to_string(msg.width) + ", " + escape_bytes(e) + ": step ≥ " +
                   std::to_string(row) + ")");
  }
  if (kind == Kind::kBayer &&
      (msg.width < 2 || msg.height < 2 || msg.width % 2 != 0 || msg.height % 2 != 0)) {
    fail(what, "Bayer image size " + std::to_string(msg.width) + "×" + std::to_string(msg.height) +
                   " must be even and at least 2×2");
  }
  if (kind == Kind::kMono16 && !(options.mono16_max > 0.0)) {
    fail(what, "mono16_max " + format_double(options.mono16_max) + " must be > 0");
  }
  img.t = io_detail::to_seconds(msg.header.stamp);
  img.exposure_s = 0.0;
  img.width = static_cast<int>(msg.width);
  img.height = static_cast<int>(msg.height);
  img.format = format;
  const std::size_t w = msg.width;
  switch (kind) {
    case Kind::kCopy:
      copy_rows(msg.data.data(), msg.step, static_cast<std::size_t>(row), msg.height, img);
      break;
    case Kind::kAlpha:
      img.data.resize(w * 3 * msg.height);
      for (std::uint32_t r = 0; r < msg.height; ++r) {
        const std::uint8_t* s = msg.data.data() + static_cast<std::size_t>(r) * msg.step;
        std::uint8_t* d = img.data.data() + static_cast<std::size_t>(r) * w * 3;
        for (std::size_t i = 0; i < w; ++i) std::memcpy(d + 3 * i, s + 4 * i, 3);
      }
      break;
    case Kind::kMono16: {
      img.data.resize(w * msg.height);
      const bool big = msg.is_bigendian != 0;
      for (std::uint32_t r = 0; r < msg.height; ++r) {
        const std::uint8_t* s = msg.data.data() + static_cast<std::size_t>(r) * msg.step;
        for (std::size_t i = 0; i < w; ++i) {
          const std::uint16_t v = big ? static_cast<std::uint16_t>((s[2 * i] << 8) | s[2 * i + 1])
                                      : static_cast<std::uint16_t>(s[2 * i] | (s[2 * i + 1] << 8));
          img.data[static_cast<std::size_t>(r) * w + i] = scale16(v, options.mono16_max);
        }
      }
      break;
    }
    case Kind::kBayer: {
#ifdef FIRE_LIVWO_IO_HAVE_OPENCV
      const cv::Mat raw(static_cast<int>(msg.height), static_cast<int>(msg.width), CV_8UC1,
                        const_cast<std::uint8_t*>(msg.data.data()), msg.step);
      cv::Mat bgr;
      cv::cvtColor(raw, bgr, bayer_code);
      from_mat(bgr, img);
#endif
      break;
    }
  }
  finish_colour(options, img);
}

void decode_compressed_image(const std::uint8_t* data, std::size_t size,
                             const ImageDecodeOptions& options, Image& img,
                             const std::string& what) {
  const auto msg = deserialize<sensor_msgs::CompressedImage>(data, size, what);
#ifdef FIRE_LIVWO_IO_HAVE_OPENCV
  std::uint32_t w = 0, h = 0;
  std::string why;
  if (!compressed_size(msg.data, w, h, why)) {
    fail(what, "format '" + escape_bytes(msg.format) + "': " + why);
  }
  if (w == 0 || h == 0 || w > kMaxImageSide || h > kMaxImageSide ||
      static_cast<std::uint64_t>(w) * h > kMaxImagePixels) {
    fail(what, "compressed image size " + std::to_string(w) + "×" + std::to_string(h) +
                   " (each side in [1, 65535], at most 64 Mpixel)");
  }
  if (!(options.mono16_max > 0.0)) {
    fail(what, "mono16_max " + format_double(options.mono16_max) + " must be > 0");
  }
  cv::Mat m;
  try {
    m = cv::imdecode(cv::Mat(1, static_cast<int>(msg.data.size()), CV_8UC1,
                             const_cast<std::uint8_t*>(msg.data.data())),
                     cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(what, std::string("does not decode: ") + e.what());
  }
  if (m.empty() || m.cols != static_cast<int>(w) || m.rows != static_cast<int>(h)) {
    fail(what, "the " + std::to_string(w) + "×" + std::to_string(h) + " image (format '" +
                   escape_bytes(msg.format) + "') does not decode");
  }
  if (m.depth() == CV_16U) {
    cv::Mat grey16 = m;
    if (m.channels() == 3) cv::cvtColor(m, grey16, cv::COLOR_BGR2GRAY);
    if (m.channels() == 4) cv::cvtColor(m, grey16, cv::COLOR_BGRA2GRAY);
    if (grey16.channels() != 1)
      fail(what, "16-bit image with " + std::to_string(m.channels()) + " channels");
    cv::Mat g8(grey16.rows, grey16.cols, CV_8UC1);
    for (int r = 0; r < grey16.rows; ++r) {
      for (int c = 0; c < grey16.cols; ++c) {
        g8.at<std::uint8_t>(r, c) = scale16(grey16.at<std::uint16_t>(r, c), options.mono16_max);
      }
    }
    m = g8;
  } else if (m.depth() != CV_8U) {
    fail(what, "decoded pixel depth " + std::to_string(m.depth()) + " (8 or 16 bit expected)");
  }
  if (m.channels() == 4) {
    cv::Mat bgr;
    cv::cvtColor(m, bgr, cv::COLOR_BGRA2BGR);
    m = bgr;
  } else if (m.channels() == 2) {
    cv::Mat grey;
    cv::extractChannel(m, grey, 0);
    m = grey;
  } else if (m.channels() != 1 && m.channels() != 3) {
    fail(what, "decoded image has " + std::to_string(m.channels()) + " channels");
  }
  img.t = io_detail::to_seconds(msg.header.stamp);
  img.exposure_s = 0.0;
  from_mat(m, img);
  finish_colour(options, img);
#else
  (void)options;
  (void)img;
  fail(what, "compressed images need OpenCV, which this build of fire_livwo lacks (format '" +
                 escape_bytes(msg.format) + "')");
#endif
}

// ---- IMU ----------------------------------------------------------------------------------

ImuSample decode_imu(const std::uint8_t* data, std::size_t size, const ImuDecodeOptions& options,
                     const std::string& what) {
  const auto msg = deserialize<sensor_msgs::Imu>(data, size, what);
  ImuSample x;
  x.t = io_detail::to_seconds(msg.header.stamp);
  x.gyro = Eigen::Vector3d(msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z);
  x.acc = Eigen::Vector3d(msg.linear_acceleration.x, msg.linear_acceleration.y,
                          msg.linear_acceleration.z);
  if (options.acc_unit == AccelerationUnit::kG) x.acc *= options.g_mps2;
  return x;
}

// ---- wheel --------------------------------------------------------------------------------

WheelTwist decode_wheel_twist(const std::uint8_t* data, std::size_t size, WheelMessageType type,
                              bool yaw_rate, const std::string& what) {
  switch (type) {
    case WheelMessageType::kOdometry: {
      const auto m = deserialize<nav_msgs::Odometry>(data, size, what);
      return twist_of(m.header, m.twist.twist, yaw_rate && !(m.twist.covariance[35] < 0.0), what);
    }
    case WheelMessageType::kTwistStamped: {
      const auto m = deserialize<geometry_msgs::TwistStamped>(data, size, what);
      return twist_of(m.header, m.twist, yaw_rate, what);
    }
    case WheelMessageType::kTwistWithCovarianceStamped: {
      const auto m = deserialize<geometry_msgs::TwistWithCovarianceStamped>(data, size, what);
      return twist_of(m.header, m.twist.twist, yaw_rate, what);
    }
  }
  fail(what, "unknown wheel message type");
}

WheelTwist decode_wheel_speed(const std::uint8_t* data, std::size_t size, const std::string& what) {
  const auto m = deserialize<geometry_msgs::TwistStamped>(data, size, what);
  WheelTwist w = twist_of(m.header, m.twist, false, what);
  w.v_W = Eigen::Vector3d(m.twist.linear.x, 0.0, 0.0);
  return w;
}

WheelTwist combine_wheel_pair(double t, double v_left_mps, double v_right_mps,
                              double track_width_m) {
  if (!(track_width_m > 0.0) || !std::isfinite(track_width_m)) {
    throw std::invalid_argument(
        "combine_wheel_pair: track_width_m = " + format_double(track_width_m) + ": must be > 0");
  }
  if (!std::isfinite(v_left_mps) || !std::isfinite(v_right_mps)) {
    throw std::invalid_argument("combine_wheel_pair: wheel speeds " + format_double(v_left_mps) +
                                ", " + format_double(v_right_mps) + " must be finite");
  }
  WheelTwist w;
  w.t = t;
  w.v_W = Eigen::Vector3d(0.5 * (v_left_mps + v_right_mps), 0.0, 0.0);
  w.yaw_rate = (v_right_mps - v_left_mps) / track_width_m;
  return w;
}

// ---- other --------------------------------------------------------------------------------

double decode_header_stamp(const std::uint8_t* data, std::size_t size, const std::string& what) {
  return io_detail::to_seconds(deserialize<std_msgs::Header>(data, size, what).stamp);
}

double decode_float64(const std::uint8_t* data, std::size_t size, const std::string& what) {
  return deserialize<std_msgs::Float64>(data, size, what).data;
}

}  // namespace fire_livwo
