// Scenario parsing and validation (yaml-cpp). Every key is checked: unknown keys are rejected
// (with a hint when only the unit suffix differs), values are range-checked, and every error
// names the key path and the offending value.
#include <fire_livwo/sim/scenario.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

namespace fire_livwo {
namespace detail {

constexpr double kDeg = M_PI / 180.0;

/// Strips a unit suffix (`_m`, `_deg`, ...) so that `speed` and `speed_mps` share a stem.
std::string key_stem(const std::string& key) {
  static const char* kSuffixes[] = {
      "_mps3_rthz", "_mps2_rthz", "_radps2_rthz", "_radps_rthz", "_per_100m", "_per_m",
      "_radps",     "_mps2",      "_mps",         "_deg",        "_rad",      "_hz",
      "_ms",        "_m",         "_s",           "_px",         "_pct",      "_dn"};
  for (const char* suf : kSuffixes) {
    const std::string s(suf);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      return key.substr(0, key.size() - s.size());
    }
  }
  return key;
}

std::string node_text(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<null>";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& value,
                       const std::string& why) {
  throw std::invalid_argument(source + ": key '" + key + "' = '" + value + "': " + why);
}

/// A YAML map with its key path; records which keys were read so that unknown ones are errors.
class Section {
 public:
  Section(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {
    if (!node_.IsMap())
      fail(source_, path_.empty() ? "<root>" : path_, node_text(node_), "expected a map");
  }

  [[nodiscard]] std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  [[nodiscard]] bool has(const std::string& key) {
    known_.insert(key);
    return node_[key].IsDefined() && !node_[key].IsNull();
  }
  YAML::Node raw(const std::string& key, bool required) {
    known_.insert(key);
    YAML::Node n = node_[key];
    if ((!n.IsDefined() || n.IsNull()) && required) {
      for (const auto& kv : node_) {  // the same quantity under another unit?
        const std::string other = kv.first.as<std::string>();
        if (other != key && key_stem(other) == key_stem(key)) {
          fail(source_, key_path(other), node_text(kv.second),
               "wrong or missing unit, expected '" + key + "'");
        }
      }
      fail(source_, key_path(key), "<missing>", "required key is missing");
    }
    return n;
  }

  /// A number in [lo, hi] (open bound when `open_lo`).
  double number(const std::string& key, bool required, double fallback, double lo, double hi,
                bool open_lo = false) {
    const YAML::Node n = raw(key, required);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    const double v = parse_double(n, key);
    if (!(open_lo ? v > lo : v >= lo) || !(v <= hi)) {
      std::ostringstream why;
      why << "must be in " << (open_lo ? "(" : "[") << lo << ", " << hi << "]";
      fail(source_, key_path(key), node_text(n), why.str());
    }
    return v;
  }
  int integer(const std::string& key, bool required, int fallback, int lo, int hi) {
    const YAML::Node n = raw(key, required);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    const double v = parse_double(n, key);
    if (std::floor(v) != v || v < lo || v > hi) {
      fail(source_, key_path(key), node_text(n),
           "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(v);
  }
  bool boolean(const std::string& key, bool fallback) {
    const YAML::Node n = raw(key, false);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    bool b = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
      fail(source_, key_path(key), node_text(n), "must be true or false");
    }
    return b;
  }
  std::string text(const std::string& key, bool required, const std::string& fallback) {
    const YAML::Node n = raw(key, required);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (!n.IsScalar()) fail(source_, key_path(key), node_text(n), "must be a string");
    return n.Scalar();
  }
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback, double bound) {
    const YAML::Node n = raw(key, false);
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (!n.IsSequence() || n.size() != 3) {
      fail(source_, key_path(key), node_text(n), "must be a list of 3 numbers");
    }
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      v[i] = parse_double(n[static_cast<std::size_t>(i)], key);
      if (std::abs(v[i]) > bound) {
        fail(source_, key_path(key), node_text(n),
             "components must be within ±" + std::to_string(bound));
      }
    }
    return v;
  }
  Section child(const std::string& key, bool required) {
    YAML::Node n = raw(key, required);
    if (!n.IsDefined() || n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    return Section(n, key_path(key), source_);
  }

  /// Rejects keys that were never asked for; hints at the expected unit suffix.
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (known_.count(key)) continue;
      std::string hint;
      for (const auto& k : known_) {
        if (key_stem(k) == key_stem(key)) hint = " (wrong or missing unit? expected '" + k + "')";
      }
      fail(source_, key_path(key), node_text(kv.second), "unknown key" + hint);
    }
  }
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  double parse_double(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
      fail(source_, key_path(key), node_text(n), "must be a finite number");
    }
    return v;
  }

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::set<std::string> known_;
};

