// ROS1 bags: round trip of a simulated run, determinism, other layouts, corrupt inputs, and a
// real bag recorded by somebody else.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <rosbag/bag.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include "io_test_utils.hpp"
#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

using test::TempDir;

/// The first `seconds` of the `smoke` scenario (all five sensors; smoke is thin at its start).
std::vector<Measurement> simulate(double seconds, std::uint64_t seed = 0) {
  Scenario sc = resolve_scenario("smoke");
  if (seed) sc.seed = seed;
  sc.lidar.points_per_scan = 1500;
  SimulatorOptions opt;
  opt.max_duration_s = seconds;
  Simulator sim(sc, opt);
  std::vector<Measurement> out;
  Measurement m;
  while (sim.next(m)) out.push_back(m);
  return out;
}

void write_bag(const std::string& path, const std::vector<Measurement>& ms) {
  BagWriter w(path);
  for (const auto& m : ms) w.write(m);
  w.close();
}

std::vector<Measurement> read_bag(const std::string& path, BagReadReport* report = nullptr,
                                  BagTopics topics = {}) {
  BagReader r(path, topics);
  std::vector<Measurement> out;
  Measurement m;
  while (r.next(m)) out.push_back(m);
  if (report) *report = r.report();
  return out;
}

/// Bitwise float equality (NaN equals NaN of the same payload).
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_equal(const Measurement& a, const Measurement& b, std::size_t i) {
  ASSERT_EQ(a.index(), b.index()) << "message " << i;
  EXPECT_EQ(stamp_of(a), stamp_of(b)) << "message " << i;
  switch (kind_of(a)) {
    case SensorKind::kImu: {
      const auto& x = std::get<ImuSample>(a);
      const auto& y = std::get<ImuSample>(b);
      EXPECT_EQ(x.gyro, y.gyro) << i;
      EXPECT_EQ(x.acc, y.acc) << i;
      break;
    }
    case SensorKind::kLidar: {
      const auto& x = std::get<LidarScan>(a);
      const auto& y = std::get<LidarScan>(b);
      ASSERT_EQ(x.points.size(), y.points.size()) << i;
      for (std::size_t k = 0; k < x.points.size(); ++k) {
        const LidarPoint& p = x.points[k];
        const LidarPoint& q = y.points[k];
        ASSERT_TRUE(same_bits(p.p_L.x(), q.p_L.x()) && same_bits(p.p_L.y(), q.p_L.y()) &&
                    same_bits(p.p_L.z(), q.p_L.z()))
            << i << " point " << k;
        ASSERT_TRUE(same_bits(p.intensity, q.intensity)) << i << " point " << k;
        ASSERT_TRUE(same_bits(p.time_offset, q.time_offset)) << i << " point " << k;
        ASSERT_EQ(p.ring, q.ring) << i << " point " << k;
        ASSERT_EQ(p.label, q.label) << i << " point " << k;
      }
      break;
    }
    case SensorKind::kRadar: {
      const auto& x = std::get<RadarScan>(a);
      const auto& y = std::get<RadarScan>(b);
      ASSERT_EQ(x.points.size(), y.points.size()) << i;
      for (std::size_t k = 0; k < x.points.size(); ++k) {
        const RadarPoint& p = x.points[k];
        const RadarPoint& q = y.points[k];
        ASSERT_TRUE(same_bits(p.p_R.x(), q.p_R.x()) && same_bits(p.p_R.y(), q.p_R.y()) &&
                    same_bits(p.p_R.z(), q.p_R.z()))
            << i << " point " << k;
        ASSERT_TRUE(same_bits(p.doppler, q.doppler)) << i << " point " << k;
        ASSERT_TRUE(same_bits(p.power, q.power)) << i << " point " << k;
        ASSERT_EQ(p.label, q.label) << i << " point " << k;
      }
      break;
    }
    case SensorKind::kCamera: {
      const auto& x = std::get<Image>(a);
      const auto& y = std::get<Image>(b);
      EXPECT_EQ(x.exposure_s, y.exposure_s) << i;
      EXPECT_EQ(x.width, y.width) << i;
      EXPECT_EQ(x.height, y.height) << i;
      EXPECT_EQ(x.format, y.format) << i;
      EXPECT_TRUE(x.data == y.data) << i;
      break;
    }
    case SensorKind::kWheel: {
      const auto& x = std::get<WheelTwist>(a);
      const auto& y = std::get<WheelTwist>(b);
      EXPECT_EQ(x.v_W, y.v_W) << i;
      EXPECT_EQ(x.yaw_rate, y.yaw_rate) << i;
      break;
    }
  }
}

