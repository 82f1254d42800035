// The bodies of the fuzz targets (fuzz_targets.hpp).
#include "fuzz_targets.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <variant>
#include <vector>

#include <unistd.h>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include "bag_codec.hpp"
#include "bag_structure.hpp"

namespace fire_livwo::fuzz {
namespace {

/// The mappings of the drivers the radar decoder is configured for (radar_cloud_decoder.hpp).
RadarFieldMapping mapping(int which) {
  RadarFieldMapping m;
  if (which == 1) {  // TI mmWave
    m.doppler = "velocity";
    m.power = "intensity";
    m.doppler_sign = DopplerSign::kRangeRate;
  } else if (which == 2) {  // rio
    m.doppler = "v_doppler_mps";
    m.power = "snr_db";
    m.doppler_sign = DopplerSign::kNegativeRangeRate;
  } else {  // this library's bags
    m.power = "power";
  }
  return m;
}

void decode_cloud(const PointCloudMessage& cloud) {
  for (int which = 0; which < 3; ++which) {
    RadarScan scan;
    try {
      decode_radar_cloud(cloud, mapping(which), scan, "fuzz cloud");
    } catch (const std::invalid_argument&) {
    }
  }
}

void write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::logic_error("fuzz: cannot write the scratch file " + path);
}

void read_all(const std::string& path, const BagTopics& topics) {
  try {
    BagReader r(path, topics);
    Measurement m;
    while (r.next(m)) {
    }
  } catch (const std::runtime_error&) {
  }
}

void read_radar(const std::string& path, const RadarBagOptions& options, int which) {
  try {
    RadarBagReader r(path, options);
    RadarBagItem item;
    while (r.next(item)) {
      if (const auto* cloud = std::get_if<PointCloudMessage>(&item)) {
        RadarScan scan;
        try {
          decode_radar_cloud(*cloud, mapping(which), scan, "fuzz cloud");
        } catch (const std::invalid_argument&) {
        }
      }
    }
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

std::string scratch_file(const std::string& stem) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm", ec)
                                        ? std::filesystem::path("/dev/shm")
                                        : std::filesystem::temp_directory_path();
  return (dir / ("fire_livwo_fuzz_" + stem + "_" + std::to_string(::getpid()))).string();
}

std::string scratch_file_removed_at_exit(const std::string& stem) {
  static std::vector<std::string> paths;  // the files of this process
  if (paths.empty()) {
    std::atexit([] {
      for (const auto& p : paths) std::remove(p.c_str());
    });
  }
  paths.push_back(scratch_file(stem));
  return paths.back();
}

void pointcloud2(const std::uint8_t* data, std::size_t size) {
  std::string why;
  const auto msg = io_detail::deserialize_checked<sensor_msgs::PointCloud2>(data, size, why);
  if (!msg) return;
  LidarScan lidar;
  io_detail::decode_lidar(*msg, lidar, why);
  RadarScan radar;
  io_detail::decode_radar(*msg, radar, why);
  decode_cloud(io_detail::to_point_cloud_message(*msg));
}

void message(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  std::string why;
  switch (data[0] % 5) {
    case 0:
      if (const auto m = io_detail::deserialize_checked<sensor_msgs::Imu>(body, n, why)) {
        io_detail::decode_imu(*m);
      }
      break;
    case 1:
      if (const auto m = io_detail::deserialize_checked<sensor_msgs::Image>(body, n, why)) {
        Image img;
        io_detail::decode_image(*m, img, why);
      }
      break;
    case 2:
      if (const auto m = io_detail::deserialize_checked<nav_msgs::Odometry>(body, n, why)) {
        io_detail::decode_wheel(*m);
      }
      break;
    case 3:
      io_detail::deserialize_checked<std_msgs::Header>(body, n, why);
      break;
    default:
      io_detail::deserialize_checked<std_msgs::Float64>(body, n, why);
      break;
  }
}

void bag(const std::uint8_t* data, std::size_t size, const std::string& scratch_path) {
  try {
    io_detail::check_bag_bytes(std::string_view(reinterpret_cast<const char*>(data), size),
                               "<fuzz>");
  } catch (const std::runtime_error&) {
    return;  // refused from memory: the readers refuse the same file (they run the same check)
  }
  write_file(scratch_path, data, size);
  read_all(scratch_path, BagTopics{});
  BagTopics ti;
  ti.imu = "/sensor_platform/imu";
  ti.radar = "/ti_mmwave/radar_scan_pcl";
  read_all(scratch_path, ti);
  RadarBagOptions own;
  own.imu_topic = "/imu/data";
  read_radar(scratch_path, own, 0);
  RadarBagOptions ti_radar;
  ti_radar.radar_topic = ti.radar;
  ti_radar.trigger_topic = "/sensor_platform/radar_right/trigger";
  ti_radar.imu_topic = ti.imu;
  read_radar(scratch_path, ti_radar, 1);
}

void config(const std::uint8_t* data, std::size_t size, const std::string& scratch_path) {
  if (size == 0) return;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0) {
      parse_radar_config(text, "<fuzz>");
    } else {
      write_file(scratch_path, data + 1, size - 1);
      load_calibration(scratch_path);
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
}

}  // namespace fire_livwo::fuzz