Eigen::Matrix3d rpy_to_matrix(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Extrinsic block {translation_m: [..], rpy_deg: [..]}; `optical` appends the body→optical
/// rotation (camera z forward, x right, y down).
Eigen::Isometry3d extrinsic(Section& parent, const std::string& key, const Eigen::Vector3d& t0,
                            const Eigen::Vector3d& rpy0_deg, bool optical) {
  Section s = parent.child(key, false);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = s.vec3("translation_m", t0, 10.0);
  Eigen::Matrix3d R = rpy_to_matrix(s.vec3("rpy_deg", rpy0_deg, 360.0) * kDeg);
  if (optical) {
    Eigen::Matrix3d R_body_optical;
    R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    R = R * R_body_optical;
  }
  T.linear() = R;
  s.finish();
  return T;
}

WallTexture parse_texture(Section& s, const std::string& key) {
  const std::string t = s.text(key, true, "");
  if (t == "rich") return WallTexture::kRich;
  if (t == "weak") return WallTexture::kWeak;
  if (t == "repetitive") return WallTexture::kRepetitive;
  fail(s.source(), s.key_path(key), t, "must be one of rich, weak, repetitive");
}

}  // namespace detail

Scenario parse_scenario_yaml(const std::string& yaml_text, const std::string& source) {
  using detail::kDeg;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(source + ": the scenario must be a YAML map");
  detail::Section top(root, "", source);
  Scenario sc;
  sc.yaml = yaml_text;
  sc.name = top.text("name", true, "");
  {
    const YAML::Node n = top.raw("seed", true);
    std::uint64_t seed = 0;
    if (!n.IsScalar() || !YAML::convert<std::uint64_t>::decode(n, seed)) {
      detail::fail(source, "seed", detail::node_text(n), "must be a non-negative integer");
    }
    sc.seed = seed;
  }
  sc.control_points = top.integer("control_points", false, 20, 2, 1000);
  sc.noiseless = top.boolean("noiseless", false);

  {
    detail::Section t = top.child("tunnel", true);
    sc.width_m = t.number("width_m", true, 0, 1.0, 30.0);
    sc.wall_height_m = t.number("wall_height_m", true, 0, 0.5, 20.0);
    sc.arch_height_m = t.number("arch_height_m", true, 0, 0.0, 15.0);
    t.finish();
  }
  {
    const YAML::Node secs = top.raw("sections", true);
    if (!secs.IsSequence() || secs.size() == 0) {
      detail::fail(source, "sections", detail::node_text(secs), "must be a non-empty list");
    }
    for (std::size_t i = 0; i < secs.size(); ++i) {
      detail::Section s(secs[i], "sections[" + std::to_string(i) + "]", source);
      TunnelSection ts;
      ts.name = s.text("name", false, "section" + std::to_string(i));
      ts.length_m = s.number("length_m", true, 0, 0.0, 10000.0, true);
      ts.turn_rad = s.number("turn_deg", false, 0.0, -180.0, 180.0) * kDeg;
      ts.grade_end = s.number("grade_pct", false, 0.0, -30.0, 30.0) / 100.0;
      ts.texture = detail::parse_texture(s, "texture");
      ts.roughness_m = s.number("roughness_m", false, 0.05, 0.0, 0.5);
      ts.pillars_per_100m = s.number("pillars_per_100m", false, 0.0, 0.0, 100.0);
      ts.niches_per_100m = s.number("niches_per_100m", false, 0.0, 0.0, 30.0);
      ts.galleries_per_100m = s.number("galleries_per_100m", false, 0.0, 0.0, 10.0);
      ts.roof_bolt_spacing_m = s.number("roof_bolt_spacing_m", false, 0.0, 0.0, 50.0);
      ts.pipe = s.boolean("pipe", false);
      ts.cable_tray = s.boolean("cable_tray", false);
      s.finish();
      sc.sections.push_back(ts);
    }
  }
  {
    const YAML::Node zones = top.raw("smoke", false);
    if (zones.IsDefined() && !zones.IsNull()) {
      if (!zones.IsSequence())
        detail::fail(source, "smoke", detail::node_text(zones), "must be a list");
      for (std::size_t i = 0; i < zones.size(); ++i) {
        detail::Section s(zones[i], "smoke[" + std::to_string(i) + "]", source);
        SmokeZone z;
        z.start_m = s.number("start_m", true, 0, 0.0, 1e5);
        z.end_m = s.number("end_m", true, 0, 0.0, 1e5);
        z.peak_m = s.number("peak_m", false, 0.5 * (z.start_m + z.end_m), 0.0, 1e5);
        z.beta_per_m = s.number("beta_per_m", true, 0, 0.0, 20.0);
        z.airlight = s.number("airlight", false, 0.8, 0.0, 1.0);
        z.lidar_beta_factor = s.number("lidar_beta_factor", false, 0.6, 0.0, 2.0);
        s.finish();
        if (!(z.end_m > z.start_m)) {
          detail::fail(source, s.key_path("end_m"), std::to_string(z.end_m), "must exceed start_m");
        }
        if (z.peak_m < z.start_m || z.peak_m > z.end_m) {
          detail::fail(source, s.key_path("peak_m"), std::to_string(z.peak_m),
                       "must lie within [start_m, end_m]");
        }
        sc.smoke.push_back(z);
      }
    }
  }
  {
    const YAML::Node zones = top.raw("slip", false);
    if (zones.IsDefined() && !zones.IsNull()) {
      if (!zones.IsSequence())
        detail::fail(source, "slip", detail::node_text(zones), "must be a list");
      for (std::size_t i = 0; i < zones.size(); ++i) {
        detail::Section s(zones[i], "slip[" + std::to_string(i) + "]", source);
        SlipZone z;
        z.start_m = s.number("start_m", true, 0, 0.0, 1e5);
        z.end_m = s.number("end_m", true, 0, 0.0, 1e5);
        z.slip_ratio = s.number("slip_ratio", false, 0.2, -0.9, 5.0);
        z.lateral_mps = s.number("lateral_mps", false, 0.05, 0.0, 2.0);
        s.finish();
        if (!(z.end_m > z.start_m)) {
          detail::fail(source, s.key_path("end_m"), std::to_string(z.end_m), "must exceed start_m");
        }
        sc.slip.push_back(z);
      }
    }
  }
  {
    detail::Section s = top.child("trajectory", true);
    auto& tr = sc.trajectory;
    tr.speed_mps = s.number("speed_mps", true, 0, 0.0, 5.0, true);
    tr.accel_time_s = s.number("accel_time_s", false, 4.0, 0.0, 60.0, true);
    tr.still_start_s = s.number("still_start_s", false, 2.0, 0.0, 600.0);
    tr.still_end_s = s.number("still_end_s", false, 1.0, 0.0, 600.0);
    tr.lateral_offset_m = s.number("lateral_offset_m", false, 0.0, -10.0, 10.0);
    tr.sensor_height_m = s.number("sensor_height_m", false, 0.6, 0.05, 10.0);
    tr.max_yaw_rate_radps = s.number("max_yaw_rate_radps", false, 0.2, 0.0, 10.0, true);
    tr.start_position_m = s.vec3("start_position_m", Eigen::Vector3d::Zero(), 1e6);
    tr.start_heading_rad = s.number("start_heading_deg", false, 0.0, -360.0, 360.0) * kDeg;
    s.finish();
  }
  Calibration& cal = sc.calibration;
  {
    detail::Section s = top.child("imu", false);
    sc.imu.rate_hz = s.number("rate_hz", false, 200.0, 1.0, 2000.0);
    // BMI088-class figures (the AVIA's built-in IMU).
    cal.imu.gyro_noise_density = s.number("gyro_noise_density_radps_rthz", false, 2.4e-4, 0.0, 1.0);
    cal.imu.acc_noise_density = s.number("acc_noise_density_mps2_rthz", false, 1.8e-3, 0.0, 10.0);
    cal.imu.gyro_bias_random_walk =
        s.number("gyro_bias_random_walk_radps2_rthz", false, 2.0e-5, 0.0, 1.0);
    cal.imu.acc_bias_random_walk =
        s.number("acc_bias_random_walk_mps3_rthz", false, 3.0e-4, 0.0, 1.0);
    sc.imu.gyro_bias0 = s.vec3("gyro_bias0_radps", Eigen::Vector3d(0.002, -0.001, 0.0015), 1.0);
    sc.imu.acc_bias0 = s.vec3("acc_bias0_mps2", Eigen::Vector3d(0.02, -0.03, 0.01), 5.0);
    cal.gravity_mps2 = s.number("gravity_mps2", false, 9.81, 9.0, 10.5);
    s.finish();
    cal.imu_rate_hz = sc.imu.rate_hz;
  }
  {
    detail::Section s = top.child("lidar", false);
    auto& l = sc.lidar;
    l.rate_hz = s.number("rate_hz", false, 10.0, 1.0, 50.0);
    l.points_per_scan = s.integer("points_per_scan", false, 10000, 10, 1000000);
    l.fov_horizontal_rad = s.number("fov_horizontal_deg", false, 70.4, 1.0, 180.0) * kDeg;
    l.fov_vertical_rad = s.number("fov_vertical_deg", false, 77.2, 1.0, 180.0) * kDeg;
    l.lines = s.integer("lines", false, 6, 1, 128);
    l.min_range_m = s.number("min_range_m", false, 0.5, 0.0, 10.0);
    l.max_range_m = s.number("max_range_m", false, 200.0, 1.0, 1000.0);
    cal.noise.lidar_range_m = s.number("range_noise_m", false, 0.02, 0.0, 1.0);
    l.false_return_prob = s.number("false_return_prob", false, 0.5, 0.0, 1.0);
    l.detect_threshold = s.number("detect_threshold", false, 2.0e-4, 0.0, 1.0);
    cal.T_I_L = detail::extrinsic(s, "T_I_L", Eigen::Vector3d(0.05, 0.0, 0.08),
                                  Eigen::Vector3d::Zero(), false);
    s.finish();
    if (l.max_range_m <= l.min_range_m) {
      detail::fail(source, "lidar.max_range_m", std::to_string(l.max_range_m),
                   "must exceed lidar.min_range_m");
    }
    cal.lidar_rate_hz = l.rate_hz;
  }
  {
    detail::Section s = top.child("radar", false);
    auto& r = sc.radar;
    r.rate_hz = s.number("rate_hz", false, 12.5, 1.0, 50.0);
    r.rays_per_scan = s.integer("rays_per_scan", false, 1500, 1, 200000);
    r.fov_azimuth_rad = s.number("fov_azimuth_deg", false, 120.0, 1.0, 180.0) * kDeg;
    r.fov_elevation_rad = s.number("fov_elevation_deg", false, 30.0, 1.0, 180.0) * kDeg;
    r.max_range_m = s.number("max_range_m", false, 80.0, 1.0, 1000.0);
    r.detect_prob = s.number("detect_prob", false, 0.15, 0.0, 1.0);
    r.false_alarms_per_scan = s.integer("false_alarms_per_scan", false, 5, 0, 10000);
    r.multipath_prob = s.number("multipath_prob", false, 0.03, 0.0, 1.0);
    cal.noise.radar_range_m = s.number("range_noise_m", false, 0.05, 0.0, 5.0);
    cal.noise.radar_azimuth_rad = s.number("azimuth_noise_deg", false, 0.5, 0.0, 20.0) * kDeg;
    cal.noise.radar_elevation_rad = s.number("elevation_noise_deg", false, 1.0, 0.0, 20.0) * kDeg;
    cal.noise.radar_doppler_mps = s.number("doppler_noise_mps", false, 0.05, 0.0, 5.0);
    cal.T_I_R = detail::extrinsic(s, "T_I_R", Eigen::Vector3d(0.15, 0.0, -0.05),
                                  Eigen::Vector3d::Zero(), false);
    s.finish();
    cal.radar_rate_hz = r.rate_hz;
  }
  {
    detail::Section s = top.child("camera", false);
    auto& c = sc.camera;
    auto& k = cal.camera;
    c.rate_hz = s.number("rate_hz", false, 10.0, 0.1, 100.0);
    k.width = s.integer("width_px", false, 320, 8, 8192);
    k.height = s.integer("height_px", false, 256, 8, 8192);
    k.fx = s.number("fx_px", false, 0.8 * k.width, 1.0, 1e5);
    k.fy = s.number("fy_px", false, 0.8 * k.width, 1.0, 1e5);
    k.cx = s.number("cx_px", false, 0.5 * k.width, 0.0, k.width);
    k.cy = s.number("cy_px", false, 0.5 * k.height, 0.0, k.height);
    k.k1 = s.number("k1", false, -0.05, -1.0, 1.0);
    k.k2 = s.number("k2", false, 0.01, -1.0, 1.0);
    k.p1 = s.number("p1", false, 0.0, -0.1, 0.1);
    k.p2 = s.number("p2", false, 0.0, -0.1, 0.1);
    c.exposure_s = s.number("exposure_ms", false, 10.0, 0.0, 1000.0, true) * 1e-3;
    c.light_range_m = s.number("light_range_m", false, 6.0, 0.1, 1000.0);
    c.gain = s.number("gain", false, 2.0, 0.0, 100.0, true);
    c.ambient = s.number("ambient", false, 0.03, 0.0, 1.0);
    cal.noise.camera_intensity = s.number("noise_dn", false, 2.0, 0.0, 50.0);
    cal.T_I_C = detail::extrinsic(s, "T_I_C", Eigen::Vector3d(0.1, 0.0, 0.02),
                                  Eigen::Vector3d::Zero(), true);
    s.finish();
    cal.camera_rate_hz = c.rate_hz;
  }
  {
    detail::Section s = top.child("wheel", false);
    auto& w = sc.wheel;
    w.rate_hz = s.number("rate_hz", false, 50.0, 1.0, 1000.0);
    w.scale = s.number("scale", false, 1.0, 0.5, 1.5);
    w.yaw_rate = s.boolean("yaw_rate", true);
    cal.noise.wheel_speed_mps = s.number("speed_noise_mps", false, 0.02, 0.0, 1.0);
    cal.noise.wheel_yaw_rate_radps = s.number("yaw_rate_noise_radps", false, 0.01, 0.0, 1.0);
    cal.p_I_W = s.vec3("p_I_W_m", Eigen::Vector3d(0.0, 0.0, -0.35), 10.0);
    cal.R_I_W =
        detail::rpy_to_matrix(s.vec3("R_I_W_rpy_deg", Eigen::Vector3d::Zero(), 360.0) * kDeg);
    s.finish();
    cal.wheel_rate_hz = w.rate_hz;
    cal.wheel_scale = 1.0;  // what a pipeline assumes; the true error stays in the scenario
  }
  top.finish();
  validate_scenario(sc);
  return sc;
}

