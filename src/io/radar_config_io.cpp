// The radar front-end configuration file (radar_config_io.hpp), read with the strict YAML reader.
#include <fire_livwo/io/radar_config_io.hpp>

#include <array>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "radar_config_sections.hpp"
#include "strict_yaml.hpp"

namespace fire_livwo {
namespace io_detail {

void read_radar_front_end(YamlMap& root, RadarConfig& c) {
  YamlMap f = root.child("fields");
  // Either Cartesian x y z or spherical range azimuth elevation (radar_cloud_decoder.hpp).
  const bool spherical = f.optional("range").IsDefined();
  static const std::array<const char*, 3> kCartesian{"x", "y", "z"};
  static const std::array<const char*, 3> kSpherical{"azimuth", "elevation", "angle_unit"};
  for (const char* k : spherical ? kCartesian : kSpherical) {
    const YAML::Node n = f.optional(k);
    if (n.IsDefined()) {
      f.fail(f.key_path(k), yaml_text(n),
             spherical ? "not read with fields.range (the spherical layout: range, azimuth, "
                         "elevation)"
                       : "needs fields.range (the spherical layout: range, azimuth, elevation)");
    }
  }
  if (spherical) {
    c.fields.range = f.text("range");
    c.fields.azimuth = f.text_or("azimuth", c.fields.azimuth);
    c.fields.elevation = f.text_or("elevation", c.fields.elevation);
    if (f.optional("angle_unit").IsDefined()) {
      c.fields.angle_unit = f.choice<AngleUnit>(
          "angle_unit", {{"rad", AngleUnit::kRadian}, {"deg", AngleUnit::kDegree}});
    }
  } else {
    c.fields.x = f.text_or("x", c.fields.x);
    c.fields.y = f.text_or("y", c.fields.y);
    c.fields.z = f.text_or("z", c.fields.z);
  }
  c.fields.doppler = f.text("doppler");
  c.fields.power = f.text_or("power", c.fields.power);
  if (f.optional("doppler_sign").IsDefined()) {
    c.fields.doppler_sign = f.choice<DopplerSign>(
        "doppler_sign", {{"range_rate", DopplerSign::kRangeRate},
                         {"negative_range_rate", DopplerSign::kNegativeRangeRate}});
  }
  f.finish();

  YamlMap fl = root.child_or_empty("filter");
  RadarFilterConfig& r = c.filter;
  r.min_range_m = fl.number_or("min_range_m", r.min_range_m, at_least(0.0));
  r.max_range_m = fl.number_or("max_range_m", r.max_range_m, above(0.0));
  r.max_azimuth_deg = fl.number_or("max_azimuth_deg", r.max_azimuth_deg, Range{0.0, 180.0, true});
  r.max_elevation_deg =
      fl.number_or("max_elevation_deg", r.max_elevation_deg, Range{0.0, 90.0, true});
  r.min_power_db = fl.number_or("min_power_db", r.min_power_db);
  if (!(r.max_range_m > r.min_range_m)) {
    fl.fail(fl.key_path("max_range_m"), std::to_string(r.max_range_m),
            "must be > min_range_m (" + std::to_string(r.min_range_m) + ")");
  }
  fl.finish();

  YamlMap e = root.child_or_empty("ego_velocity");
  EgoVelocityConfig& g = c.ego_velocity;
  const Range open01{0.0, 1.0, true};
  g.inlier_threshold_mps = e.number_or("inlier_threshold_mps", g.inlier_threshold_mps, above(0.0));
  g.ransac_success_probability = e.number_or(
      "ransac_success_probability", g.ransac_success_probability, Range{0.0, 1.0 - 1e-12, true});
  g.ransac_outlier_ratio =
      e.number_or("ransac_outlier_ratio", g.ransac_outlier_ratio, Range{0.0, 0.99});
  g.max_ransac_iterations =
      e.integer_or("max_ransac_iterations", g.max_ransac_iterations, 1, 100000);
  g.min_points = e.integer_or("min_points", g.min_points, 3, 1000000);
  g.min_inliers = e.integer_or("min_inliers", g.min_inliers, 3, 1000000);
  g.max_condition_number =
      e.number_or("max_condition_number", g.max_condition_number, at_least(1.0));
  g.max_sigma_mps = e.number_or("max_sigma_mps", g.max_sigma_mps, above(0.0));
  g.min_residual_sigma_mps =
      e.number_or("min_residual_sigma_mps", g.min_residual_sigma_mps, at_least(0.0));
  g.zero_velocity_threshold_mps =
      e.number_or("zero_velocity_threshold_mps", g.zero_velocity_threshold_mps, at_least(0.0));
  g.zero_velocity_quantile =
      e.number_or("zero_velocity_quantile", g.zero_velocity_quantile, open01);
  g.zero_velocity_sigma_mps =
      e.number_or("zero_velocity_sigma_mps", g.zero_velocity_sigma_mps, above(0.0));
  g.seed = static_cast<std::uint64_t>(
      e.integer_or("seed", static_cast<int>(g.seed), 0, std::numeric_limits<int>::max()));
  e.finish();

  if (root.optional("extrinsic").IsDefined()) {
    YamlMap x = root.child("extrinsic");
    const Eigen::Matrix3d R = x.matrix("R_I_R", 3, 3);
    const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(ortho < 1e-6) || !(R.determinant() > 0.0)) {
      x.fail(
          x.key_path("R_I_R"),
          "max |RᵀR − I| = " + std::to_string(ortho) + ", det = " + std::to_string(R.determinant()),
          "must be a rotation (orthonormal to 1e-6, det +1)");
    }
    c.T_I_R.linear() = R;
    c.T_I_R.translation() = x.vec3("p_I_R_m", 100.0);
    c.has_extrinsic = true;
    x.finish();
  }
  YamlMap od = root.child_or_empty("odometry");
  c.doppler_sigma_mps = od.number_or("doppler_sigma_mps", c.doppler_sigma_mps, above(0.0));
  c.time_offset_s = od.number_or("time_offset_s", c.time_offset_s, Range{-1.0, 1.0});
  od.finish();
}

ImuNoise read_imu_noise(YamlMap& im, ImuNoise n) {
  n.gyro_noise_density = im.number_or("gyro_noise_density", n.gyro_noise_density, above(0.0));
  n.acc_noise_density = im.number_or("acc_noise_density", n.acc_noise_density, above(0.0));
  n.gyro_bias_random_walk =
      im.number_or("gyro_bias_random_walk", n.gyro_bias_random_walk, above(0.0));
  n.acc_bias_random_walk = im.number_or("acc_bias_random_walk", n.acc_bias_random_walk, above(0.0));
  im.finish();
  return n;
}

}  // namespace io_detail

