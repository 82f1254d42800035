// calibration.yaml (see calibration_io.hpp). Written by hand (exact numbers, fixed key order),
// read with yaml-cpp; every key is checked.
#include <fire_livwo/io/calibration_io.hpp>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;

std::string node_text(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "<missing>";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

/// A YAML map with its key path; every key must be read once, unknown keys are errors.
class Map {
 public:
  Map(YAML::Node node, std::string path, std::string file)
      : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {
    if (!node_.IsMap()) fail(path_.empty() ? "<root>" : path_, node_text(node_), "expected a map");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& value,
                         const std::string& why) const {
    throw std::invalid_argument(file_ + ": key '" + key + "' = '" + value + "': " + why);
  }
  [[nodiscard]] std::string key_path(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  YAML::Node get(const std::string& key) {
    known_.insert(key);
    YAML::Node n = node_[key];
    if (!n.IsDefined() || n.IsNull()) fail(key_path(key), "<missing>", "required key is missing");
    return n;
  }
  double scalar_of(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (!n.IsScalar() || !io_detail::parse_double(n.Scalar(), v) || !std::isfinite(v)) {
      fail(key, node_text(n), "must be a finite number");
    }
    return v;
  }
  double number(const std::string& key, double lo, bool open_lo = false) {
    const YAML::Node n = get(key);
    const double v = scalar_of(n, key_path(key));
    if (open_lo ? !(v > lo) : !(v >= lo)) {
      fail(key_path(key), node_text(n),
           std::string("must be ") + (open_lo ? "> " : ">= ") + format_double(lo));
    }
    return v;
  }
  int integer(const std::string& key, int lo) {
    const YAML::Node n = get(key);
    const double v = scalar_of(n, key_path(key));
    if (std::floor(v) != v || v < lo || v > 1e9) {
      fail(key_path(key), node_text(n), "must be an integer >= " + std::to_string(lo));
    }
    return static_cast<int>(v);
  }
  std::string text(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsScalar()) fail(key_path(key), node_text(n), "must be a string");
    return n.Scalar();
  }
  /// rows × cols matrix as a list of rows.
  Eigen::MatrixXd matrix(const std::string& key, int rows, int cols) {
    const YAML::Node n = get(key);
    const std::string what = "must be a list of " + std::to_string(rows) + " rows of " +
                             std::to_string(cols) + " numbers";
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(rows)) {
      fail(key_path(key), node_text(n), what);
    }
    Eigen::MatrixXd M(rows, cols);
    for (int r = 0; r < rows; ++r) {
      const YAML::Node row = n[static_cast<std::size_t>(r)];
      if (!row.IsSequence() || row.size() != static_cast<std::size_t>(cols)) {
        fail(key_path(key), node_text(n), what);
      }
      for (int c = 0; c < cols; ++c) {
        M(r, c) = scalar_of(row[static_cast<std::size_t>(c)], key_path(key));
      }
    }
    return M;
  }
  Eigen::Vector3d vec3(const std::string& key) {
    const YAML::Node n = get(key);
    if (!n.IsSequence() || n.size() != 3)
      fail(key_path(key), node_text(n), "must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = scalar_of(n[static_cast<std::size_t>(i)], key_path(key));
    return v;
  }
  Eigen::Matrix3d rotation(const std::string& key) {
    const Eigen::Matrix3d R = matrix(key, 3, 3);
    check_rotation(R, key);
    return R;
  }
  Eigen::Isometry3d transform(const std::string& key) {
    const Eigen::MatrixXd M = matrix(key, 4, 4);
    if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0) {
      fail(key_path(key), node_text(node_[key]), "the last row must be [0, 0, 0, 1]");
    }
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    check_rotation(R, key);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R;
    T.translation() = M.topRightCorner<3, 1>();
    return T;
  }
  Map child(const std::string& key) { return Map(get(key), key_path(key), file_); }
  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!known_.count(key)) fail(key_path(key), node_text(kv.second), "unknown key");
    }
  }

 private:
  void check_rotation(const Eigen::Matrix3d& R, const std::string& key) const {
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
    if (err > 1e-6 || R.determinant() < 0.0) {
      fail(key_path(key), node_text(node_[key]),
           "the rotation part is not a rotation matrix (|RᵀR − I| = " + format_double(err) + ")");
    }
  }

  YAML::Node node_;
  std::string path_;
  std::string file_;
  std::set<std::string> known_;
};

