// The configured multi-sensor bag reader (io/sensor_bag_reader.hpp) and its presets
// (io/sensor_bag_config.hpp, config/presets/): small bags written here with rosbag (re-ordering,
// a backwards and a zero stamp, an absent topic, a trigger, a left/right wheel pair, record-time
// clocks, a Livox CustomMsg), the simulator's bag read through its preset equal to BagReader's
// reading, and the real TI radar bag through its preset (skipped when ../shared is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/sensor_bag_reader.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include "io/io_test_utils.hpp"
#include "livox_custom_msg.hpp"
#include "support/test_paths.hpp"

// livox_ros_driver2/CustomMsg as Livox's second driver writes it: the driver-1 message under the
// other package name (its own ROS type here; the md5sum is the same by ROS1's hashing rules).
namespace fire_livwo::test_livox2 {
struct CustomMsg : io_detail::livox::CustomMsg {};
}  // namespace fire_livwo::test_livox2

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<fire_livwo::test_livox2::CustomMsg> {
  static const char* value() { return MD5Sum<fire_livwo::io_detail::livox::CustomMsg>::value(); }
  static const char* value(const fire_livwo::test_livox2::CustomMsg&) { return value(); }
};
template <>
struct DataType<fire_livwo::test_livox2::CustomMsg> {
  static const char* value() { return "livox_ros_driver2/CustomMsg"; }
  static const char* value(const fire_livwo::test_livox2::CustomMsg&) { return value(); }
};
template <>
struct Definition<fire_livwo::test_livox2::CustomMsg> {
  static const char* value() {
    static const std::string text = [] {
      std::string d = Definition<fire_livwo::io_detail::livox::CustomMsg>::value();
      const std::string from = "MSG: livox_ros_driver/", to = "MSG: livox_ros_driver2/";
      d.replace(d.find(from), from.size(), to);
      return d;
    }();
    return text.c_str();
  }
  static const char* value(const fire_livwo::test_livox2::CustomMsg&) { return value(); }
};
template <>
struct HasHeader<fire_livwo::test_livox2::CustomMsg> : TrueType {};
template <>
struct IsMessage<fire_livwo::test_livox2::CustomMsg> : TrueType {};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<fire_livwo::test_livox2::CustomMsg>
    : Serializer<fire_livwo::io_detail::livox::CustomMsg> {};
}  // namespace serialization
}  // namespace ros

namespace fire_livwo {
namespace {

using sensor_msgs::PointField;
using test::error_of;
using test::TempDir;

ros::Time at(double t) { return ros::Time().fromSec(t); }

sensor_msgs::Imu imu_msg(double stamp, double gz) {
  sensor_msgs::Imu m;
  m.header.stamp = stamp == 0.0 ? ros::Time(0, 0) : at(stamp);
  m.angular_velocity.z = gz;
  m.linear_acceleration.z = 1.0;
  return m;
}

/// A two-point cloud: x y z (float32) and Velodyne `time` (float32 s).
sensor_msgs::PointCloud2 cloud_msg(double stamp, const char* extra = "time") {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp == 0.0 ? ros::Time(0, 0) : at(stamp);
  const char* names[] = {"x", "y", "z", extra};
  for (std::uint32_t k = 0; k < 4; ++k) {
    PointField f;
    f.name = names[k];
    f.offset = 4 * k;
    f.datatype = PointField::FLOAT32;
    f.count = 1;
    c.fields.push_back(f);
  }
  c.height = 1;
  c.width = 2;
  c.point_step = 16;
  c.row_step = 32;
  c.data.assign(32, 0);
  const float v[8] = {1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 2.0f, 0.0f, 0.05f};
  std::memcpy(c.data.data(), v, 32);
  return c;
}

geometry_msgs::TwistStamped speed_msg(double stamp, double v) {
  geometry_msgs::TwistStamped m;
  m.header.stamp = at(stamp);
  m.twist.linear.x = v;
  return m;
}

const char* kPreset = R"(
name: test rig
reorder_window_s: 0.5
sensors:
  imu: {topic: /imu}
  lidar: {topic: /lidar, time_field: auto}
  radar:
    topic: /radar
    trigger_topic: /trigger
    trigger_max_age_s: 0.05
    time_offset_s: 0.001
    fields: {doppler: velocity}
  camera: {topic: /camera/image}
  wheel: {type: left_right, left_topic: /wl, right_topic: /wr, track_width_m: 0.5}
)";

/// Writes the test bag: IMU at 100 Hz from 1000 s, LiDAR scans recorded 0.1 s after their
/// start (out of order against the IMU), one IMU message stamped backwards, one with a zero
/// stamp, radar clouds with zero stamps after their triggers (one without), a wheel pair.
void write_rig_bag(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int k = 0; k < 100; ++k) {
    const double t = 1000.0 + 0.01 * k;
    bag.write("/imu", at(t), imu_msg(t, 0.001 * k));
    if (k % 10 == 5) bag.write("/lidar", at(t), cloud_msg(t - 0.1));  // stored at its end
    if (k % 20 == 3) {
      bag.write("/trigger", at(t), [&] {
        std_msgs::Header h;
        h.stamp = at(t - 0.002);  // the trigger fires 2 ms before it is recorded
        return h;
      }());
    }
    if (k % 20 == 4) bag.write("/radar", at(t), cloud_msg(0.0, "velocity"));
    if (k == 50) bag.write("/imu", at(t + 0.001), imu_msg(t - 0.2, -1.0));  // backwards
    if (k == 60) bag.write("/imu", at(t + 0.001), imu_msg(0.0, -2.0));      // zero stamp
    if (k % 10 == 0) {
      bag.write("/wl", at(t), speed_msg(t, 0.9));
      bag.write("/wr", at(t + 0.0005), speed_msg(t + 0.001, 1.1));
    }
  }
  bag.write("/radar", at(1001.5), cloud_msg(0.0, "velocity"));  // no trigger before it
  bag.close();
}