namespace {

using io_detail::above;
using io_detail::at_least;
using io_detail::Range;
using io_detail::YamlMap;

RadarConfig read(const YAML::Node& root_node, const std::string& source) {
  RadarConfig c;
  YamlMap root(root_node, "", source);

  YamlMap bag = root.child("bag");
  c.bag.radar_topic = bag.text("radar_topic");
  c.bag.trigger_topic = bag.text_or("trigger_topic", c.bag.trigger_topic);
  c.bag.imu_topic = bag.text_or("imu_topic", c.bag.imu_topic);
  c.bag.trigger_max_age_s =
      bag.number_or("trigger_max_age_s", c.bag.trigger_max_age_s, at_least(0.0));
  c.bag.stamp_offset_s = bag.number_or("stamp_offset_s", c.bag.stamp_offset_s, Range{-1.0, 1.0});
  bag.finish();

  io_detail::read_radar_front_end(root, c);
  YamlMap im = root.child_or_empty("imu");
  c.imu = io_detail::read_imu_noise(im, c.imu);
  root.finish();
  return c;
}

}  // namespace

RadarConfig parse_radar_config(const std::string& yaml, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& ex) {
    throw std::runtime_error(source + ": not valid YAML: " + ex.what());
  }
  return read(root, source);
}

RadarConfig load_radar_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("radar config '" + path + "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_radar_config(ss.str(), path);
}

}  // namespace fire_livwo