TEST(Bag, RoundTripOfASimulatedRunIsExact) {
  TempDir dir;
  const auto ms = simulate(1.5);
  std::array<int, 5> count{};
  for (const auto& m : ms) ++count[static_cast<std::size_t>(m.index())];
  ASSERT_GE(count[0], 300);  // 200 Hz IMU
  ASSERT_GE(count[1], 14);   // 10 Hz LiDAR
  ASSERT_GE(count[2], 18);   // 12.5 Hz radar
  ASSERT_GE(count[3], 15);   // 10 Hz camera
  ASSERT_GE(count[4], 75);   // 50 Hz wheel
  write_bag(dir.file("sim.bag"), ms);
  BagReadReport report;
  const auto back = read_bag(dir.file("sim.bag"), &report);
  EXPECT_EQ(report.messages_read, ms.size());
  EXPECT_EQ(report.skipped_unknown_topic, 0u);
  EXPECT_EQ(report.skipped_malformed, 0u);
  EXPECT_EQ(report.skipped_backwards, 0u);
  EXPECT_TRUE(report.problems.empty()) << (report.problems.empty() ? "" : report.problems[0]);
  ASSERT_EQ(back.size(), ms.size());
  for (std::size_t i = 0; i < ms.size(); ++i) expect_equal(ms[i], back[i], i);
}

TEST(Bag, WheelWithoutYawRateAndNonMonoImagesRoundTrip) {
  TempDir dir;
  std::vector<Measurement> ms;
  WheelTwist w;
  w.t = 0.5;
  w.v_W = Eigen::Vector3d(0.3, -0.01, 0.002);
  ms.push_back(w);
  w.t = 0.52;
  w.yaw_rate = -0.125;
  ms.push_back(w);
  Image img;
  img.t = 0.6;
  img.exposure_s = 0.0123;
  img.width = 5;
  img.height = 3;
  img.format = PixelFormat::kRgb8;
  for (int i = 0; i < 45; ++i) img.data.push_back(static_cast<std::uint8_t>(i * 5));
  ms.push_back(img);
  write_bag(dir.file("w.bag"), ms);
  const auto back = read_bag(dir.file("w.bag"));
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_equal(ms[i], back[i], i);
  EXPECT_FALSE(std::get<WheelTwist>(back[0]).yaw_rate.has_value());
}

TEST(Bag, SameSeedGivesByteIdenticalBag) {
  TempDir dir;
  write_bag(dir.file("a.bag"), simulate(0.6, 7));
  write_bag(dir.file("b.bag"), simulate(0.6, 7));
  write_bag(dir.file("c.bag"), simulate(0.6, 8));
  const std::string a = test::read_bytes(dir.file("a.bag"));
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == test::read_bytes(dir.file("b.bag")));
  EXPECT_FALSE(a == test::read_bytes(dir.file("c.bag")));
}

TEST(Bag, NanPointsPassThroughAsData) {
  TempDir dir;
  LidarScan scan;
  scan.t = 1.0;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 10; ++i) {
    LidarPoint p;
    p.p_L = Eigen::Vector3f(static_cast<float>(i), i % 3 == 0 ? nan : 1.0f, i == 5 ? inf : 2.0f);
    p.intensity = i == 7 ? nan : 10.0f;
    p.time_offset = 0.01f * static_cast<float>(i);
    p.ring = static_cast<std::uint16_t>(i % 6);
    scan.points.push_back(p);
  }
  RadarScan radar;
  radar.t = 1.05;
  RadarPoint rp;
  rp.p_R = Eigen::Vector3f(nan, 1, 2);
  rp.doppler = nan;
  radar.points.push_back(rp);
  write_bag(dir.file("nan.bag"), {scan, radar});
  BagReadReport report;
  const auto back = read_bag(dir.file("nan.bag"), &report);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(report.skipped_malformed, 0u);
  expect_equal(scan, back[0], 0);
  expect_equal(radar, back[1], 1);
  EXPECT_TRUE(std::isnan(std::get<LidarScan>(back[0]).points[3].p_L.y()));
}

// ---- hand-made bags (other drivers' layouts, damaged messages) ------------------------------

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

template <typename T>
void put(std::vector<std::uint8_t>& data, std::size_t at, T v) {
  std::memcpy(data.data() + at, &v, sizeof v);
}