TEST(SensorBagReader, SortsCountsAndReports) {
  TempDir dir;
  const std::string path = dir.file("rig.bag");
  write_rig_bag(path);
  SensorBagReader r(path, parse_sensor_bag_config(kPreset, "kPreset"));
  std::vector<Measurement> out;
  Measurement m;
  while (r.next(m)) out.push_back(m);
  const SensorBagReport& rep = r.report();
  ASSERT_EQ(rep.sensors.size(), 5u);
  // Stamps never decrease, and nothing is placed at t = 0.
  for (std::size_t i = 1; i < out.size(); ++i) {
    ASSERT_LE(stamp_of(out[i - 1]), stamp_of(out[i])) << i;
  }
  for (const auto& x : out) ASSERT_GT(stamp_of(x), 1.0);
  const SensorReport* imu = rep.find("imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_TRUE(imu->available);
  EXPECT_EQ(imu->bag_type, "sensor_msgs/Imu");
  EXPECT_EQ(imu->messages, 102u);
  EXPECT_EQ(imu->measurements, 100u);
  EXPECT_EQ(imu->backwards, 1u);
  EXPECT_EQ(imu->zero_stamp, 1u);
  const SensorReport* lidar = rep.find("lidar");
  EXPECT_EQ(lidar->measurements, 10u);
  EXPECT_EQ(lidar->out_of_window, 0u);
  // Radar: 5 triggered clouds (trigger stamp + 0.001 s), one without a trigger.
  const SensorReport* radar = rep.find("radar");
  EXPECT_EQ(radar->measurements, 5u);
  EXPECT_EQ(radar->no_trigger, 1u);
  EXPECT_EQ(rep.triggers, 5u);
  // The camera topic is not in the bag: unavailable, not an error.
  const SensorReport* camera = rep.find("camera");
  EXPECT_FALSE(camera->available);
  EXPECT_EQ(camera->messages, 0u);
  const SensorReport* wheel = rep.find("wheel");
  EXPECT_TRUE(wheel->available);
  EXPECT_EQ(wheel->measurements, 10u);
  EXPECT_EQ(wheel->unpaired, 0u);

  std::size_t radar_seen = 0, wheel_seen = 0;
  for (const auto& x : out) {
    if (const auto* s = std::get_if<RadarScan>(&x)) {
      // The k-th trigger was recorded at 1000.03 + 0.2 k with a header stamp 2 ms earlier.
      EXPECT_NEAR(s->t, 1000.03 + 0.2 * static_cast<double>(radar_seen) - 0.002 + 0.001, 1e-9);
      ASSERT_EQ(s->points.size(), 2u);
      EXPECT_FLOAT_EQ(s->points[1].doppler, 0.05f);
      ++radar_seen;
    }
    if (const auto* w = std::get_if<WheelTwist>(&x)) {
      EXPECT_DOUBLE_EQ(w->v_W.x(), 1.0);
      EXPECT_NEAR(*w->yaw_rate, 0.4, 1e-12);
      EXPECT_NEAR(w->t, 1000.0 + 0.1 * static_cast<double>(wheel_seen) + 0.0005, 1e-9);
      ++wheel_seen;
    }
    if (const auto* s = std::get_if<LidarScan>(&x)) {
      EXPECT_FLOAT_EQ(s->points[1].time_offset, 0.05f);
    }
  }
  // Problems name the topic and the reason.
  bool backwards = false, zero = false, trigger = false;
  for (const auto& p : rep.problems) {
    backwards = backwards || (p.find("topic '/imu'") != std::string::npos &&
                              p.find("before the previous") != std::string::npos);
    zero = zero || p.find("header stamp is zero") != std::string::npos;
    trigger = trigger || p.find("no unused trigger on '/trigger'") != std::string::npos;
  }
  EXPECT_TRUE(backwards);
  EXPECT_TRUE(zero);
  EXPECT_TRUE(trigger);
}

TEST(SensorBagReader, RecordClockAndOffsetAndWindow) {
  TempDir dir;
  const std::string path = dir.file("clock.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 20; ++k) {
      const double t = 50.0 + 0.1 * k;
      bag.write("/imu", at(t), imu_msg(7.0 + 0.1 * k, 0.0));  // header in another clock
    }
    // A scan stamped 2 s before the newest IMU (in the record clock): beyond a 0.5 s window.
    bag.write("/lidar", at(52.0), cloud_msg(0.0));
    bag.close();
  }
  SensorBagConfig c = parse_sensor_bag_config(R"(
reorder_window_s: 0.5
sensors:
  imu: {topic: /imu, stamp: record, time_offset_s: -0.25}
  lidar: {topic: /lidar, stamp: record, time_offset_s: -2.0}
)",
                                              "clock");
  SensorBagReader r(path, c);
  Measurement m;
  std::vector<double> imu;
  while (r.next(m)) {
    ASSERT_TRUE(std::holds_alternative<ImuSample>(m));
    imu.push_back(stamp_of(m));
  }
  ASSERT_EQ(imu.size(), 20u);
  EXPECT_NEAR(imu.front(), 49.75, 1e-9);
  EXPECT_EQ(r.report().find("lidar")->out_of_window, 1u);
  // With a 3 s window it is re-sorted into place instead.
  c.reorder_window_s = 3.0;
  SensorBagReader wide(path, c);
  std::size_t n = 0;
  double last = 0.0;
  while (wide.next(m)) {
    EXPECT_GE(stamp_of(m), last);
    last = stamp_of(m);
    ++n;
  }
  EXPECT_EQ(n, 21u);
}