std::string row_list(const Eigen::MatrixXd& M, const std::string& indent) {
  std::string s;
  for (int r = 0; r < M.rows(); ++r) {
    s += "\n" + indent + "- [";
    for (int c = 0; c < M.cols(); ++c) {
      if (c) s += ", ";
      s += format_double(M(r, c));
    }
    s += "]";
  }
  return s;
}

std::string transform_text(const Eigen::Isometry3d& T) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = T.linear();
  M.topRightCorner<3, 1>() = T.translation();
  return row_list(M, "    ");
}

}  // namespace

Calibration load_calibration(const std::string& path) {
  std::ifstream in = io_detail::open_in(path, "calibration file");
  std::stringstream ss;
  ss << in.rdbuf();
  YAML::Node root;
  try {
    root = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("calibration file '" + path + "' is not valid YAML: " + e.what());
  }
  Map top(root, "", path);
  Calibration c;
  c.gravity_mps2 = top.number("gravity_mps2", 0.0, true);
  {
    Map m = top.child("imu");
    c.imu_rate_hz = m.number("rate_hz", 0.0, true);
    c.imu.gyro_noise_density = m.number("gyro_noise_density_radps_rthz", 0.0);
    c.imu.acc_noise_density = m.number("acc_noise_density_mps2_rthz", 0.0);
    c.imu.gyro_bias_random_walk = m.number("gyro_bias_random_walk_radps2_rthz", 0.0);
    c.imu.acc_bias_random_walk = m.number("acc_bias_random_walk_mps3_rthz", 0.0);
    m.finish();
  }
  {
    Map m = top.child("lidar");
    c.lidar_rate_hz = m.number("rate_hz", 0.0, true);
    c.noise.lidar_range_m = m.number("range_noise_m", 0.0);
    c.noise.lidar_bearing_rad = m.number("bearing_noise_rad", 0.0);
    c.T_I_L = m.transform("T_I_L");
    m.finish();
  }
  {
    Map m = top.child("radar");
    c.radar_rate_hz = m.number("rate_hz", 0.0, true);
    c.noise.radar_range_m = m.number("range_noise_m", 0.0);
    c.noise.radar_azimuth_rad = m.number("azimuth_noise_rad", 0.0);
    c.noise.radar_elevation_rad = m.number("elevation_noise_rad", 0.0);
    c.noise.radar_doppler_mps = m.number("doppler_noise_mps", 0.0);
    const std::string sign = m.text("doppler_sign");
    if (sign == "range_rate") {
      c.doppler_sign = DopplerSign::kRangeRate;
    } else if (sign == "negative_range_rate") {
      c.doppler_sign = DopplerSign::kNegativeRangeRate;
    } else {
      m.fail("radar.doppler_sign", sign, "must be range_rate or negative_range_rate");
    }
    c.T_I_R = m.transform("T_I_R");
    m.finish();
  }
  {
    Map m = top.child("camera");
    c.camera_rate_hz = m.number("rate_hz", 0.0, true);
    auto& k = c.camera;
    k.width = m.integer("width_px", 0);  // 0 × 0: the rig has no camera
    k.height = m.integer("height_px", 0);
    const bool has_camera = k.width > 0 || k.height > 0;
    k.fx = m.number("fx_px", 0.0, has_camera);
    k.fy = m.number("fy_px", 0.0, has_camera);
    k.cx = m.number("cx_px", 0.0);
    k.cy = m.number("cy_px", 0.0);
    k.k1 = m.scalar_of(m.get("k1"), "camera.k1");
    k.k2 = m.scalar_of(m.get("k2"), "camera.k2");
    k.p1 = m.scalar_of(m.get("p1"), "camera.p1");
    k.p2 = m.scalar_of(m.get("p2"), "camera.p2");
    c.noise.camera_intensity = m.number("noise_dn", 0.0);
    c.T_I_C = m.transform("T_I_C");
    m.finish();
  }
  {
    Map m = top.child("wheel");
    c.wheel_rate_hz = m.number("rate_hz", 0.0, true);
    c.wheel_scale = m.number("scale", 0.0, true);
    c.noise.wheel_speed_mps = m.number("speed_noise_mps", 0.0);
    c.noise.wheel_yaw_rate_radps = m.number("yaw_rate_noise_radps", 0.0);
    c.R_I_W = m.rotation("R_I_W");
    c.p_I_W = m.vec3("p_I_W_m");
    m.finish();
  }
  top.finish();
  return c;
}

