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
#include <fire_livwo/io/message_decoders.hpp>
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
  } else if (which == 3) {  // Continental ARS548 drivers: spherical, no x y z
    m.range = "range";
    m.doppler = "velocity";
    m.power = "rcs";
  } else {  // this library's bags
    m.power = "power";
  }
  return m;
}

void decode_cloud(const PointCloudMessage& cloud) {
  for (int which = 0; which < 4; ++which) {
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

void sensor_messages(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return;
  const std::uint8_t which = data[0] % 11;
  const std::uint8_t opt = data[1];
  const std::uint8_t* body = data + 2;
  const std::size_t n = size - 2;
  try {
    switch (which) {
      case 0: {  // PointCloud2 → LiDAR, the format from the option bits
        PointCloudMessage c = decode_pointcloud2(body, n);
        LidarCloudFormat f;
        static const char* const kFields[] = {"auto",        "none",      "time",      "t",
                                              "offset_time", "timestamp", "intensity", "x"};
        f.time_field = kFields[opt & 7];
        if (f.time_field != "auto" && f.time_field != "none") {
          f.time_unit = static_cast<PointTimeUnit>(1 + ((opt >> 3) & 3));
          f.time_reference =
              (opt & 0x20) ? PointTimeReference::kAbsolute : PointTimeReference::kRelative;
        }
        f.stamp = (opt & 0x40) ? ScanStampReference::kEnd : ScanStampReference::kStart;
        if (opt & 0x80) {
          f.intensity_field = "none";
          f.ring_field = "ring";
        }
        c.t = (opt & 1) ? c.header_stamp + 0.5 : c.header_stamp;
        LidarScan scan;
        decode_lidar_cloud(c, f, scan);
        break;
      }
      case 1: {
        LidarScan scan;
        decode_livox_custom_msg(body, n, scan);
        break;
      }
      case 2: {  // PointCloud v1 → radar, Doppler by index or by name
        const PointCloudMessage c = decode_pointcloud_v1(body, n);
        RadarFieldMapping m;
        m.doppler = (opt & 1) ? "Doppler" : "channel0";
        if (opt & 2) m.power = "channel2";
        RadarScan scan;
        decode_radar_cloud(c, m, scan, "fuzz v1 cloud");
        break;
      }
      case 3:
      case 4: {
        ImageDecodeOptions o;
        o.grey = (opt & 1) != 0;
        o.mono16_max = (opt & 2) ? 4095.0 : 65535.0;
        Image img;
        if (which == 3) {
          decode_image(body, n, o, img);
        } else {
          decode_compressed_image(body, n, o, img);
        }
        if (!img.valid()) throw std::logic_error("fuzz: a decoded image is not valid");
        break;
      }
      case 5: {
        ImuDecodeOptions o;
        o.acc_unit = (opt & 1) ? AccelerationUnit::kG : AccelerationUnit::kMps2;
        decode_imu(body, n, o);
        break;
      }
      case 6:
      case 7:
      case 8:
        decode_wheel_twist(body, n, static_cast<WheelMessageType>(which - 6), (opt & 1) != 0);
        break;
      default: {
        const WheelTwist w = decode_wheel_speed(body, n);
        combine_wheel_pair(w.t, w.v_W.x(), -w.v_W.x(), 0.5);
        break;
      }
    }
  } catch (const std::invalid_argument&) {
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
