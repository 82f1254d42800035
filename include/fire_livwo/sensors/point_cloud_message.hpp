#pragma once
/// @file A point cloud as a driver published it (the layout of sensor_msgs/PointCloud2, without
/// ROS): named fields at byte offsets, one record of `point_step` bytes per point. Readers keep
/// every field, so a per-sensor field mapping (radar/radar_cloud_decoder.hpp) can pick Doppler,
/// power or SNR by name after the fact.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace fire_livwo {

/// Datatype codes of a field (the values of sensor_msgs/PointField).
enum class PointFieldType : std::uint8_t {
  kInt8 = 1,
  kUint8 = 2,
  kInt16 = 3,
  kUint16 = 4,
  kInt32 = 5,
  kUint32 = 6,
  kFloat32 = 7,
  kFloat64 = 8
};

/// Bytes of one value of a datatype code; 0 for an unknown code.
inline int point_field_size(std::uint8_t datatype) {
  switch (datatype) {
    case 1:
    case 2:
      return 1;
    case 3:
    case 4:
      return 2;
    case 5:
    case 6:
    case 7:
      return 4;
    case 8:
      return 8;
    default:
      return 0;
  }
}

/// One named field of a point record.
struct PointFieldInfo {
  std::string name;           ///< e.g. "x", "velocity", "snr_db"
  std::uint32_t offset = 0;   ///< byte offset inside a point record
  std::uint8_t datatype = 7;  ///< PointFieldType code
  std::uint32_t count = 1;    ///< values of the field (only the first is read)
};

/// A cloud's bytes and layout. `t` is the stamp the reader resolved (header stamp, or the
/// trigger's when the driver leaves the header stamp unset); `header_stamp` is the raw one.
struct PointCloudMessage {
  double t = 0.0;                      ///< resolved scan stamp [s]
  double header_stamp = 0.0;           ///< header.stamp as published [s]
  double record_time = 0.0;            ///< bag record time [s] (another clock; for messages only)
  std::string frame_id;                ///< header.frame_id
  std::uint32_t height = 1;            ///< rows
  std::uint32_t width = 0;             ///< points per row
  std::uint32_t point_step = 0;        ///< bytes per point
  std::uint32_t row_step = 0;          ///< bytes per row
  bool is_bigendian = false;           ///< byte order of the values
  std::vector<PointFieldInfo> fields;  ///< layout of a point record
  std::vector<std::uint8_t> data;      ///< row_step × height bytes

  /// Number of points (width × height).
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  /// The field called `name`, or nullptr.
  [[nodiscard]] const PointFieldInfo* field(const std::string& name) const {
    for (const auto& f : fields) {
      if (f.name == name) return &f;
    }
    return nullptr;
  }
  /// The field names, space separated (for error messages).
  [[nodiscard]] std::string field_names() const {
    std::string s;
    for (const auto& f : fields) s += (s.empty() ? "" : " ") + f.name;
    return s.empty() ? "<none>" : s;
  }
  /// "" when the layout is consistent (sizes, offsets, known datatypes), else the reason.
  [[nodiscard]] std::string layout_problem() const {
    const std::uint64_t n = size();
    if (n > 0 && point_step == 0) return "point_step is 0";
    if (static_cast<std::uint64_t>(row_step) < static_cast<std::uint64_t>(width) * point_step) {
      return "row_step " + std::to_string(row_step) + " < width " + std::to_string(width) +
             " x point_step " + std::to_string(point_step);
    }
    const std::uint64_t expected = static_cast<std::uint64_t>(row_step) * height;
    if (data.size() != expected) {
      return "data holds " + std::to_string(data.size()) + " bytes, but row_step " +
             std::to_string(row_step) + " x height " + std::to_string(height) + " = " +
             std::to_string(expected);
    }
    for (const auto& f : fields) {
      const int s = point_field_size(f.datatype);
      if (s == 0) {
        return "field '" + f.name + "' has unknown datatype " + std::to_string(f.datatype);
      }
      if (n > 0 &&
          static_cast<std::uint64_t>(f.offset) + static_cast<std::uint64_t>(s) > point_step) {
        return "field '" + f.name + "' (offset " + std::to_string(f.offset) + ", " +
               std::to_string(s) + " bytes) does not fit in point_step " +
               std::to_string(point_step);
      }
    }
    return "";
  }
  /// Start of point i's record (row-major, honouring row_step). Requires a consistent layout
  /// and i < size().
  [[nodiscard]] const std::uint8_t* point(std::size_t i) const {
    const std::size_t row = i / width;
    const std::size_t col = i % width;
    return data.data() + row * row_step + col * point_step;
  }
  /// The first value of field f in the record at `p`, converted to double. Requires a
  /// consistent layout.
  [[nodiscard]] double value(const std::uint8_t* p, const PointFieldInfo& f) const {
    const std::uint8_t* q = p + f.offset;
    switch (f.datatype) {
      case 1:
        return load<std::int8_t>(q);
      case 2:
        return load<std::uint8_t>(q);
      case 3:
        return load<std::int16_t>(q);
      case 4:
        return load<std::uint16_t>(q);
      case 5:
        return load<std::int32_t>(q);
      case 6:
        return load<std::uint32_t>(q);
      case 7:
        return static_cast<double>(load<float>(q));
      case 8:
        return load<double>(q);
      default:
        return 0.0;
    }
  }

 private:
  template <typename T>
  [[nodiscard]] T load(const std::uint8_t* q) const {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, q, sizeof(T));
    if (is_bigendian) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

}  // namespace fire_livwo
