/// @file PCD export/import of map points through PCL (fire_livwo::map_io).
#include <fire_livwo/map/pcd_io.hpp>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fire_livwo/core/detail/escape.hpp>
#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace detail {
/// PCD record of a map point: x y z (float32) and source (uint8).
struct EIGEN_ALIGN16 PcdMapPoint {
  PCL_ADD_POINT4D;
  std::uint8_t source;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

/// What the header of a PCD file promises, checked before PCL parses the file: PCL 1.13's
/// PCDReader dereferences missing fields of a malformed header (a text file that is not a PCD
/// crashes it), so a file is handed to PCL only when its header is complete and consistent.
struct PcdHeaderCheck {
  bool ok = false;
  std::string problem;
  std::uint64_t points = 0;
};

inline PcdHeaderCheck check_pcd_header(const std::string& path) {
  PcdHeaderCheck r;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.problem = "cannot open";
    return r;
  }
  std::size_t n_fields = 0, n_size = 0, n_type = 0, n_count = 0;
  std::uint64_t record_bytes = 0, width = 0, height = 1;
  std::vector<std::uint64_t> sizes, counts;
  bool has_points = false, has_width = false;
  std::string line, data;
  std::streamoff data_offset = 0;
  for (int lines = 0; lines < 64 && std::getline(in, line); ++lines) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::vector<std::string> values;
    for (std::string v; ls >> v;) values.push_back(v);
    try {
      if (key == "FIELDS") {
        n_fields = values.size();
      } else if (key == "SIZE") {
        n_size = values.size();
        for (const auto& v : values) sizes.push_back(std::stoull(v));
      } else if (key == "TYPE") {
        n_type = values.size();
      } else if (key == "COUNT") {
        n_count = values.size();
        for (const auto& v : values) counts.push_back(std::stoull(v));
      } else if (key == "WIDTH" && values.size() == 1) {
        width = std::stoull(values[0]);
        has_width = true;
      } else if (key == "HEIGHT" && values.size() == 1) {
        height = std::stoull(values[0]);
      } else if (key == "POINTS" && values.size() == 1) {
        r.points = std::stoull(values[0]);
        has_points = true;
      } else if (key == "DATA" && values.size() == 1) {
        data = values[0];
        data_offset = static_cast<std::streamoff>(in.tellg());
        break;
      } else if (key != "VERSION" && key != "VIEWPOINT") {
        r.problem = "unexpected header line '" + detail::escape_bytes(line, 60) + "'";
        return r;
      }
    } catch (const std::exception&) {
      r.problem = "bad number in header line '" + detail::escape_bytes(line, 60) + "'";
      return r;
    }
  }
  if (n_fields == 0 || n_size != n_fields || n_type != n_fields ||
      (n_count != 0 && n_count != n_fields) || !has_points || !has_width || data.empty()) {
    r.problem = "incomplete or inconsistent PCD header";
    return r;
  }
  if (data != "ascii" && data != "binary" && data != "binary_compressed") {
    r.problem = "unknown DATA type '" + detail::escape_bytes(data, 60) + "'";
    return r;
  }
  if (width * height != r.points) {
    r.problem = "WIDTH x HEIGHT differs from POINTS";
    return r;
  }
  for (std::size_t i = 0; i < n_fields; ++i)
    record_bytes += sizes[i] * (counts.empty() ? 1 : counts[i]);
  if (data == "binary") {
    std::error_code ec;
    const auto file_size = std::filesystem::file_size(path, ec);
    if (ec || file_size < static_cast<std::uint64_t>(data_offset) + r.points * record_bytes) {
      r.problem = "binary data shorter than POINTS x record size";
      return r;
    }
  }
  r.ok = true;
  return r;
}

}  // namespace detail
}  // namespace fire_livwo

POINT_CLOUD_REGISTER_POINT_STRUCT(fire_livwo::detail::PcdMapPoint,
                                  (float, x, x)(float, y, y)(float, z, z)(std::uint8_t, source,
                                                                          source))

namespace fire_livwo {

namespace {

/// Checks the header, then parses the file into `blob`; false for a file of 0 points.
bool read_pcd_blob(const std::string& path, pcl::PCLPointCloud2& blob) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("fire_livwo: cannot read PCD file '" + path +
                             "': no such regular file");
  }
  const detail::PcdHeaderCheck header = detail::check_pcd_header(path);
  if (!header.ok) {
    throw std::runtime_error("fire_livwo: cannot read PCD file '" + path + "': " + header.problem);
  }
  if (header.points == 0) return false;
  int rc = -1;
  try {
    pcl::PCDReader reader;
    rc = reader.read(path, blob);
  } catch (const pcl::PCLException& e) {
    throw std::runtime_error("fire_livwo: cannot read PCD file '" + path +
                             "': " + e.detailedMessage());
  }
  if (rc != 0) throw std::runtime_error("fire_livwo: cannot read PCD file '" + path + "'");
  return true;
}