TEST(SensorBagReader, LivoxCustomMsgBagFromADriver) {
  TempDir dir;
  const std::string path = dir.file("livox.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    io_detail::livox::CustomMsg msg;
    msg.timebase = 1234567890000000000ull;
    msg.header.stamp = ros::Time().fromNSec(msg.timebase);
    msg.points.resize(3);
    for (std::uint32_t i = 0; i < 3; ++i) {
      msg.points[i].offset_time = 1000000u * i;
      msg.points[i].x = 1.0f + static_cast<float>(i);
      msg.points[i].reflectivity = 50;
      msg.points[i].line = 2;
    }
    msg.point_num = 3;
    bag.write("/livox/lidar", msg.header.stamp, msg);
    sensor_msgs::Imu imu = imu_msg(1234567890.0, 0.0);
    bag.write("/livox/imu", imu.header.stamp, imu);
    bag.close();
  }
  {  // the connection carries the md5sum and type a Livox driver writes
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View v(bag, rosbag::TopicQuery("/livox/lidar"));
    ASSERT_EQ(v.getConnections().size(), 1u);
    EXPECT_EQ(v.getConnections()[0]->md5sum, "e4d6829bdfe657cb6c21a746c86b21a6");
    EXPECT_EQ(v.getConnections()[0]->datatype, "livox_ros_driver/CustomMsg");
  }
  SensorBagReader r(path, parse_sensor_bag_config(R"(
sensors:
  imu: {topic: /livox/imu, acc_unit: g}
  lidar: {topic: /livox/lidar, type: livox_ros_driver/CustomMsg}
)",
                                                  "livox"));
  Measurement m;
  ASSERT_TRUE(r.next(m));
  ASSERT_TRUE(std::holds_alternative<ImuSample>(m));  // IMU first at a tie
  EXPECT_DOUBLE_EQ(std::get<ImuSample>(m).acc.z(), 9.80665);
  ASSERT_TRUE(r.next(m));
  const auto& scan = std::get<LidarScan>(m);
  EXPECT_EQ(scan.t, 1234567890.0);
  ASSERT_EQ(scan.points.size(), 3u);
  EXPECT_FLOAT_EQ(scan.points[2].time_offset, 0.002f);
  EXPECT_EQ(scan.points[2].intensity, 50.0f);
  EXPECT_EQ(scan.points[2].ring, 2);
  EXPECT_FALSE(r.next(m));
}