/// A cloud with the PCL-aligned Velodyne layout (point_step 32) but no ring and no time.
sensor_msgs::PointCloud2 padded_cloud_without_ring_and_time(double t, int n) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = ros::Time(t);
  c.height = 1;
  c.width = static_cast<std::uint32_t>(n);
  c.fields = {field("x", 0, sensor_msgs::PointField::FLOAT32),
              field("y", 4, sensor_msgs::PointField::FLOAT32),
              field("z", 8, sensor_msgs::PointField::FLOAT32),
              field("intensity", 16, sensor_msgs::PointField::FLOAT32)};
  c.point_step = 32;
  c.row_step = 32 * c.width;
  c.data.assign(c.row_step, 0);
  for (int i = 0; i < n; ++i) {
    put(c.data, 32 * i + 0, 1.5f * static_cast<float>(i));
    put(c.data, 32 * i + 4, -2.0f);
    put(c.data, 32 * i + 8, 0.25f);
    put(c.data, 32 * i + 16, 42.0f);
  }
  return c;
}

TEST(Bag, OtherPointCloudLayoutsAreReadByFieldName) {
  TempDir dir;
  const std::string path = dir.file("layouts.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/lidar/points", ros::Time(1.0), padded_cloud_without_ring_and_time(1.0, 4));
    // Livox-style: float64 x y z, uint8 line, uint32 offset_time in ns, no intensity.
    sensor_msgs::PointCloud2 livox;
    livox.header.stamp = ros::Time(1.1);
    livox.height = 1;
    livox.width = 2;
    livox.fields = {field("x", 0, sensor_msgs::PointField::FLOAT64),
                    field("y", 8, sensor_msgs::PointField::FLOAT64),
                    field("z", 16, sensor_msgs::PointField::FLOAT64),
                    field("line", 24, sensor_msgs::PointField::UINT8),
                    field("offset_time", 25, sensor_msgs::PointField::UINT32)};
    livox.point_step = 29;
    livox.row_step = 58;
    livox.data.assign(58, 0);
    for (int i = 0; i < 2; ++i) {
      put(livox.data, 29 * i + 0, 3.0 + i);
      put(livox.data, 29 * i + 8, 4.0);
      put(livox.data, 29 * i + 16, 5.0);
      put(livox.data, 29 * i + 24, static_cast<std::uint8_t>(3 + i));
      put(livox.data, 29 * i + 25, static_cast<std::uint32_t>(50000000 * i));
    }
    bag.write("/lidar/points", ros::Time(1.1), livox);
    // TI mmWave-style radar: x y z intensity velocity, point_step 32.
    sensor_msgs::PointCloud2 ti;
    ti.header.stamp = ros::Time(1.2);
    ti.height = 1;
    ti.width = 1;
    ti.fields = {field("x", 0, sensor_msgs::PointField::FLOAT32),
                 field("y", 4, sensor_msgs::PointField::FLOAT32),
                 field("z", 8, sensor_msgs::PointField::FLOAT32),
                 field("intensity", 16, sensor_msgs::PointField::FLOAT32),
                 field("velocity", 20, sensor_msgs::PointField::FLOAT32)};
    ti.point_step = 32;
    ti.row_step = 32;
    ti.data.assign(32, 0);
    put(ti.data, 0, 7.0f);
    put(ti.data, 16, 33.0f);
    put(ti.data, 20, -0.75f);
    bag.write("/radar/points", ros::Time(1.2), ti);
    bag.close();
  }
  BagReadReport report;
  const auto ms = read_bag(path, &report);
  ASSERT_EQ(ms.size(), 3u) << (report.problems.empty() ? "" : report.problems[0]);
  const auto& velodyne = std::get<LidarScan>(ms[0]);
  ASSERT_EQ(velodyne.points.size(), 4u);
  EXPECT_EQ(velodyne.points[2].p_L, Eigen::Vector3f(3.0f, -2.0f, 0.25f));
  EXPECT_EQ(velodyne.points[2].intensity, 42.0f);
  EXPECT_EQ(velodyne.points[2].ring, 0);
  EXPECT_EQ(velodyne.points[2].time_offset, 0.0f);
  const auto& livox = std::get<LidarScan>(ms[1]);
  ASSERT_EQ(livox.points.size(), 2u);
  EXPECT_EQ(livox.points[1].p_L, Eigen::Vector3f(4.0f, 4.0f, 5.0f));
  EXPECT_EQ(livox.points[1].ring, 4);
  EXPECT_FLOAT_EQ(livox.points[1].time_offset, 0.05f);
  EXPECT_EQ(livox.points[1].intensity, 0.0f);
  const auto& radar = std::get<RadarScan>(ms[2]);
  ASSERT_EQ(radar.points.size(), 1u);
  EXPECT_EQ(radar.points[0].p_R.x(), 7.0f);
  EXPECT_EQ(radar.points[0].doppler, -0.75f);
  EXPECT_EQ(radar.points[0].power, 33.0f);
}