void validate_scenario(const Scenario& sc) {
  const std::string src = sc.name.empty() ? "<scenario>" : sc.name;
  if (sc.name.empty()) detail::fail(src, "name", "", "must not be empty");
  if (sc.sections.empty()) detail::fail(src, "sections", "[]", "must not be empty");
  const double length = sc.path_length_m();
  const auto& tr = sc.trajectory;
  if (std::abs(tr.lateral_offset_m) > 0.5 * sc.width_m - 0.3) {
    detail::fail(src, "trajectory.lateral_offset_m", std::to_string(tr.lateral_offset_m),
                 "puts the robot outside the tunnel of width " + std::to_string(sc.width_m) + " m");
  }
  if (tr.sensor_height_m >= sc.wall_height_m + sc.arch_height_m) {
    detail::fail(src, "trajectory.sensor_height_m", std::to_string(tr.sensor_height_m),
                 "is above the tunnel roof");
  }
  if (tr.speed_mps * tr.accel_time_s > length) {
    detail::fail(
        src, "trajectory.accel_time_s", std::to_string(tr.accel_time_s),
        "the start and stop ramps are longer than the path (" + std::to_string(length) + " m)");
  }
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const auto& s = sc.sections[i];
    // Peak curvature of the smooth bump profile is 1.875·turn/length (see trajectory.cpp).
    const double peak_yaw_rate = 1.875 * std::abs(s.turn_rad) / s.length_m * tr.speed_mps;
    if (peak_yaw_rate > tr.max_yaw_rate_radps) {
      detail::fail(src, "sections[" + std::to_string(i) + "].turn_deg",
                   std::to_string(s.turn_rad / detail::kDeg),
                   "needs a yaw rate of " + std::to_string(peak_yaw_rate) +
                       " rad/s, above trajectory.max_yaw_rate_radps");
    }
    const double min_radius = s.length_m / (1.875 * std::abs(s.turn_rad) + 1e-12);
    if (min_radius < 0.5 * sc.width_m + 0.5) {
      detail::fail(src, "sections[" + std::to_string(i) + "].turn_deg",
                   std::to_string(s.turn_rad / detail::kDeg),
                   "bends tighter than the tunnel half-width");
    }
  }
  for (std::size_t i = 0; i < sc.smoke.size(); ++i) {
    if (sc.smoke[i].start_m > length) {
      detail::fail(src, "smoke[" + std::to_string(i) + "].start_m",
                   std::to_string(sc.smoke[i].start_m), "lies beyond the path end");
    }
  }
  const auto& cam = sc.calibration.camera;
  if (cam.cx >= cam.width || cam.cy >= cam.height) {
    detail::fail(src, "camera.cx_px", std::to_string(cam.cx), "principal point outside the image");
  }
}

Scenario load_scenario_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("scenario file '" + path + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario_yaml(ss.str(), path);
}

Scenario resolve_scenario(const std::string& name_or_path) {
  for (const auto& n : builtin_scenario_names()) {
    if (n == name_or_path) return parse_scenario_yaml(builtin_scenario_yaml(n), "builtin:" + n);
  }
  return load_scenario_file(name_or_path);
}

}  // namespace fire_livwo