TEST(SensorBagReader, LivoxDriver2CustomMsgIsReadAsTheDriver1Message) {
  TempDir dir;
  const std::string path = dir.file("livox2.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    test_livox2::CustomMsg msg;
    msg.timebase = 1700000000500000000ull;
    msg.header.stamp = ros::Time().fromNSec(msg.timebase);
    msg.points.resize(2);
    for (std::uint32_t i = 0; i < 2; ++i) {
      msg.points[i].offset_time = 2000000u * i;
      msg.points[i].x = 3.0f;
      msg.points[i].y = static_cast<float>(i);
      msg.points[i].reflectivity = 80;
      msg.points[i].line = 1;
    }
    msg.point_num = 2;
    bag.write("/livox/lidar", msg.header.stamp, msg);
    bag.close();
  }
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View v(bag, rosbag::TopicQuery("/livox/lidar"));
    ASSERT_EQ(v.getConnections().size(), 1u);
    EXPECT_EQ(v.getConnections()[0]->datatype, "livox_ros_driver2/CustomMsg");
    EXPECT_EQ(v.getConnections()[0]->md5sum, "e4d6829bdfe657cb6c21a746c86b21a6");
  }
  SensorBagReader r(
      path,
      parse_sensor_bag_config(
          "sensors: {lidar: {topic: /livox/lidar, type: livox_ros_driver2/CustomMsg}}", "l2"));
  Measurement m;
  ASSERT_TRUE(r.next(m));
  const auto& scan = std::get<LidarScan>(m);
  EXPECT_DOUBLE_EQ(scan.t, 1700000000.5);
  ASSERT_EQ(scan.points.size(), 2u);
  EXPECT_EQ(scan.points[1].p_L, Eigen::Vector3f(3.0f, 1.0f, 0.0f));
  EXPECT_FLOAT_EQ(scan.points[1].time_offset, 0.002f);
  EXPECT_EQ(scan.points[1].intensity, 80.0f);
  EXPECT_FALSE(r.next(m));
  // The driver-1 type on this topic is refused naming both types.
  const std::string e = error_of<std::invalid_argument>([&] {
    SensorBagReader r1(path, parse_sensor_bag_config("sensors: {lidar: {topic: /livox/lidar, type: "
                                                     "livox_ros_driver/CustomMsg}}",
                                                     "l1.yaml"));
  });
  EXPECT_NE(e.find("topic '/livox/lidar' holds livox_ros_driver2/CustomMsg, but l1.yaml configures "
                   "it as livox_ros_driver/CustomMsg"),
            std::string::npos)
      << e;
}

TEST(SensorBagReader, ATopicOfAnotherTypeIsAnErrorNamingBoth) {
  TempDir dir;
  const std::string path = dir.file("types.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.write("/imu", at(1.0), cloud_msg(1.0));
    bag.close();
  }
  const std::string e = error_of<std::invalid_argument>([&] {
    SensorBagReader r(path, parse_sensor_bag_config("sensors: {imu: {topic: /imu}}", "p.yaml"));
  });
  EXPECT_NE(e.find("topic '/imu' holds sensor_msgs/PointCloud2, but p.yaml configures it as "
                   "sensor_msgs/Imu"),
            std::string::npos)
      << e;
}