/// Writes `cloud` as a binary PCD (an ASCII header when it is empty: PCL refuses to write an
/// empty binary cloud, and 0 points in ASCII is valid).
template <class Cloud>
void write_pcd(const std::string& path, const Cloud& cloud) {
  int rc = -1;
  try {
    rc = cloud.empty() ? pcl::io::savePCDFileASCII(path, cloud)
                       : pcl::io::savePCDFileBinary(path, cloud);
  } catch (const pcl::PCLException& e) {
    throw std::runtime_error("fire_livwo: cannot write PCD file '" + path +
                             "': " + e.detailedMessage());
  }
  if (rc != 0) throw std::runtime_error("fire_livwo: cannot write PCD file '" + path + "'");
}

}  // namespace

void write_points_pcd(const std::string& path, const std::vector<ExportedPoint>& points) {
  pcl::PointCloud<detail::PcdMapPoint> cloud;
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto& q = cloud[i];
    q.x = static_cast<float>(points[i].p_G.x());
    q.y = static_cast<float>(points[i].p_G.y());
    q.z = static_cast<float>(points[i].p_G.z());
    q.data[3] = 1.0f;
    q.source = static_cast<std::uint8_t>(points[i].source);
  }
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = false;
  write_pcd(path, cloud);
}

void save_map_pcd(const std::string& path, const VoxelMap& map) {
  write_points_pcd(path, map.export_points());
}

std::vector<ExportedPoint> read_points_pcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  if (!read_pcd_blob(path, blob)) return {};
  bool has_xyz[3] = {false, false, false};
  const pcl::PCLPointField* source_field = nullptr;
  for (const auto& f : blob.fields) {
    if (f.name == "x") has_xyz[0] = true;
    if (f.name == "y") has_xyz[1] = true;
    if (f.name == "z") has_xyz[2] = true;
    if (f.name == "source" && f.datatype == pcl::PCLPointField::UINT8) source_field = &f;
  }
  if (!(has_xyz[0] && has_xyz[1] && has_xyz[2])) {
    throw std::runtime_error("fire_livwo: cannot read PCD file '" + path +
                             "': it has no x y z fields");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  std::vector<ExportedPoint> out(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out[i].p_G = cloud[i].getVector3fMap().cast<double>();
  }
  if (source_field != nullptr) {
    for (std::uint32_t row = 0; row < blob.height; ++row) {
      for (std::uint32_t col = 0; col < blob.width; ++col) {
        const std::size_t i = static_cast<std::size_t>(row) * blob.width + col;
        const std::size_t at = static_cast<std::size_t>(row) * blob.row_step +
                               static_cast<std::size_t>(col) * blob.point_step +
                               source_field->offset;
        if (i < out.size() && at < blob.data.size() && blob.data[at] == 1) {
          out[i].source = PointSource::kRadar;
        }
      }
    }
  }
  return out;
}

void write_coloured_pcd(const std::string& path, const std::vector<ColouredPoint>& points) {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    pcl::PointXYZRGB& q = cloud[i];
    q.x = points[i].p_G.x();
    q.y = points[i].p_G.y();
    q.z = points[i].p_G.z();
    q.r = points[i].r;
    q.g = points[i].g;
    q.b = points[i].b;
  }
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  write_pcd(path, cloud);
}

std::vector<ColouredPoint> read_coloured_pcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  if (!read_pcd_blob(path, blob)) return {};
  const bool has_rgb = std::any_of(blob.fields.begin(), blob.fields.end(), [](const auto& f) {
    return f.name == "rgb" || f.name == "rgba";
  });
  if (!has_rgb) {
    throw std::runtime_error("fire_livwo: cannot read PCD file '" + path +
                             "': it has no rgb field");
  }
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  std::vector<ColouredPoint> out(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out[i].p_G = cloud[i].getVector3fMap();
    out[i].r = cloud[i].r;
    out[i].g = cloud[i].g;
    out[i].b = cloud[i].b;
  }
  return out;
}

}  // namespace fire_livwo
