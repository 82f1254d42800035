// calibration.yaml (see calibration_io.hpp). Written by hand (exact numbers, fixed key order),
// read with the strict YAML reader (strict_yaml.hpp); every key is checked.
#include <fire_livwo/io/calibration_io.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "strict_yaml.hpp"
#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;

constexpr int kMaxPixels = 1000000000;  // image size bound [px]

using io_detail::above;
using io_detail::at_least;
using io_detail::yaml_text;
using io_detail::YamlMap;

/// A 3×3 rotation matrix (orthonormal, det +1 within 1e-6). @throws std::invalid_argument.
void check_rotation(YamlMap& m, const std::string& key, const Eigen::Matrix3d& R) {
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (err > 1e-6 || R.determinant() < 0.0) {
    m.fail(m.key_path(key), yaml_text(m.optional(key)),
           "the rotation part is not a rotation matrix (|RᵀR − I| = " + format_double(err) + ")");
  }
}

/// A rotation written as 3 rows of 3.
Eigen::Matrix3d rotation(YamlMap& m, const std::string& key) {
  const Eigen::Matrix3d R = m.matrix(key, 3, 3);
  check_rotation(m, key, R);
  return R;
}

/// A rigid transform written as 4 rows of 4 (last row [0, 0, 0, 1]).
Eigen::Isometry3d transform(YamlMap& m, const std::string& key) {
  const Eigen::MatrixXd M = m.matrix(key, 4, 4);
  if (M(3, 0) != 0.0 || M(3, 1) != 0.0 || M(3, 2) != 0.0 || M(3, 3) != 1.0) {
    m.fail(m.key_path(key), yaml_text(m.optional(key)), "the last row must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  check_rotation(m, key, R);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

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
  YamlMap top(root, "", path);
  Calibration c;
  c.gravity_mps2 = top.number("gravity_mps2", above(0.0));
  {
    YamlMap m = top.child("imu");
    c.imu_rate_hz = m.number("rate_hz", above(0.0));
    c.imu.gyro_noise_density = m.number("gyro_noise_density_radps_rthz", at_least(0.0));
    c.imu.acc_noise_density = m.number("acc_noise_density_mps2_rthz", at_least(0.0));
    c.imu.gyro_bias_random_walk = m.number("gyro_bias_random_walk_radps2_rthz", at_least(0.0));
    c.imu.acc_bias_random_walk = m.number("acc_bias_random_walk_mps3_rthz", at_least(0.0));
    m.finish();
  }
  {
    YamlMap m = top.child("lidar");
    c.lidar_rate_hz = m.number("rate_hz", above(0.0));
    c.noise.lidar_range_m = m.number("range_noise_m", at_least(0.0));
    c.noise.lidar_bearing_rad = m.number("bearing_noise_rad", at_least(0.0));
    c.T_I_L = transform(m, "T_I_L");
    m.finish();
  }
  {
    YamlMap m = top.child("radar");
    c.radar_rate_hz = m.number("rate_hz", above(0.0));
    c.noise.radar_range_m = m.number("range_noise_m", at_least(0.0));
    c.noise.radar_azimuth_rad = m.number("azimuth_noise_rad", at_least(0.0));
    c.noise.radar_elevation_rad = m.number("elevation_noise_rad", at_least(0.0));
    c.noise.radar_doppler_mps = m.number("doppler_noise_mps", at_least(0.0));
    c.doppler_sign = m.choice<DopplerSign>(
        "doppler_sign", {{"range_rate", DopplerSign::kRangeRate},
                         {"negative_range_rate", DopplerSign::kNegativeRangeRate}});
    c.T_I_R = transform(m, "T_I_R");
    m.finish();
  }
  {
    YamlMap m = top.child("camera");
    c.camera_rate_hz = m.number("rate_hz", above(0.0));
    auto& k = c.camera;
    k.width = m.integer("width_px", 0, kMaxPixels);  // 0 × 0: the rig has no camera
    k.height = m.integer("height_px", 0, kMaxPixels);
    const bool has_camera = k.width > 0 || k.height > 0;
    k.fx = m.number("fx_px", has_camera ? above(0.0) : at_least(0.0));
    k.fy = m.number("fy_px", has_camera ? above(0.0) : at_least(0.0));
    k.cx = m.number("cx_px", at_least(0.0));
    k.cy = m.number("cy_px", at_least(0.0));
    k.k1 = m.number("k1");
    k.k2 = m.number("k2");
    k.p1 = m.number("p1");
    k.p2 = m.number("p2");
    c.noise.camera_intensity = m.number("noise_dn", at_least(0.0));
    c.T_I_C = transform(m, "T_I_C");
    m.finish();
  }
  {
    YamlMap m = top.child("wheel");
    c.wheel_rate_hz = m.number("rate_hz", above(0.0));
    c.wheel_scale = m.number("scale", above(0.0));
    c.noise.wheel_speed_mps = m.number("speed_noise_mps", at_least(0.0));
    c.noise.wheel_yaw_rate_radps = m.number("yaw_rate_noise_radps", at_least(0.0));
    c.R_I_W = rotation(m, "R_I_W");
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
