// Writes the seed corpora of the fuzz targets (scripts/fuzz.sh): valid messages and small bags
// made by the library's own writer (the layout of the simulator's bags), the same bags with bz2
// and lz4 chunks, and, when the real TI radar + IMU bag is given, its first messages (raw bytes
// and a small bag of them). Usage: fuzz_make_seeds OUT_DIR [TI_BAG]
// Writes OUT_DIR/{pointcloud2,message,bag,config,sensor_messages}/*. The seeds live in the build
// directory only: the real bag is never copied into the repository.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/PointCloud.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>
#ifdef FIRE_LIVWO_SEEDS_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#endif

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/calibration_io.hpp>

#include "bag_codec.hpp"
#include "livox_custom_msg.hpp"

namespace fl = fire_livwo;

namespace {

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

template <typename Msg>
std::string serialise(const Msg& m) {
  std::string bytes(ros::serialization::serializationLength(m), '\0');
  ros::serialization::OStream out(reinterpret_cast<std::uint8_t*>(bytes.data()),
                                  static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, m);
  return bytes;
}

/// A few measurements of each sensor, as a short simulator run produces them.
std::vector<fl::Measurement> measurements() {
  std::vector<fl::Measurement> out;
  for (int k = 0; k < 4; ++k) {
    fl::ImuSample s;
    s.t = 10.0 + 0.005 * k;
    s.gyro = Eigen::Vector3d(0.01, -0.02, 0.03 * k);
    s.acc = Eigen::Vector3d(0.1, 0.0, 9.81);
    out.push_back(s);
  }
  fl::LidarScan lidar;
  lidar.t = 10.001;
  for (int i = 0; i < 8; ++i) {
    fl::LidarPoint p;
    p.p_L = Eigen::Vector3f(5.0f + static_cast<float>(i), 0.5f * static_cast<float>(i), -1.0f);
    p.intensity = static_cast<float>(10 * i);
    p.ring = static_cast<std::uint16_t>(i % 4);
    p.time_offset = 0.01f * static_cast<float>(i);
    lidar.points.push_back(p);
  }
  out.push_back(lidar);
  fl::RadarScan radar;
  radar.t = 10.002;
  for (int i = 0; i < 5; ++i) {
    fl::RadarPoint p;
    p.p_R = Eigen::Vector3f(8.0f, static_cast<float>(i) - 2.0f, 0.3f);
    p.doppler = -0.5f + 0.1f * static_cast<float>(i);
    p.power = 20.0f;
    radar.points.push_back(p);
  }
  out.push_back(radar);
  fl::Image img;
  img.t = 10.003;
  img.exposure_s = 0.004;
  img.width = 4;
  img.height = 3;
  img.data.assign(12, 0);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(20 * i);
  out.push_back(img);
  fl::WheelTwist w;
  w.t = 10.004;
  w.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  w.yaw_rate = 0.1;
  out.push_back(w);
  return out;
}

/// The messages of `kinds` (all when empty) written by rosbag itself with a compression (the
/// library writes none).
void write_compressed(const std::string& path, rosbag::CompressionType compression,
                      const std::vector<fl::SensorKind>& kinds = {}) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  bag.setCompression(compression);
  const fl::BagTopics topics;
  for (const fl::Measurement& m : measurements()) {
    if (!kinds.empty() && std::find(kinds.begin(), kinds.end(), fl::kind_of(m)) == kinds.end())
      continue;
    std::visit(
        [&](const auto& x) {
          const auto msg = fl::io_detail::to_message(x);
          const ros::Time t = fl::io_detail::bag_time(msg.header.stamp);
          bag.write(fl::io_detail::topic_of(topics, fl::kind_of(m)), t, msg);
        },
        m);
  }
  bag.close();
}

/// The first messages of the real TI bag: raw message seeds and a small bag of them.
void ti_seeds(const std::string& ti_bag, const std::filesystem::path& out) {
  rosbag::Bag in(ti_bag, rosbag::bagmode::Read);
  rosbag::View view(in);
  rosbag::Bag small((out / "bag" / "ti_excerpt.bag").string(), rosbag::bagmode::Write);
  int clouds = 0, imus = 0, triggers = 0;
  for (const rosbag::MessageInstance& mi : view) {
    const std::string type = mi.getDataType();
    std::string bytes(mi.size(), '\0');
    ros::serialization::OStream s(reinterpret_cast<std::uint8_t*>(bytes.data()),
                                  static_cast<std::uint32_t>(bytes.size()));
    mi.write(s);
    bool keep = false;
    if (type == "sensor_msgs/PointCloud2" && clouds < 3) {
      write_file(out / "pointcloud2" / ("ti_cloud_" + std::to_string(clouds) + ".bin"), bytes);
      keep = true;
      ++clouds;
    } else if (type == "sensor_msgs/Imu" && imus < 60) {
      if (imus == 0) write_file(out / "message" / "ti_imu.bin", std::string(1, '\0') + bytes);
      keep = true;
      ++imus;
    } else if (type == "std_msgs/Header" && triggers < 3) {
      if (triggers == 0) write_file(out / "message" / "ti_trigger.bin", std::string(1, 3) + bytes);
      keep = true;
      ++triggers;
    }
    if (keep) small.write(mi.getTopic(), mi.getTime(), mi);
    if (clouds >= 3 && imus >= 60 && triggers >= 3) break;
  }
  small.close();
}