TEST(SensorBagConfig, StrictKeysAndValues) {
  auto err = [](const std::string& yaml) {
    return error_of<std::invalid_argument>([&] { parse_sensor_bag_config(yaml, "p.yaml"); });
  };
  EXPECT_NE(err("sensors: {imu: {topic: /imu, rate: 200}}")
                .find("p.yaml: key 'sensors.imu.rate' = '200': unknown key"),
            std::string::npos);
  EXPECT_NE(err("sensors: {imu: {topic: /imu, acc_unit: mg}}")
                .find("key 'sensors.imu.acc_unit' = 'mg': must be one of m/s2, g"),
            std::string::npos);
  EXPECT_NE(err("sensors: {lidar: {topic: /l, time_field: stamp}}")
                .find("key 'sensors.lidar.time_field' = 'stamp': a named time field needs"),
            std::string::npos);
  EXPECT_NE(err("sensors: {wheel: {type: left_right, left_topic: /a, right_topic: /b}}")
                .find("key 'sensors.wheel.track_width_m' = '<missing>'"),
            std::string::npos);
  EXPECT_NE(err("sensors: {radar: {topic: /r, fields: {doppler: v}, filter: {max_range: 5}}}")
                .find("key 'sensors.radar.filter.max_range' = '5': unknown key"),
            std::string::npos);
  EXPECT_NE(err("sensors: {lidar: {topic: /l, type: sensor_msgs/LaserScan}}")
                .find("'sensor_msgs/LaserScan': must be one of"),
            std::string::npos);
  EXPECT_NE(err("sensors: {}").find("names no sensor"), std::string::npos);
  EXPECT_NE(err("reorder_window: 1\nsensors: {imu: {topic: /i}}")
                .find("key 'reorder_window' = '1': unknown key (wrong or missing unit? expected "
                      "'reorder_window_s')"),
            std::string::npos);
  // Defaults as docs/bags.md says.
  const SensorBagConfig d = parse_sensor_bag_config(
      "sensors: {imu: {topic: /i}, lidar: {topic: /l}, camera: {topic: /c}, wheel: {topic: /w}}",
      "d");
  EXPECT_EQ(d.reorder_window_s, 1.0);
  EXPECT_EQ(d.imu->clock.stamp, StampSource::kHeader);
  EXPECT_EQ(d.imu->clock.time_offset_s, 0.0);
  EXPECT_EQ(d.imu->decode.acc_unit, AccelerationUnit::kMps2);
  EXPECT_EQ(d.imu->decode.g_mps2, 9.80665);
  EXPECT_EQ(d.lidar->type, LidarMessageType::kPointCloud2);
  EXPECT_EQ(d.lidar->format.time_field, "auto");
  EXPECT_EQ(d.lidar->format.intensity_field, "auto");
  EXPECT_EQ(d.lidar->format.ring_field, "auto");
  EXPECT_EQ(d.lidar->format.stamp, ScanStampReference::kStart);
  EXPECT_EQ(d.lidar->format.scan_period_s, 0.1);
  EXPECT_EQ(d.camera->type, CameraMessageType::kImage);
  EXPECT_FALSE(d.camera->decode.grey);
  EXPECT_EQ(d.camera->decode.mono16_max, 65535.0);
  EXPECT_EQ(d.wheel->type, WheelSource::kOdometry);
  EXPECT_TRUE(d.wheel->yaw_rate);
  EXPECT_EQ(d.wheel->pair_max_dt_s, 0.02);
}

