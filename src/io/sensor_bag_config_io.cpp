// The bag presets (sensor_bag_config.hpp), read with the strict YAML reader.
#include <fire_livwo/io/sensor_bag_config.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "radar_config_sections.hpp"
#include "strict_yaml.hpp"

namespace fire_livwo {
namespace {

using io_detail::above;
using io_detail::at_least;
using io_detail::Range;
using io_detail::YamlMap;

constexpr double kMaxClockOffsetS = 1e9;  // clocks of a bag may be years apart

SensorClock read_clock(YamlMap& m) {
  SensorClock c;
  if (m.optional("stamp").IsDefined()) {
    c.stamp = m.choice<StampSource>(
        "stamp", {{"header", StampSource::kHeader}, {"record", StampSource::kRecord}});
  }
  c.time_offset_s =
      m.number_or("time_offset_s", c.time_offset_s, Range{-kMaxClockOffsetS, kMaxClockOffsetS});
  return c;
}

template <typename T>
T choice_or(YamlMap& m, const std::string& key, T fallback,
            std::initializer_list<std::pair<const char*, T>> options) {
  return m.optional(key).IsDefined() ? m.choice<T>(key, options) : fallback;
}

/// A field-name setting: "auto", "none" or a field name (non-empty).
std::string field_setting(YamlMap& m, const std::string& key, const std::string& fallback) {
  const std::string v = m.text_or(key, fallback);
  if (v.empty()) m.fail(m.key_path(key), v, "must be auto, none or a field name");
  return v;
}

ImuTopicConfig read_imu(YamlMap& m) {
  ImuTopicConfig c;
  c.topic = m.text("topic");
  c.clock = read_clock(m);
  c.decode.acc_unit =
      choice_or<AccelerationUnit>(m, "acc_unit", c.decode.acc_unit,
                                  {{"m/s2", AccelerationUnit::kMps2}, {"g", AccelerationUnit::kG}});
  c.decode.g_mps2 = m.number_or("g_mps2", c.decode.g_mps2, Range{9.0, 10.5});
  if (m.optional("noise").IsDefined()) {
    YamlMap n = m.child("noise");
    c.noise = io_detail::read_imu_noise(n, ImuNoise{});
  }
  m.finish();
  return c;
}

LidarTopicConfig read_lidar(YamlMap& m) {
  LidarTopicConfig c;
  c.topic = m.text("topic");
  c.type = choice_or<LidarMessageType>(
      m, "type", c.type,
      {{"sensor_msgs/PointCloud2", LidarMessageType::kPointCloud2},
       {"livox_ros_driver/CustomMsg", LidarMessageType::kLivoxCustomMsg},
       {"livox_ros_driver2/CustomMsg", LidarMessageType::kLivox2CustomMsg}});
  c.clock = read_clock(m);
  LidarCloudFormat& f = c.format;
  f.time_field = field_setting(m, "time_field", f.time_field);
  f.time_unit = choice_or<PointTimeUnit>(m, "time_unit", f.time_unit,
                                         {{"auto", PointTimeUnit::kAuto},
                                          {"s", PointTimeUnit::kSeconds},
                                          {"ms", PointTimeUnit::kMilliseconds},
                                          {"us", PointTimeUnit::kMicroseconds},
                                          {"ns", PointTimeUnit::kNanoseconds}});
  f.time_reference = choice_or<PointTimeReference>(m, "time_reference", f.time_reference,
                                                   {{"auto", PointTimeReference::kAuto},
                                                    {"relative", PointTimeReference::kRelative},
                                                    {"absolute", PointTimeReference::kAbsolute}});
  if (f.time_field != "auto" && f.time_field != "none" &&
      (f.time_unit == PointTimeUnit::kAuto || f.time_reference == PointTimeReference::kAuto)) {
    m.fail(m.key_path("time_field"), f.time_field,
           "a named time field needs time_unit (s, ms, us, ns) and time_reference (relative, "
           "absolute)");
  }
  f.intensity_field = field_setting(m, "intensity_field", f.intensity_field);
  f.ring_field = field_setting(m, "ring_field", f.ring_field);
  f.stamp = choice_or<ScanStampReference>(
      m, "scan_stamp", f.stamp,
      {{"start", ScanStampReference::kStart}, {"end", ScanStampReference::kEnd}});
  f.scan_period_s = m.number_or("scan_period_s", f.scan_period_s, Range{0.0, 10.0, true});
  m.finish();
  return c;
}

RadarTopicConfig read_radar(YamlMap& m) {
  RadarTopicConfig c;
  RadarBagOptions& b = c.front_end.bag;
  b.radar_topic = m.text("topic");
  c.type = choice_or<RadarMessageType>(m, "type", c.type,
                                       {{"sensor_msgs/PointCloud2", RadarMessageType::kPointCloud2},
                                        {"sensor_msgs/PointCloud", RadarMessageType::kPointCloud}});
  c.clock = read_clock(m);
  b.stamp_offset_s = c.clock.time_offset_s;
  b.trigger_topic = m.text_or("trigger_topic", b.trigger_topic);
  b.trigger_max_age_s = m.number_or("trigger_max_age_s", b.trigger_max_age_s, at_least(0.0));
  c.odometry_from_preset = m.optional("odometry").IsDefined();
  io_detail::read_radar_front_end(m, c.front_end);
  m.finish();
  return c;
}

CameraTopicConfig read_camera(YamlMap& m) {
  CameraTopicConfig c;
  c.topic = m.text("topic");
  c.type = choice_or<CameraMessageType>(
      m, "type", c.type,
      {{"sensor_msgs/Image", CameraMessageType::kImage},
       {"sensor_msgs/CompressedImage", CameraMessageType::kCompressedImage}});
  c.clock = read_clock(m);
  c.decode.grey = m.boolean_or("grey", c.decode.grey);
  c.decode.mono16_max = m.number_or("mono16_max", c.decode.mono16_max, Range{0.0, 65535.0, true});
  c.exposure_topic = m.text_or("exposure_topic", c.exposure_topic);
  m.finish();
  return c;
}

WheelTopicConfig read_wheel(YamlMap& m) {
  WheelTopicConfig c;
  c.type = choice_or<WheelSource>(
      m, "type", c.type,
      {{"nav_msgs/Odometry", WheelSource::kOdometry},
       {"geometry_msgs/TwistStamped", WheelSource::kTwistStamped},
       {"geometry_msgs/TwistWithCovarianceStamped", WheelSource::kTwistWithCovarianceStamped},
       {"left_right", WheelSource::kLeftRight}});
  c.clock = read_clock(m);
  if (c.type == WheelSource::kLeftRight) {
    c.left_topic = m.text("left_topic");
    c.right_topic = m.text("right_topic");
    c.track_width_m = m.number("track_width_m", Range{0.0, 100.0, true});
    c.pair_max_dt_s = m.number_or("pair_max_dt_s", c.pair_max_dt_s, above(0.0));
    if (c.left_topic == c.right_topic) {
      m.fail(m.key_path("right_topic"), c.right_topic, "must differ from left_topic");
    }
  } else {
    c.topic = m.text("topic");
    c.yaw_rate = m.boolean_or("yaw_rate", c.yaw_rate);
  }
  m.finish();
  return c;
}

SensorBagConfig read(const YAML::Node& node, const std::string& source) {
  SensorBagConfig c;
  c.source = source;
  YamlMap root(node, "", source);
  c.name = root.text_or("name", c.name);
  c.calibration = root.text_or("calibration", c.calibration);
  c.reorder_window_s = root.number_or("reorder_window_s", c.reorder_window_s, Range{0.0, 60.0});
  YamlMap s = root.child("sensors");
  if (s.optional("imu").IsDefined()) {
    YamlMap m = s.child("imu");
    c.imu = read_imu(m);
  }
  if (s.optional("lidar").IsDefined()) {
    YamlMap m = s.child("lidar");
    c.lidar = read_lidar(m);
  }
  if (s.optional("radar").IsDefined()) {
    YamlMap m = s.child("radar");
    c.radar = read_radar(m);
  }
  if (s.optional("camera").IsDefined()) {
    YamlMap m = s.child("camera");
    c.camera = read_camera(m);
  }
  if (s.optional("wheel").IsDefined()) {
    YamlMap m = s.child("wheel");
    c.wheel = read_wheel(m);
  }
  s.finish();
  root.optional("odometry");  // the odometry's configuration: load_odometry_config() reads it
  root.finish();
  if (!c.imu && !c.lidar && !c.radar && !c.camera && !c.wheel) {
    io_detail::yaml_fail(source, "sensors", "{}",
                         "names no sensor (imu, lidar, radar, camera, wheel)");
  }
  return c;
}

YAML::Node parse(const std::string& yaml, const std::string& source) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& ex) {
    throw std::runtime_error(source + ": not valid YAML: " + ex.what());
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bag preset '" + path + "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

SensorBagConfig parse_sensor_bag_config(const std::string& yaml, const std::string& source) {
  return read(parse(yaml, source), source);
}

SensorBagConfig load_sensor_bag_config(const std::string& path) {
  return parse_sensor_bag_config(slurp(path), path);
}

bool is_sensor_bag_config(const std::string& path) {
  const YAML::Node n = parse(slurp(path), path);
  return n.IsMap() && n["sensors"].IsDefined();
}

SensorBagConfig sensor_bag_config_of(const RadarConfig& radar, const std::string& source) {
  SensorBagConfig c;
  c.source = source;
  c.name = "radar configuration " + source;
  RadarTopicConfig r;
  r.front_end = radar;
  r.clock.time_offset_s = radar.bag.stamp_offset_s;
  r.odometry_from_preset = true;
  c.radar = r;
  if (!radar.bag.imu_topic.empty()) {
    ImuTopicConfig imu;
    imu.topic = radar.bag.imu_topic;
    imu.noise = radar.imu;
    c.imu = imu;
  }
  return c;
}

}  // namespace fire_livwo