/// One field of a hand-made cloud.
sensor_msgs::PointField field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

/// x y z (float32) and a time field of `type` at offset 12 (the drivers' layouts), 3 points.
sensor_msgs::PointCloud2 driver_cloud(const char* time_name, std::uint8_t type, int bytes) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = ros::Time(1700000000, 5000);
  c.fields = {field("x", 0, 7),
              field("y", 4, 7),
              field("z", 8, 7),
              field(time_name, 12, type),
              field("intensity", static_cast<std::uint32_t>(12 + bytes), 7),
              field("ring", static_cast<std::uint32_t>(16 + bytes), 4)};
  c.height = 1;
  c.width = 3;
  c.point_step = static_cast<std::uint32_t>(18 + bytes);
  c.row_step = c.point_step * 3;
  c.data.assign(c.row_step, 0);
  for (std::uint32_t i = 0; i < 3; ++i) {
    std::uint8_t* p = c.data.data() + i * c.point_step;
    const float xyz[3] = {1.0f + static_cast<float>(i), 2.0f, 0.5f};
    std::memcpy(p, xyz, 12);
    if (type == 7) {
      const float t = 0.01f * static_cast<float>(i);
      std::memcpy(p + 12, &t, 4);
    } else if (type == 6) {
      const std::uint32_t t = 10000000u * i;
      std::memcpy(p + 12, &t, 4);
    } else {
      const double t = 1700000000.0 + 0.01 * i;
      std::memcpy(p + 12, &t, 8);
    }
  }
  return c;
}