TEST(SensorBagConfig, EveryShippedPresetParses) {
  const std::filesystem::path dir = std::filesystem::path(FIRE_LIVWO_SOURCE_DIR) / "config/presets";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_TRUE(is_sensor_bag_config(e.path().string()));
    EXPECT_NO_THROW(load_sensor_bag_config(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 5u);
  EXPECT_FALSE(is_sensor_bag_config(std::string(FIRE_LIVWO_SOURCE_DIR) +
                                    "/config/radar/ti_mmwave_rospkg.yaml"));
}

TEST(SensorBagReader, SimulatorBagThroughItsPresetEqualsBagReader) {
  TempDir dir;
  const std::string path = dir.file("sim.bag");
  {
    BagWriter w(path);
    for (int k = 0; k < 50; ++k) {
      const double t = 0.005 * k;
      ImuSample s;
      s.t = t;
      s.gyro = Eigen::Vector3d(0.01 * k, -0.2, 0.3);
      s.acc = Eigen::Vector3d(0.1, 0.2, 9.81);
      w.write(s);
      if (k % 10 == 0) {
        LidarScan l;
        l.t = t;
        for (int i = 0; i < 5; ++i) {
          LidarPoint p;
          p.p_L = Eigen::Vector3f(static_cast<float>(i), 1.5f, -0.25f);
          p.intensity = 12.5f * static_cast<float>(i);
          p.time_offset = 0.0123f * static_cast<float>(i);
          p.ring = static_cast<std::uint16_t>(i);
          p.label = static_cast<std::uint8_t>(i % 2);
          l.points.push_back(p);
        }
        w.write(l);
        RadarScan r;
        r.t = t + 0.001;
        RadarPoint q;
        q.p_R = Eigen::Vector3f(3.0f, -1.0f, 0.5f);
        q.doppler = -0.75f;
        q.power = 12.0f;
        q.label = 2;
        r.points.push_back(q);
        w.write(r);
        Image img;
        img.t = t + 0.002;
        img.exposure_s = 0.004;
        img.width = 4;
        img.height = 3;
        img.data.assign(12, static_cast<std::uint8_t>(k));
        w.write(img);
        WheelTwist wt;
        wt.t = t + 0.003;
        wt.v_W = Eigen::Vector3d(0.5, 0.0, 0.0);
        wt.yaw_rate = 0.05;
        w.write(wt);
      }
    }
    w.close();
  }
  BagReader ref(path);
  SensorBagReader r(path, load_sensor_bag_config(std::string(FIRE_LIVWO_SOURCE_DIR) +
                                                 "/config/presets/simulator.yaml"));
  Measurement a, b;
  std::size_t n = 0;
  while (ref.next(a)) {
    ASSERT_TRUE(r.next(b)) << n;
    ASSERT_EQ(a.index(), b.index()) << n;
    ASSERT_EQ(stamp_of(a), stamp_of(b)) << n;
    if (const auto* la = std::get_if<LidarScan>(&a)) {
      const auto& lb = std::get<LidarScan>(b);
      ASSERT_EQ(la->points.size(), lb.points.size());
      for (std::size_t i = 0; i < la->points.size(); ++i) {
        EXPECT_EQ(la->points[i].p_L, lb.points[i].p_L);
        EXPECT_EQ(la->points[i].time_offset, lb.points[i].time_offset);
        EXPECT_EQ(la->points[i].intensity, lb.points[i].intensity);
        EXPECT_EQ(la->points[i].ring, lb.points[i].ring);
        EXPECT_EQ(la->points[i].label, lb.points[i].label);
      }
    } else if (const auto* ra = std::get_if<RadarScan>(&a)) {
      const auto& rb = std::get<RadarScan>(b);
      ASSERT_EQ(ra->points.size(), rb.points.size());
      EXPECT_EQ(ra->points[0].p_R, rb.points[0].p_R);
      EXPECT_EQ(ra->points[0].doppler, rb.points[0].doppler);
      EXPECT_EQ(ra->points[0].power, rb.points[0].power);
      EXPECT_EQ(ra->points[0].label, rb.points[0].label);
    } else if (const auto* ia = std::get_if<Image>(&a)) {
      const auto& ib = std::get<Image>(b);
      EXPECT_EQ(ia->data, ib.data);
      EXPECT_EQ(ia->exposure_s, ib.exposure_s);
      EXPECT_EQ(ia->exposure_s, 0.004);
    } else if (const auto* wa = std::get_if<WheelTwist>(&a)) {
      const auto& wb = std::get<WheelTwist>(b);
      EXPECT_EQ(wa->v_W, wb.v_W);
      EXPECT_EQ(wa->yaw_rate, wb.yaw_rate);
    } else {
      EXPECT_EQ(std::get<ImuSample>(a).gyro, std::get<ImuSample>(b).gyro);
      EXPECT_EQ(std::get<ImuSample>(a).acc, std::get<ImuSample>(b).acc);
    }
    ++n;
  }
  EXPECT_FALSE(r.next(b));
  EXPECT_EQ(n, 50u + 5u * 4u);
}

TEST(SensorBagReader, RealTiRadarBagThroughItsPreset) {
  const std::string bag = std::string(FIRE_LIVWO_SHARED_DIR) +
                          "/data/real/ti_mmwave_radar_imu/demo_ti_mmwave_rospkg_format.bag";
  if (!std::filesystem::is_regular_file(bag)) GTEST_SKIP() << bag << " is not here";
  const SensorBagConfig preset = load_sensor_bag_config(std::string(FIRE_LIVWO_SOURCE_DIR) +
                                                        "/config/presets/ti_mmwave_rospkg.yaml");
  // The preset says what the radar configuration file says.
  const RadarConfig file =
      load_radar_config(std::string(FIRE_LIVWO_SOURCE_DIR) + "/config/radar/ti_mmwave_rospkg.yaml");
  const RadarConfig& fe = preset.radar->front_end;
  EXPECT_EQ(fe.bag.radar_topic, file.bag.radar_topic);
  EXPECT_EQ(fe.bag.trigger_topic, file.bag.trigger_topic);
  EXPECT_EQ(fe.bag.trigger_max_age_s, file.bag.trigger_max_age_s);
  EXPECT_EQ(fe.bag.stamp_offset_s, file.bag.stamp_offset_s);
  EXPECT_EQ(preset.imu->topic, file.bag.imu_topic);
  EXPECT_EQ(fe.fields.doppler, file.fields.doppler);
  EXPECT_EQ(fe.fields.power, file.fields.power);
  EXPECT_EQ(fe.filter.min_power_db, file.filter.min_power_db);
  EXPECT_EQ(fe.ego_velocity.inlier_threshold_mps, file.ego_velocity.inlier_threshold_mps);
  EXPECT_EQ(fe.doppler_sigma_mps, file.doppler_sigma_mps);
  EXPECT_EQ(fe.time_offset_s, file.time_offset_s);
  EXPECT_TRUE(fe.T_I_R.isApprox(file.T_I_R, 0.0));
  EXPECT_EQ(preset.imu->noise->acc_noise_density, file.imu.acc_noise_density);

  SensorBagReaderOptions options;
  options.keep_radar_clouds = true;
  SensorBagReader r(bag, preset, options);
  RadarBagReader ref(bag, file.bag);
  std::vector<RadarScan> ref_scans;
  RadarBagItem item;
  while (ref.next(item)) {
    if (const auto* c = std::get_if<PointCloudMessage>(&item)) {
      RadarScan s;
      decode_radar_cloud(*c, file.fields, s);
      ref_scans.push_back(s);
    }
  }
  Measurement m;
  std::size_t imu = 0, radar = 0;
  double last = -1.0;
  while (r.next(m)) {
    ASSERT_GE(stamp_of(m), last);
    last = stamp_of(m);
    ASSERT_GT(last, 1.0);
    if (std::holds_alternative<ImuSample>(m)) ++imu;
    if (const auto* s = std::get_if<RadarScan>(&m)) {
      ASSERT_LT(radar, ref_scans.size());
      EXPECT_EQ(s->t, ref_scans[radar].t);
      ASSERT_EQ(s->points.size(), ref_scans[radar].points.size());
      for (std::size_t i = 0; i < s->points.size(); ++i) {
        EXPECT_EQ(s->points[i].doppler, ref_scans[radar].points[i].doppler);
        EXPECT_EQ(s->points[i].p_R, ref_scans[radar].points[i].p_R);
      }
      EXPECT_EQ(r.last_radar_cloud().t, s->t);
      EXPECT_EQ(r.last_radar_cloud().size(), s->points.size());
      ++radar;
    }
  }
  const SensorBagReport& rep = r.report();
  EXPECT_EQ(imu, 8270u);
  EXPECT_EQ(radar, 412u);
  EXPECT_EQ(radar, ref_scans.size());
  EXPECT_EQ(rep.find("radar")->no_trigger, ref.report().skipped_no_stamp);
  EXPECT_EQ(rep.find("radar")->malformed, 0u);
  EXPECT_EQ(rep.find("imu")->backwards + rep.find("imu")->out_of_window, 0u);
  EXPECT_GE(rep.triggers, 412u);
}

}  // namespace
}  // namespace fire_livwo
