// ROS1 bags of the five sensors (see bag_io.hpp). rosbag and the ROS message headers stay in
// this file.
#include <fire_livwo/io/bag_io.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64.h>

#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;

constexpr double kReorderWindowS = 1.0;   // header-stamp window for re-sorting recorded bags
constexpr std::size_t kMaxProblems = 20;  // problems kept in the report

// ---- time -------------------------------------------------------------------------------------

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

/// The double nearest to a ROS time (one correctly rounded division, so that a stamp that is
/// an integer number of nanoseconds reads back exactly).
double to_seconds(const ros::Time& t) {
  const long long ns =
      static_cast<long long>(t.sec) * 1000000000LL + static_cast<long long>(t.nsec);
  return static_cast<double>(ns) / 1e9;
}

/// Bag record time of a stamp: rosbag refuses times below ros::TIME_MIN (1 ns).
ros::Time bag_time(const ros::Time& stamp) { return stamp < ros::TIME_MIN ? ros::TIME_MIN : stamp; }

long long time_key(const ros::Time& t) {
  return static_cast<long long>(t.sec) * 1000000000LL + static_cast<long long>(t.nsec);
}

/// Sibling topic holding the camera exposure: "/camera/image_raw" → "/camera/exposure".
std::string exposure_topic(const std::string& camera_topic) {
  const auto slash = camera_topic.find_last_of('/');
  const std::string ns = slash == std::string::npos ? std::string() : camera_topic.substr(0, slash);
  return ns + "/exposure";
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
  if (c.point_step == 0 && c.width * c.height > 0) return "point_step is 0";
  const std::uint64_t n = static_cast<std::uint64_t>(c.width) * c.height;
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
      why << "field '" << f.name << "' has unknown datatype " << static_cast<int>(f.datatype);
      return why.str();
    }
    const std::uint64_t end =
        static_cast<std::uint64_t>(f.offset) +
        static_cast<std::uint64_t>(size) * std::max<std::uint32_t>(1, f.count);
    if (n > 0 && end > c.point_step) {
      why << "field '" << f.name << "' (offset " << f.offset << ", " << size
          << " bytes) does not fit in point_step " << c.point_step;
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

constexpr std::uint32_t kLidarStep = 22;  // x y z intensity (f32) ring (u16) time (f32)
constexpr std::uint32_t kRadarStep = 20;  // x y z doppler power (f32)

// An unordered (height 1), little-endian cloud of `count` points of `step` bytes, data sized.
sensor_msgs::PointCloud2 cloud_message(double t, const char* sensor, const char* frame_id,
                                       std::vector<PointField> fields, std::uint32_t step,
                                       std::size_t count) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = to_ros_time(t, sensor);
  msg.header.frame_id = frame_id;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(count);
  msg.fields = std::move(fields);
  msg.is_bigendian = false;
  msg.point_step = step;
  msg.row_step = step * msg.width;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  return msg;
}

sensor_msgs::PointCloud2 lidar_message(const LidarScan& scan) {
  sensor_msgs::PointCloud2 msg = cloud_message(
      scan.t, "LiDAR", "lidar",
      {make_field("x", 0, PointField::FLOAT32), make_field("y", 4, PointField::FLOAT32),
       make_field("z", 8, PointField::FLOAT32), make_field("intensity", 12, PointField::FLOAT32),
       make_field("ring", 16, PointField::UINT16), make_field("time", 18, PointField::FLOAT32)},
      kLidarStep, scan.points.size());
  bool dense = true;
  std::uint8_t* p = msg.data.data();
  for (const LidarPoint& q : scan.points) {
    put_f32(p + 0, q.p_L.x());
    put_f32(p + 4, q.p_L.y());
    put_f32(p + 8, q.p_L.z());
    put_f32(p + 12, q.intensity);
    put_u16(p + 16, q.ring);
    put_f32(p + 18, q.time_offset);
    dense = dense && q.p_L.allFinite();
    p += kLidarStep;
  }
  msg.is_dense = dense;
  return msg;
}