/// Seeds of the 'sensor_messages' target: [decoder][options][message].
void sensor_message_seeds(const std::filesystem::path& dir) {
  auto seed = [&](const std::string& name, int which, int opt, const std::string& bytes) {
    write_file(dir / (name + ".bin"), std::string(1, static_cast<char>(which)) +
                                          std::string(1, static_cast<char>(opt)) + bytes);
  };
  seed("velodyne", 0, 0, serialise(driver_cloud("time", 7, 4)));
  seed("ouster", 0, 0, serialise(driver_cloud("t", 6, 4)));
  seed("hesai", 0, 0x40, serialise(driver_cloud("timestamp", 8, 8)));
  seed("named_ms", 0, 2 | (1 << 3), serialise(driver_cloud("time", 7, 4)));
  fl::io_detail::livox::CustomMsg livox;
  livox.timebase = 1700000000000000000ull;
  livox.points.resize(3);
  for (std::uint32_t i = 0; i < 3; ++i) livox.points[i].offset_time = 1000u * i;
  livox.point_num = 3;
  seed("livox", 1, 0, serialise(livox));
  sensor_msgs::PointCloud v1;
  v1.points.resize(2);
  v1.channels.resize(3);
  v1.channels[0].name = "Doppler";
  v1.channels[1].name = "Range";
  v1.channels[2].name = "Power";
  for (auto& ch : v1.channels) ch.values = {0.5f, -0.5f};
  seed("pointcloud_v1", 2, 3, serialise(v1));
  for (const char* enc : {"mono8", "rgb8", "bgra8", "mono16", "bayer_rggb8", "bayer_gbrg8"}) {
    sensor_msgs::Image img;
    img.encoding = enc;
    img.width = 4;
    img.height = 2;
    const std::string e(enc);
    const int bpp = e == "rgb8" ? 3 : e == "bgra8" ? 4 : e == "mono16" ? 2 : 1;
    img.step = static_cast<std::uint32_t>(4 * bpp);
    img.data.assign(img.step * 2, 0x40);
    seed(std::string("image_") + enc, 3, 1, serialise(img));
  }
#ifdef FIRE_LIVWO_SEEDS_OPENCV
  for (const char* ext : {".png", ".jpg"}) {
    sensor_msgs::CompressedImage ci;
    ci.format = ext + 1;
    cv::Mat m(6, 8, CV_8UC3, cv::Scalar(10, 200, 90));
    cv::imencode(ext, m, ci.data);
    seed(std::string("compressed_") + (ext + 1), 4, 0, serialise(ci));
  }
  {
    sensor_msgs::CompressedImage ci;
    ci.format = "png";
    cv::Mat m(4, 4, CV_16UC1, cv::Scalar(1000));
    cv::imencode(".png", m, ci.data);
    seed("compressed_png16", 4, 2, serialise(ci));
  }
#endif
  sensor_msgs::Imu imu;
  imu.linear_acceleration.z = 1.0;
  seed("imu_g", 5, 1, serialise(imu));
  nav_msgs::Odometry odom;
  odom.twist.twist.linear.x = 0.5;
  seed("odometry", 6, 1, serialise(odom));
  geometry_msgs::TwistStamped ts;
  ts.twist.linear.x = 0.7;
  seed("twist_stamped", 7, 1, serialise(ts));
  geometry_msgs::TwistWithCovarianceStamped tc;
  tc.twist.twist.linear.x = 0.3;
  seed("twist_covariance", 8, 0, serialise(tc));
  seed("wheel_speed", 9, 0, serialise(ts));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_make_seeds OUT_DIR [TI_BAG]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  for (const char* t : {"pointcloud2", "message", "bag", "config", "sensor_messages"})
    std::filesystem::create_directories(out / t);
  try {
    // Messages, serialised as in a bag record's data.
    const auto ms = measurements();
    const auto& lidar = std::get<fl::LidarScan>(ms[4]);
    const auto& radar = std::get<fl::RadarScan>(ms[5]);
    write_file(out / "pointcloud2" / "lidar.bin", serialise(fl::io_detail::to_message(lidar)));
    write_file(out / "pointcloud2" / "radar.bin", serialise(fl::io_detail::to_message(radar)));
    const std::string tag[] = {std::string(1, '\0'), std::string(1, 1), std::string(1, 2),
                               std::string(1, 3), std::string(1, 4)};
    write_file(out / "message" / "imu.bin",
               tag[0] + serialise(fl::io_detail::to_message(std::get<fl::ImuSample>(ms[0]))));
    write_file(out / "message" / "image.bin",
               tag[1] + serialise(fl::io_detail::to_message(std::get<fl::Image>(ms[6]))));
    write_file(out / "message" / "wheel.bin",
               tag[2] + serialise(fl::io_detail::to_message(std::get<fl::WheelTwist>(ms[7]))));
    std_msgs::Header h;
    h.stamp = ros::Time(12, 5);
    h.frame_id = "trigger";
    write_file(out / "message" / "header.bin", tag[3] + serialise(h));
    std_msgs::Float64 exposure;
    exposure.data = 0.004;
    write_file(out / "message" / "float64.bin", tag[4] + serialise(exposure));

    // Bags: the library's writer (as `fire_livwo sim` writes them), and compressed chunks.
    {
      fl::BagWriter w((out / "bag" / "own.bag").string());
      for (const auto& m : ms) w.write(m);
      w.close();
    }
    write_compressed((out / "bag" / "own_bz2.bag").string(), rosbag::compression::BZ2);
    write_compressed((out / "bag" / "own_lz4.bag").string(), rosbag::compression::LZ4);
    // Small bags, one sensor each (a bag's size is mostly its message definitions): the fuzzer
    // mutates these faster.
    const char* names[] = {"imu", "lidar", "radar", "camera", "wheel"};
    for (int k = 0; k < 5; ++k) {
      const auto kind = static_cast<fl::SensorKind>(k);
      fl::BagWriter w((out / "bag" / (std::string("only_") + names[k] + ".bag")).string());
      for (const auto& m : ms) {
        if (fl::kind_of(m) == kind) w.write(m);
      }
      w.close();
    }
    write_compressed((out / "bag" / "imu_bz2.bag").string(), rosbag::compression::BZ2,
                     {fl::SensorKind::kImu});
    write_compressed((out / "bag" / "imu_lz4.bag").string(), rosbag::compression::LZ4,
                     {fl::SensorKind::kImu});
    if (argc > 2 && std::filesystem::exists(argv[2])) ti_seeds(argv[2], out);
    sensor_message_seeds(out / "sensor_messages");

    // Configs: the radar presets of config/radar (given by the script), and a calibration.
    const std::string calib = (out / "config" / "calibration.yaml").string();
    fl::save_calibration(calib, fl::Calibration{});
    write_file(out / "config" / "calibration.bin", std::string(1, 1) + read_file(calib));
    std::filesystem::remove(calib);
  } catch (const std::exception& e) {
    std::cerr << "fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