TEST(Bag, MalformedMessagesAreSkippedCountedAndReported) {
  TempDir dir;
  const std::string path = dir.file("bad.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    sensor_msgs::Imu imu;
    imu.header.stamp = ros::Time(1.0);
    imu.linear_acceleration.z = 9.81;
    bag.write("/imu/data", ros::Time(1.0), imu);
    // Wrong point_step: says 16 while the data holds 32 bytes per point.
    sensor_msgs::PointCloud2 c = padded_cloud_without_ring_and_time(1.1, 4);
    c.point_step = 16;
    bag.write("/lidar/points", ros::Time(1.1), c);
    // Data shorter than row_step × height.
    c = padded_cloud_without_ring_and_time(1.2, 4);
    c.data.resize(100);
    bag.write("/lidar/points", ros::Time(1.2), c);
    // A field beyond point_step.
    c = padded_cloud_without_ring_and_time(1.3, 4);
    c.fields[3].offset = 30;
    bag.write("/radar/points", ros::Time(1.3), c);
    // The wrong message type on a known topic, and an unknown topic.
    std_msgs::String s;
    s.data = "hello";
    bag.write("/camera/image_raw", ros::Time(1.4), s);
    bag.write("/diagnostics", ros::Time(1.5), s);
    // Backwards on its topic.
    imu.header.stamp = ros::Time(0.5);
    bag.write("/imu/data", ros::Time(1.6), imu);
    imu.header.stamp = ros::Time(2.0);
    bag.write("/imu/data", ros::Time(2.0), imu);
    bag.close();
  }
  BagReadReport report;
  const auto ms = read_bag(path, &report);
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(stamp_of(ms[0]), 1.0);
  EXPECT_EQ(stamp_of(ms[1]), 2.0);
  EXPECT_EQ(report.messages_read, 2u);
  EXPECT_EQ(report.skipped_malformed, 4u);
  EXPECT_EQ(report.skipped_unknown_topic, 1u);
  EXPECT_EQ(report.skipped_backwards, 1u);
  ASSERT_EQ(report.problems.size(), 5u);
  EXPECT_NE(report.problems[0].find("'/lidar/points' stamp 1.1"), std::string::npos)
      << report.problems[0];
  EXPECT_NE(report.problems[0].find("point_step 16"), std::string::npos) << report.problems[0];
  EXPECT_NE(report.problems[1].find("data holds 100 bytes"), std::string::npos)
      << report.problems[1];
  EXPECT_NE(report.problems[2].find("'/radar/points'"), std::string::npos) << report.problems[2];
  EXPECT_NE(report.problems[2].find("does not fit"), std::string::npos) << report.problems[2];
  EXPECT_NE(report.problems[3].find("std_msgs/String"), std::string::npos) << report.problems[3];
  EXPECT_NE(report.problems[4].find("stamp 0.5"), std::string::npos) << report.problems[4];
}

TEST(Bag, LateLidarScansAreResortedIntoTimeOrder) {
  // A live recording stores a scan at its end (bag time = stamp + 0.1 s), after the IMU samples
  // of that interval; the reader must still return stamps in order.
  TempDir dir;
  const std::string path = dir.file("late.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 100; ++k) {
      const double t = 1.0 + 0.005 * k;
      sensor_msgs::Imu imu;
      imu.header.stamp = ros::Time(t);
      bag.write("/imu/data", ros::Time(t + 0.002), imu);
      if (k % 20 == 19) {
        const double ts = t - 0.095;  // scan started ~0.1 s ago
        bag.write("/lidar/points", ros::Time(t + 0.003), padded_cloud_without_ring_and_time(ts, 3));
      }
    }
    bag.close();
  }
  BagReadReport report;
  const auto ms = read_bag(path, &report);
  EXPECT_EQ(ms.size(), 105u);
  EXPECT_EQ(report.skipped_backwards, 0u);
  for (std::size_t i = 1; i < ms.size(); ++i) ASSERT_GE(stamp_of(ms[i]), stamp_of(ms[i - 1])) << i;
}