sensor_msgs::PointCloud2 radar_message(const RadarScan& scan) {
  sensor_msgs::PointCloud2 msg = cloud_message(
      scan.t, "radar", "radar",
      {make_field("x", 0, PointField::FLOAT32), make_field("y", 4, PointField::FLOAT32),
       make_field("z", 8, PointField::FLOAT32), make_field("doppler", 12, PointField::FLOAT32),
       make_field("power", 16, PointField::FLOAT32)},
      kRadarStep, scan.points.size());
  bool dense = true;
  std::uint8_t* p = msg.data.data();
  for (const RadarPoint& q : scan.points) {
    put_f32(p + 0, q.p_R.x());
    put_f32(p + 4, q.p_R.y());
    put_f32(p + 8, q.p_R.z());
    put_f32(p + 12, q.doppler);
    put_f32(p + 16, q.power);
    dense = dense && q.p_R.allFinite();
    p += kRadarStep;
  }
  msg.is_dense = dense;
  return msg;
}

sensor_msgs::Imu imu_message(const ImuSample& s) {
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

sensor_msgs::Image image_message(const Image& img) {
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

nav_msgs::Odometry wheel_message(const WheelTwist& w) {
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

// ---- structural check of a bag before librosbag-storage reads it ----------------------------
// librosbag-storage trusts the lengths and offsets in a bag: a damaged index or message record
// makes it read outside its buffers. This pass checks every record it will touch (file header,
// connections, chunk infos, chunk headers, index records and, in uncompressed chunks, every
// message record's lengths) with bounds-checked reads.

/// Random access to a file with bounds checks.
class CheckedFile {
 public:
  explicit CheckedFile(const std::string& path) : in_(path, std::ios::binary) {
    if (in_) {
      in_.seekg(0, std::ios::end);
      size_ = static_cast<std::uint64_t>(in_.tellg());
    }
  }
  [[nodiscard]] bool ok() const { return static_cast<bool>(in_); }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  bool read(std::uint64_t pos, void* dst, std::size_t n) {
    if (pos > size_ || n > size_ - pos) return false;
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount()) == n;
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

/// A record: header fields and where its data lies.
struct Record {
  std::map<std::string, std::string> fields;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end = 0;  // first byte after the record

  [[nodiscard]] bool has(const std::string& k, std::size_t bytes) const {
    const auto it = fields.find(k);
    return it != fields.end() && it->second.size() == bytes;
  }
  template <typename T>
  [[nodiscard]] T get(const std::string& k) const {
    T v{};
    std::memcpy(&v, fields.at(k).data(), sizeof(T));
    return v;
  }
  [[nodiscard]] int op() const {
    return has("op", 1) ? static_cast<unsigned char>(fields.at("op")[0]) : -1;
  }
};

/// Parses a ROS header block (4-byte length + "name=value", repeated).
std::string parse_fields(const std::string& block, std::map<std::string, std::string>* fields) {
  for (std::size_t i = 0; i < block.size();) {
    std::uint32_t len = 0;
    if (block.size() - i < 4) return "header field truncated";
    std::memcpy(&len, block.data() + i, 4);
    i += 4;
    if (len > block.size() - i) return "header field length beyond the header";
    const std::string field = block.substr(i, len);
    i += len;
    const auto eq = field.find('=');
    if (eq == std::string::npos) return "header field without '='";
    if (fields) (*fields)[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return "";
}

/// Reads the record at `pos`, which must end by `limit`. Returns "" or the reason it is bad.
std::string read_record(CheckedFile& f, std::uint64_t pos, std::uint64_t limit, Record& r,
                        bool want_fields = true) {
  std::uint32_t header_len = 0;
  if (limit > f.size()) limit = f.size();
  if (pos > limit || limit - pos < 8 || !f.read(pos, &header_len, 4))
    return "record beyond the end";
  if (header_len > limit - pos - 8) return "record header length beyond the end";
  std::string header(header_len, '\0');
  if (!f.read(pos + 4, header.data(), header_len)) return "record header unreadable";
  r.fields.clear();
  const std::string why = parse_fields(header, want_fields ? &r.fields : nullptr);
  if (!why.empty()) return why;
  if (!f.read(pos + 4 + header_len, &r.data_len, 4)) return "record data length unreadable";
  r.data_pos = pos + 8 + header_len;
  if (r.data_len > limit - r.data_pos) return "record data beyond the end";
  r.end = r.data_pos + r.data_len;
  return "";
}

/// Checks the message record at `offset` of an uncompressed chunk held in memory.
std::string check_message_record(const std::string& chunk, std::uint32_t offset) {
  std::uint32_t header_len = 0, data_len = 0;
  const std::size_t room = chunk.size() - offset;  // caller: offset + 8 <= chunk.size()
  std::memcpy(&header_len, chunk.data() + offset, 4);
  if (header_len > room - 8) return "record header length beyond the chunk";
  std::map<std::string, std::string> fields;
  const std::string why = parse_fields(chunk.substr(offset + 4, header_len), &fields);
  if (!why.empty()) return why;
  const auto op = fields.find("op");
  if (op == fields.end() || op->second.size() != 1 || op->second[0] != 0x02 ||
      fields["conn"].size() != 4 || fields["time"].size() != 8) {
    return "not a message record";
  }
  std::memcpy(&data_len, chunk.data() + offset + 4 + header_len, 4);
  if (data_len > room - 8 - header_len) return "record data beyond the chunk";
  return "";
}

/// Damaged messages found by the check: (topic, record time [ns]) → reason.
using DamagedMessages = std::map<std::pair<std::string, long long>, std::string>;

/// Checks a bag's structure. @throws std::runtime_error (naming the path) when librosbag-storage
/// could not read it safely; returns the individually damaged messages.
DamagedMessages check_bag_structure(const std::string& path) {
  const auto fail = [&](const std::string& why) -> std::runtime_error {
    return std::runtime_error("ROS bag '" + path + "' cannot be opened: " + why);
  };
  CheckedFile f(path);
  if (!f.ok()) throw fail("the file cannot be read");
  char magic[13];
  if (!f.read(0, magic, 13) || std::memcmp(magic, "#ROSBAG V2.0\n", 13) != 0) {
    throw fail("not a ROS bag of format 2.0");
  }
  Record head;
  std::string why = read_record(f, 13, f.size(), head);
  if (!why.empty() || head.op() != 0x03 || !head.has("index_pos", 8) ||
      !head.has("conn_count", 4) || !head.has("chunk_count", 4)) {
    throw fail("damaged file header" + (why.empty() ? "" : ": " + why));
  }
  const auto index_pos = head.get<std::uint64_t>("index_pos");
  const auto conn_count = head.get<std::uint32_t>("conn_count");
  const auto chunk_count = head.get<std::uint32_t>("chunk_count");
  if (index_pos == 0 || index_pos >= f.size()) {
    throw fail(
        "the index is missing (truncated or unfinished bag; `rosbag reindex` may repair it)");
  }
  std::map<std::uint32_t, std::string> topics;
  std::uint64_t pos = index_pos;
  for (std::uint32_t i = 0; i < conn_count; ++i) {
    Record c;
    why = read_record(f, pos, f.size(), c);
    if (!why.empty() || c.op() != 0x07 || !c.has("conn", 4) || !c.fields.count("topic")) {
      throw fail("damaged connection record " + std::to_string(i) +
                 (why.empty() ? "" : ": " + why));
    }
    std::string conn_header(c.data_len, '\0');  // the connection header: fields too
    if (!f.read(c.data_pos, conn_header.data(), c.data_len) ||
        !parse_fields(conn_header, nullptr).empty()) {
      throw fail("damaged connection header " + std::to_string(i));
    }
    topics[c.get<std::uint32_t>("conn")] = c.fields.at("topic");
    pos = c.end;
  }
  struct ChunkRef {
    std::uint64_t pos;
    std::uint32_t connections;
  };
  std::vector<ChunkRef> chunks;
  for (std::uint32_t i = 0; i < chunk_count; ++i) {
    Record ci;
    why = read_record(f, pos, f.size(), ci);
    if (!why.empty() || ci.op() != 0x06 || !ci.has("chunk_pos", 8) || !ci.has("count", 4) ||
        !ci.has("ver", 4) || ci.get<std::uint32_t>("ver") != 1 ||
        ci.data_len != 8ull * ci.get<std::uint32_t>("count")) {
      throw fail("damaged chunk info record " + std::to_string(i) +
                 (why.empty() ? "" : ": " + why));
    }
    chunks.push_back({ci.get<std::uint64_t>("chunk_pos"), ci.get<std::uint32_t>("count")});
    pos = ci.end;
  }
  DamagedMessages damaged;
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    const std::string where =
        "chunk " + std::to_string(k) + " at byte " + std::to_string(chunks[k].pos);
    Record chunk;
    why = read_record(f, chunks[k].pos, index_pos, chunk);
    if (!why.empty() || chunk.op() != 0x05 || !chunk.has("size", 4) ||
        !chunk.fields.count("compression")) {
      throw fail("damaged " + where + (why.empty() ? "" : ": " + why));
    }
    const std::string compression = chunk.fields.at("compression");
    const auto size = chunk.get<std::uint32_t>("size");  // uncompressed
    const bool plain = compression == "none";
    if (plain && size != chunk.data_len) {
      throw fail(where + ": size " + std::to_string(size) + " ≠ data length " +
                 std::to_string(chunk.data_len));
    }
    if (!plain && compression != "bz2" && compression != "lz4") {
      throw fail(where + ": unknown compression '" + compression + "'");
    }
    pos = chunk.end;
    std::string data;  // an uncompressed chunk, read once: its message records are checked here
    if (plain) {
      data.resize(chunk.data_len);
      if (!f.read(chunk.data_pos, data.data(), data.size())) throw fail(where + " unreadable");
    }
    for (std::uint32_t c = 0; c < chunks[k].connections; ++c) {
      Record ix;
      why = read_record(f, pos, index_pos, ix);
      if (!why.empty() || ix.op() != 0x04 || !ix.has("ver", 4) ||
          ix.get<std::uint32_t>("ver") != 1 || !ix.has("conn", 4) || !ix.has("count", 4) ||
          ix.data_len != 12ull * ix.get<std::uint32_t>("count") ||
          !topics.count(ix.get<std::uint32_t>("conn"))) {
        throw fail("damaged index record after " + where + (why.empty() ? "" : ": " + why));
      }
      const std::string& topic = topics.at(ix.get<std::uint32_t>("conn"));
      std::vector<std::uint8_t> entries(ix.data_len);
      if (!f.read(ix.data_pos, entries.data(), entries.size())) throw fail("index unreadable");
      for (std::size_t e = 0; e < entries.size(); e += 12) {
        std::uint32_t sec, nsec, offset;
        std::memcpy(&sec, entries.data() + e, 4);
        std::memcpy(&nsec, entries.data() + e + 4, 4);
        std::memcpy(&offset, entries.data() + e + 8, 4);
        const long long key = static_cast<long long>(sec) * 1000000000LL + nsec;
        std::string bad;
        if (offset >= size || size - offset < 8) {
          bad = "its index entry points outside " + where;
        } else if (plain) {
          bad = check_message_record(data, offset);
          if (!bad.empty()) bad = "damaged message record in " + where + ": " + bad;
        }
        if (!bad.empty()) damaged.emplace(std::make_pair(topic, key), bad);
      }
      pos = ix.end;
    }
  }
  return damaged;
}

}  // namespace

// ================================ writer ========================================================

struct BagWriter::Impl {
  std::string path;
  BagTopics topics;
  std::string exposure;
  rosbag::Bag bag;
  bool open = false;
};

BagWriter::BagWriter(const std::string& path, BagTopics topics) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->topics = std::move(topics);
  impl_->exposure = exposure_topic(impl_->topics.camera);
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
    impl_->bag.setCompression(rosbag::compression::Uncompressed);
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be created: " + e.what());
  }
  impl_->open = true;
}

void BagWriter::write(const Measurement& m) {
  Impl& s = *impl_;
  if (!s.open) throw std::runtime_error("BagWriter '" + s.path + "': write after close()");
  try {
    switch (kind_of(m)) {
      case SensorKind::kImu: {
        const auto msg = imu_message(std::get<ImuSample>(m));
        s.bag.write(s.topics.imu, bag_time(msg.header.stamp), msg);
        break;
      }
      case SensorKind::kLidar: {
        const auto msg = lidar_message(std::get<LidarScan>(m));
        s.bag.write(s.topics.lidar, bag_time(msg.header.stamp), msg);
        break;
      }
      case SensorKind::kRadar: {
        const auto msg = radar_message(std::get<RadarScan>(m));
        s.bag.write(s.topics.radar, bag_time(msg.header.stamp), msg);
        break;
      }
      case SensorKind::kCamera: {
        const Image& img = std::get<Image>(m);
        const auto msg = image_message(img);
        std_msgs::Float64 exposure;
        exposure.data = img.exposure_s;
        s.bag.write(s.exposure, bag_time(msg.header.stamp), exposure);
        s.bag.write(s.topics.camera, bag_time(msg.header.stamp), msg);
        break;
      }
      case SensorKind::kWheel: {
        const auto msg = wheel_message(std::get<WheelTwist>(m));
        s.bag.write(s.topics.wheel, bag_time(msg.header.stamp), msg);
        break;
      }
    }
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error("BagWriter '" + s.path + "': " + e.what());
  }
}

void BagWriter::close() {
  if (!impl_ || !impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw std::runtime_error("BagWriter '" + impl_->path + "': closing failed: " + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {
  }
}

// ================================ reader ========================================================

namespace {

/// A decoded measurement waiting in the re-sorting queue.
struct Pending {
  long long stamp_ns = 0;
  int kind = 0;
  std::uint64_t seq = 0;
  Measurement m;
};
struct PendingLater {
  bool operator()(const Pending& a, const Pending& b) const {
    if (a.stamp_ns != b.stamp_ns) return a.stamp_ns > b.stamp_ns;
    if (a.kind != b.kind) return a.kind > b.kind;
    return a.seq > b.seq;
  }
};

}  // namespace

struct BagReader::Impl {
  std::string path;
  BagTopics topics;
  std::string exposure;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool source_done = false;
  std::map<long long, double> exposures;  // bag time [ns] → exposure [s]
  std::priority_queue<Pending, std::vector<Pending>, PendingLater> queue;
  std::uint64_t seq = 0;
  long long newest_ns = std::numeric_limits<long long>::min();
  long long last_emitted_ns = std::numeric_limits<long long>::min();
  std::map<std::string, long long> last_on_topic;
  DamagedMessages damaged;  // found by check_bag_structure()
};

namespace {

void add_problem(BagReadReport& r, const std::string& topic, const std::string& stamp,
                 const std::string& reason) {
  if (r.problems.size() < kMaxProblems) {
    r.problems.push_back("topic '" + topic + "' stamp " + stamp + " s: " + reason);
  }
}

std::string stamp_text(const ros::Time& t) { return format_double(to_seconds(t)); }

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

template <typename Msg>
bool walk(Walker& w);
template <>
bool walk<std_msgs::Float64>(Walker& w) {
  return w.skip(8);
}
template <>
bool walk<sensor_msgs::Imu>(Walker& w) {
  return w.header() && w.skip(32 + 72 + 24 + 72 + 24 + 72);
}
template <>
bool walk<nav_msgs::Odometry>(Walker& w) {
  return w.header() && w.array(1) && w.skip(24 + 32 + 288) && w.skip(48 + 288);
}
template <>
bool walk<sensor_msgs::Image>(Walker& w) {
  return w.header() && w.skip(8) && w.array(1) && w.skip(1 + 4) && w.array(1);
}
template <>
bool walk<sensor_msgs::PointCloud2>(Walker& w) {
  std::uint32_t fields = 0;
  if (!(w.header() && w.skip(8) && w.u32(fields))) return false;
  for (std::uint32_t i = 0; i < fields; ++i) {
    if (!(w.array(1) && w.skip(4 + 1 + 4))) return false;
  }
  return w.skip(1 + 4 + 4) && w.array(1) && w.skip(1);
}

template <typename Msg>
boost::shared_ptr<Msg> instantiate(const rosbag::MessageInstance& mi, std::string& why) {
  const std::string expected = ros::message_traits::datatype<Msg>();
  if (mi.getDataType() != expected) {
    why = "message type '" + mi.getDataType() + "', expected '" + expected + "'";
    return {};
  }
  if (mi.getMD5Sum() != ros::message_traits::md5sum<Msg>()) {
    why = "message definition (md5sum " + mi.getMD5Sum() + ") differs from " + expected + "'s";
    return {};
  }
  try {
    std::vector<std::uint8_t> raw(mi.size());
    ros::serialization::OStream out(raw.data(), static_cast<std::uint32_t>(raw.size()));
    mi.write(out);
    Walker w(raw.data(), raw.size());
    if (!walk<Msg>(w) || !w.done()) {
      why = "cannot be decoded as " + expected + ": its " + std::to_string(raw.size()) +
            " bytes do not match the message layout";
      return {};
    }
    auto p = boost::make_shared<Msg>();
    ros::serialization::IStream in(raw.data(), static_cast<std::uint32_t>(raw.size()));
    ros::serialization::deserialize(in, *p);
    return p;
  } catch (const std::exception& e) {
    why = std::string("cannot be decoded: ") + e.what();
  } catch (...) {
    why = "cannot be decoded";
  }
  return {};
}

bool decode_lidar(const sensor_msgs::PointCloud2& c, LidarScan& scan, std::string& why) {
  why = check_cloud(c);
  if (!why.empty()) return false;
  const FieldReader fx = find_field(c, {"x"}), fy = find_field(c, {"y"}), fz = find_field(c, {"z"});
  if (!fx.present() || !fy.present() || !fz.present()) {
    why = "the cloud lacks one of the fields x, y, z";
    return false;
  }
  const FieldReader fi = find_field(c, {"intensity", "reflectivity"});
  const FieldReader fr = find_field(c, {"ring", "line"});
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
  scan.points.clear();
  scan.points.reserve(static_cast<std::size_t>(c.width) * c.height);
  for_each_point(c, [&](const std::uint8_t* p) {
    LidarPoint q;
    if (fast) {
      q.p_L = Eigen::Vector3f(load<float>(p + fx.offset, false), load<float>(p + fy.offset, false),
                              load<float>(p + fz.offset, false));
    } else {
      q.p_L = Eigen::Vector3f(fx.as_float(p, swap), fy.as_float(p, swap), fz.as_float(p, swap));
    }
    if (fi.present()) q.intensity = fi.as_float(p, swap);
    if (fr.present()) {
      const double ring = fr.as_double(p, swap);
      q.ring = ring >= 0.0 && ring <= 65535.0 ? static_cast<std::uint16_t>(ring) : 0;
    }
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
  why = check_cloud(c);
  if (!why.empty()) return false;
  const FieldReader fx = find_field(c, {"x"}), fy = find_field(c, {"y"}), fz = find_field(c, {"z"});
  if (!fx.present() || !fy.present() || !fz.present()) {
    why = "the cloud lacks one of the fields x, y, z";
    return false;
  }
  const FieldReader fd = find_field(c, {"doppler", "velocity", "v_r", "range_rate"});
  const FieldReader fp = find_field(c, {"power", "snr", "rcs", "intensity"});
  const bool swap = c.is_bigendian != 0;
  scan.t = to_seconds(c.header.stamp);
  scan.points.clear();
  scan.points.reserve(static_cast<std::size_t>(c.width) * c.height);
  for_each_point(c, [&](const std::uint8_t* p) {
    RadarPoint q;
    q.p_R = Eigen::Vector3f(fx.as_float(p, swap), fy.as_float(p, swap), fz.as_float(p, swap));
    if (fd.present()) q.doppler = fd.as_float(p, swap);
    if (fp.present()) q.power = fp.as_float(p, swap);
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
    why = "unsupported image encoding '" + msg.encoding + "' (mono8, rgb8, bgr8)";
    return false;
  }
  const std::uint64_t row = static_cast<std::uint64_t>(msg.width) * bytes_per_pixel(format);
  if (msg.width == 0 || msg.height == 0 || msg.width > 65535 || msg.height > 65535) {
    why = "image size " + std::to_string(msg.width) + "×" + std::to_string(msg.height);
    return false;
  }
  if (msg.step < row || msg.data.size() != static_cast<std::uint64_t>(msg.step) * msg.height) {
    why = "image data holds " + std::to_string(msg.data.size()) + " bytes for step " +
          std::to_string(msg.step) + " × height " + std::to_string(msg.height) + " (width " +
          std::to_string(msg.width) + ", " + msg.encoding + ")";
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

}  // namespace

BagReader::BagReader(const std::string& path, BagTopics topics) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  s.topics = std::move(topics);
  s.exposure = exposure_topic(s.topics.camera);
  s.damaged = check_bag_structure(path);  // throws when the bag cannot be read safely
  try {
    s.bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be opened: " + e.what());
  } catch (...) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be opened");
  }
  try {
    rosbag::View exposures(s.bag, rosbag::TopicQuery(s.exposure));
    for (const rosbag::MessageInstance& mi : exposures) {
      if (s.damaged.count({mi.getTopic(), time_key(mi.getTime())})) continue;
      std::string why;
      const auto msg = instantiate<std_msgs::Float64>(mi, why);
      if (msg) s.exposures[time_key(mi.getTime())] = msg->data;
    }
    s.view = std::make_unique<rosbag::View>(s.bag);
    s.it = s.view->begin();
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be read: " + e.what());
  }
}

BagReader::~BagReader() = default;

const BagReadReport& BagReader::report() const { return report_; }

bool BagReader::next(Measurement& m) {
  Impl& s = *impl_;
  BagReadReport& r = report_;
  const long long window_ns = static_cast<long long>(kReorderWindowS * 1e9);
  for (;;) {
    // Release the oldest decoded measurement once nothing earlier can still arrive.
    if (!s.queue.empty() && (s.source_done || s.queue.top().stamp_ns + window_ns <= s.newest_ns)) {
      Pending p = s.queue.top();
      s.queue.pop();
      if (p.stamp_ns < s.last_emitted_ns) {
        ++r.skipped_backwards;
        const std::string* names[] = {&s.topics.imu, &s.topics.lidar, &s.topics.radar,
                                      &s.topics.camera, &s.topics.wheel};
        add_problem(r, *names[p.kind], format_double(stamp_of(p.m)),
                    "stamped before an earlier message (more than " +
                        format_double(kReorderWindowS) + " s out of order)");
        continue;
      }
      s.last_emitted_ns = p.stamp_ns;
      m = std::move(p.m);
      ++r.messages_read;
      return true;
    }
    if (s.source_done) return false;
    // Read the next message of the bag.
    try {
      if (s.it == s.view->end()) {
        s.source_done = true;
        continue;
      }
      const rosbag::MessageInstance& mi = *s.it;
      const std::string topic = mi.getTopic();
      int kind = -1;
      if (topic == s.topics.imu)
        kind = 0;
      else if (topic == s.topics.lidar)
        kind = 1;
      else if (topic == s.topics.radar)
        kind = 2;
      else if (topic == s.topics.camera)
        kind = 3;
      else if (topic == s.topics.wheel)
        kind = 4;
      if (kind < 0) {
        if (topic != s.exposure) ++r.skipped_unknown_topic;
        ++s.it;
        continue;
      }
      const ros::Time record_time = mi.getTime();
      if (!s.damaged.empty()) {
        const auto bad = s.damaged.find({topic, time_key(record_time)});
        if (bad != s.damaged.end()) {
          ++r.skipped_malformed;
          add_problem(r, topic, stamp_text(record_time), bad->second);
          ++s.it;
          continue;
        }
      }
      std::string why;
      Measurement out;
      ros::Time stamp = record_time;
      bool ok = false;
      switch (kind) {
        case 0: {
          const auto msg = instantiate<sensor_msgs::Imu>(mi, why);
          if (msg) {
            ImuSample x;
            stamp = msg->header.stamp;
            x.t = to_seconds(stamp);
            x.gyro = Eigen::Vector3d(msg->angular_velocity.x, msg->angular_velocity.y,
                                     msg->angular_velocity.z);
            x.acc = Eigen::Vector3d(msg->linear_acceleration.x, msg->linear_acceleration.y,
                                    msg->linear_acceleration.z);
            out = x;
            ok = true;
          }
          break;
        }
        case 1: {
          const auto msg = instantiate<sensor_msgs::PointCloud2>(mi, why);
          if (msg) {
            stamp = msg->header.stamp;
            LidarScan x;
            ok = decode_lidar(*msg, x, why);
            if (ok) out = std::move(x);
          }
          break;
        }
        case 2: {
          const auto msg = instantiate<sensor_msgs::PointCloud2>(mi, why);
          if (msg) {
            stamp = msg->header.stamp;
            RadarScan x;
            ok = decode_radar(*msg, x, why);
            if (ok) out = std::move(x);
          }
          break;
        }
        case 3: {
          const auto msg = instantiate<sensor_msgs::Image>(mi, why);
          if (msg) {
            stamp = msg->header.stamp;
            Image x;
            ok = decode_image(*msg, x, why);
            if (ok) {
              const auto e = s.exposures.find(time_key(mi.getTime()));
              x.exposure_s = e == s.exposures.end() ? 0.0 : e->second;
              out = std::move(x);
            }
          }
          break;
        }
        default: {
          const auto msg = instantiate<nav_msgs::Odometry>(mi, why);
          if (msg) {
            stamp = msg->header.stamp;
            WheelTwist x;
            x.t = to_seconds(stamp);
            const auto& v = msg->twist.twist.linear;
            x.v_W = Eigen::Vector3d(v.x, v.y, v.z);
            if (!(msg->twist.covariance[35] < 0.0)) x.yaw_rate = msg->twist.twist.angular.z;
            out = x;
            ok = true;
          }
          break;
        }
      }
      ++s.it;  // `mi` is not valid past this point
      if (!ok) {
        ++r.skipped_malformed;
        add_problem(r, topic, stamp_text(stamp), why);
        continue;
      }
      const long long key = time_key(stamp);
      if (key == 0 && time_key(record_time) > 1000000000LL) {
        // A zero header stamp recorded at a real time: the driver left it unset.
        ++r.skipped_malformed;
        add_problem(r, topic, "0",
                    "header.stamp is zero (recorded at " + stamp_text(record_time) +
                        " s): the driver left it unset");
        continue;
      }
      auto last = s.last_on_topic.find(topic);
      if (last != s.last_on_topic.end() && key < last->second) {
        ++r.skipped_backwards;
        add_problem(r, topic, stamp_text(stamp),
                    "stamped before the previous message on its topic (" +
                        format_double(static_cast<double>(last->second) / 1e9) + " s)");
        continue;
      }
      s.last_on_topic[topic] = key;
      s.newest_ns = std::max(s.newest_ns, key);
      s.queue.push(Pending{key, kind, s.seq++, std::move(out)});
    } catch (const std::exception& e) {
      // The bag itself is damaged past this point (chunk or index unreadable): stop reading.
      ++r.skipped_malformed;
      add_problem(r, "<bag>", "?", std::string("reading stopped: ") + e.what());
      s.source_done = true;
    } catch (...) {
      ++r.skipped_malformed;
      add_problem(r, "<bag>", "?", "reading stopped: unknown error");
      s.source_done = true;
    }
  }
}

}  // namespace fire_livwo