void save_calibration(const std::string& path, const Calibration& c) {
  const auto f = [](double v) { return format_double(v); };
  std::ofstream out = io_detail::open_out(path, "calibration file");
  out << "# fire_livwo calibration (docs/file_formats.md). Frames: I = IMU/body, L = LiDAR,\n"
         "# R = radar, C = camera (optical: z forward, x right, y down), W = wheel odometry.\n"
         "# T_A_B maps coordinates in B into A: p_A = T_A_B * p_B (4x4, rows).\n";
  out << "gravity_mps2: " << f(c.gravity_mps2) << "\n";
  out << "imu:\n"
      << "  rate_hz: " << f(c.imu_rate_hz) << "\n"
      << "  gyro_noise_density_radps_rthz: " << f(c.imu.gyro_noise_density) << "\n"
      << "  acc_noise_density_mps2_rthz: " << f(c.imu.acc_noise_density) << "\n"
      << "  gyro_bias_random_walk_radps2_rthz: " << f(c.imu.gyro_bias_random_walk) << "\n"
      << "  acc_bias_random_walk_mps3_rthz: " << f(c.imu.acc_bias_random_walk) << "\n";
  out << "lidar:\n"
      << "  rate_hz: " << f(c.lidar_rate_hz) << "\n"
      << "  range_noise_m: " << f(c.noise.lidar_range_m) << "\n"
      << "  bearing_noise_rad: " << f(c.noise.lidar_bearing_rad) << "\n"
      << "  T_I_L:" << transform_text(c.T_I_L) << "\n";
  out << "radar:\n"
      << "  rate_hz: " << f(c.radar_rate_hz) << "\n"
      << "  range_noise_m: " << f(c.noise.radar_range_m) << "\n"
      << "  azimuth_noise_rad: " << f(c.noise.radar_azimuth_rad) << "\n"
      << "  elevation_noise_rad: " << f(c.noise.radar_elevation_rad) << "\n"
      << "  doppler_noise_mps: " << f(c.noise.radar_doppler_mps) << "\n"
      << "  doppler_sign: "
      << (c.doppler_sign == DopplerSign::kRangeRate ? "range_rate" : "negative_range_rate")
      << "  # range_rate: positive when the target recedes (static point: -u.v_R)\n"
      << "  T_I_R:" << transform_text(c.T_I_R) << "\n";
  const auto& k = c.camera;
  out << "camera:\n"
      << "  rate_hz: " << f(c.camera_rate_hz) << "\n"
      << "  width_px: " << k.width << "\n"
      << "  height_px: " << k.height << "\n"
      << "  fx_px: " << f(k.fx) << "\n"
      << "  fy_px: " << f(k.fy) << "\n"
      << "  cx_px: " << f(k.cx) << "\n"
      << "  cy_px: " << f(k.cy) << "\n"
      << "  k1: " << f(k.k1) << "  # plumb-bob (radial-tangential) distortion\n"
      << "  k2: " << f(k.k2) << "\n"
      << "  p1: " << f(k.p1) << "\n"
      << "  p2: " << f(k.p2) << "\n"
      << "  noise_dn: " << f(c.noise.camera_intensity) << "\n"
      << "  T_I_C:" << transform_text(c.T_I_C) << "\n";
  out << "wheel:\n"
      << "  rate_hz: " << f(c.wheel_rate_hz) << "\n"
      << "  scale: " << f(c.wheel_scale) << "  # nominal: measured = scale * true\n"
      << "  speed_noise_mps: " << f(c.noise.wheel_speed_mps) << "\n"
      << "  yaw_rate_noise_radps: " << f(c.noise.wheel_yaw_rate_radps) << "\n"
      << "  R_I_W:" << row_list(c.R_I_W, "    ") << "\n"
      << "  p_I_W_m: [" << f(c.p_I_W.x()) << ", " << f(c.p_I_W.y()) << ", " << f(c.p_I_W.z())
      << "]\n";
  io_detail::close_out(out, path);
}

}  // namespace fire_livwo