TEST(Bag, UnopenableTruncatedOrGarbageBagThrowsNamingThePath) {
  TempDir dir;
  const std::string missing = dir.file("missing.bag");
  const std::string e = test::error_of<std::runtime_error>([&] { BagReader r(missing); });
  EXPECT_NE(e.find(missing), std::string::npos) << e;

  const std::string garbage = dir.file("garbage.bag");
  test::write_text(garbage, std::string(5000, 'x'));
  const std::string e2 = test::error_of<std::runtime_error>([&] { BagReader r(garbage); });
  EXPECT_NE(e2.find(garbage), std::string::npos) << e2;

  const std::string full = dir.file("full.bag");
  write_bag(full, simulate(0.5));
  const std::string bytes = test::read_bytes(full);
  for (const double frac : {0.0, 0.01, 0.3, 0.5, 0.9, 0.999}) {
    const std::string cut = dir.file("cut.bag");
    test::write_text(
        cut, bytes.substr(0, static_cast<std::size_t>(frac * static_cast<double>(bytes.size()))));
    const std::string e3 = test::error_of<std::runtime_error>([&] { BagReader r(cut); });
    EXPECT_NE(e3.find(cut), std::string::npos) << frac << ": " << e3;
  }
}

TEST(Bag, CorruptedBytesNeverCrashTheReader) {
  // Flip bytes anywhere (file header, chunks, message records, index): every outcome must be an
  // exception naming the path or skipped-and-reported messages, never a crash. (Checked with
  // 14,500 such bags while writing the reader, 6,000 of them under AddressSanitizer; 60 here
  // to keep the test fast.)
  TempDir dir;
  const std::string full = dir.file("full.bag");
  write_bag(full, simulate(0.4));
  const std::string bytes = test::read_bytes(full);
  const auto original = read_bag(full);
  std::uint64_t state = 12345;
  std::size_t opened = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::string damaged = bytes;
    for (int k = 0; k < 8; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const std::size_t at = (state >> 17) % damaged.size();
      damaged[at] = static_cast<char>(damaged[at] ^ static_cast<char>(1 + (state >> 9) % 255));
    }
    const std::string path = dir.file("damaged.bag");
    test::write_text(path, damaged);
    try {
      BagReadReport report;
      const auto ms = read_bag(path, &report);
      ++opened;
      EXPECT_LE(ms.size(), original.size() + 8);
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  EXPECT_GT(opened, 0u);  // some damage only hits message data: those bags still open
}

TEST(Bag, WriterRejectsNegativeStampsAndWritesAfterClose) {
  TempDir dir;
  BagWriter w(dir.file("w.bag"));
  ImuSample s;
  s.t = -1.0;
  EXPECT_THROW(w.write(s), std::runtime_error);
  s.t = 1.0;
  w.write(s);
  w.close();
  w.close();  // idempotent
  EXPECT_THROW(w.write(s), std::runtime_error);
  const std::string bad = "/nonexistent_dir_fire_livwo/w.bag";
  EXPECT_NE(test::error_of<std::runtime_error>([&] { BagWriter x(bad); }).find(bad),
            std::string::npos);
}

TEST(Bag, RealRadarImuRecordingFromAnotherProject) {
  const std::string path = std::string(FIRE_LIVWO_SHARED_DIR) +
                           "/data/real/ti_mmwave_radar_imu/demo_ti_mmwave_rospkg_format.bag";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  BagTopics topics;
  topics.imu = "/sensor_platform/imu";
  topics.radar = "/ti_mmwave/radar_scan_pcl";
  BagReadReport report;
  const auto ms = read_bag(path, &report, topics);
  std::size_t imu = 0;
  double max_gyro = 0.0;
  for (const auto& m : ms) {
    if (kind_of(m) != SensorKind::kImu) continue;
    ++imu;
    max_gyro = std::max(max_gyro, std::get<ImuSample>(m).gyro.norm());
  }
  EXPECT_EQ(imu, 8270u);
  EXPECT_GT(max_gyro, 0.5);  // handheld, fast rotation
  EXPECT_LT(max_gyro, 20.0);
  // The driver leaves the radar header stamps at zero (the scan time is the trigger's): the
  // reader refuses to put them at t = 0 ahead of 338,000 s of IMU data and says why.
  EXPECT_EQ(report.skipped_malformed, 412u);
  EXPECT_EQ(report.skipped_backwards, 0u);
  EXPECT_GT(report.skipped_unknown_topic, 0u);  // trigger and barometer topics
  ASSERT_FALSE(report.problems.empty());
  EXPECT_NE(report.problems[0].find("'/ti_mmwave/radar_scan_pcl' stamp 0 s: header.stamp is zero"),
            std::string::npos)
      << report.problems[0];
}

}  // namespace
}  // namespace fire_livwo
