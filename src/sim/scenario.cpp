// Scenario parsing and validation with the strict YAML reader of the io module
// (src/io/strict_yaml.hpp): every key is checked, unknown keys are rejected (with a hint when
// only the unit suffix differs), values are range-checked, and every error names the key path
// and the offending value. One function per YAML block.
#include <fire_livwo/sim/scenario.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

#include "../io/strict_yaml.hpp"

namespace fire_livwo {
namespace {

using io_detail::above;
using io_detail::Range;
using io_detail::yaml_fail;
using io_detail::YamlMap;

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d rpy_to_matrix(const Eigen::Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Extrinsic block {translation_m: [..], rpy_deg: [..]}; `optical` appends the body→optical
/// rotation (camera z forward, x right, y down).
Eigen::Isometry3d extrinsic(YamlMap& parent, const std::string& key, const Eigen::Vector3d& t0,
                            const Eigen::Vector3d& rpy0_deg, bool optical) {
  YamlMap s = parent.child_or_empty(key);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = s.vec3_or("translation_m", t0, 10.0);
  Eigen::Matrix3d R = rpy_to_matrix(s.vec3_or("rpy_deg", rpy0_deg, 360.0) * kDeg);
  if (optical) {
    Eigen::Matrix3d R_body_optical;
    R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    R = R * R_body_optical;
  }
  T.linear() = R;
  s.finish();
  return T;
}

/// An optional string naming one of `options` (`fallback` when absent).
template <typename T>
T optional_choice(YamlMap& s, const std::string& key, T fallback,
                  std::initializer_list<std::pair<const char*, T>> options) {
  const std::string t = s.text_or(key, "");
  if (t.empty()) return fallback;
  std::string names;
  for (const auto& o : options) {
    if (t == o.first) return o.second;
    names += (names.empty() ? "" : ", ") + std::string(o.first);
  }
  s.fail(s.key_path(key), t, "must be one of " + names);
}

/// `start_m` < `end_m` of a zone along the path.
void check_zone(const YamlMap& s, double start_m, double end_m) {
  if (!(end_m > start_m)) {
    s.fail(s.key_path("end_m"), std::to_string(end_m), "must exceed start_m");
  }
}

/// A key that no longer exists (or changed meaning): an error naming it and what replaces it.
void reject_removed(YamlMap& s, const std::string& key, const std::string& why) {
  const YAML::Node n = s.optional(key);
  if (n && !n.IsNull()) s.fail(s.key_path(key), io_detail::yaml_text(n), why);
}

void parse_tunnel(YamlMap s, Scenario& sc) {
  sc.width_m = s.number("width_m", Range{1.0, 30.0});
  sc.wall_height_m = s.number("wall_height_m", Range{0.5, 20.0});
  sc.arch_height_m = s.number("arch_height_m", Range{0.0, 15.0});
  sc.end_extension_m = s.number_or("end_extension_m", 4.0, Range{1.0, 1000.0});
  s.finish();
}

TunnelSection parse_section(YamlMap s, std::size_t i) {
  TunnelSection ts;
  ts.name = s.text_or("name", "section" + std::to_string(i));
  ts.length_m = s.number("length_m", Range{0.0, 10000.0, true});
  ts.turn_rad = s.number_or("turn_deg", 0.0, Range{-180.0, 180.0}) * kDeg;
  ts.grade_end = s.number_or("grade_pct", 0.0, Range{-30.0, 30.0}) / 100.0;
  ts.texture = s.choice<WallTexture>("texture", {{"rich", WallTexture::kRich},
                                                 {"weak", WallTexture::kWeak},
                                                 {"repetitive", WallTexture::kRepetitive}});
  ts.roughness_m = s.number_or("roughness_m", 0.05, Range{0.0, 0.5});
  ts.pillars_per_100m = s.number_or("pillars_per_100m", 0.0, Range{0.0, 100.0});
  ts.niches_per_100m = s.number_or("niches_per_100m", 0.0, Range{0.0, 30.0});
  ts.galleries_per_100m = s.number_or("galleries_per_100m", 0.0, Range{0.0, 10.0});
  ts.roof_bolt_spacing_m = s.number_or("roof_bolt_spacing_m", 0.0, Range{0.0, 50.0});
  ts.roof_bolt_plate_thickness_m =
      s.number_or("roof_bolt_plate_thickness_m", 0.01, Range{0.001, 0.2});
  ts.pipe = s.boolean_or("pipe", false);
  ts.cable_tray = s.boolean_or("cable_tray", false);
  s.finish();
  return ts;
}

SmokeZone parse_smoke_zone(YamlMap s) {
  SmokeZone z;
  z.start_m = s.number("start_m", Range{0.0, 1e5});
  z.end_m = s.number("end_m", Range{0.0, 1e5});
  z.peak_m = s.number_or("peak_m", 0.5 * (z.start_m + z.end_m), Range{0.0, 1e5});
  z.beta_per_m = s.number("beta_per_m", Range{0.0, 20.0});
  z.airlight = s.number_or("airlight", 0.8, Range{0.0, 1.0});
  z.lidar_beta_factor = s.number_or("lidar_beta_factor", 0.6, Range{0.0, 2.0});
  s.finish();
  check_zone(s, z.start_m, z.end_m);
  if (z.peak_m < z.start_m || z.peak_m > z.end_m) {
    s.fail(s.key_path("peak_m"), std::to_string(z.peak_m), "must lie within [start_m, end_m]");
  }
  return z;
}

SensorFault parse_fault(YamlMap s) {
  SensorFault f;
  f.sensor = s.choice<FaultSensor>("sensor", {{"lidar", FaultSensor::kLidar},
                                              {"radar", FaultSensor::kRadar},
                                              {"camera", FaultSensor::kCamera},
                                              {"wheel", FaultSensor::kWheel}});
  f.kind = s.choice<FaultKind>(
      "kind", {{"dropout", FaultKind::kDropout}, {"blackout", FaultKind::kBlackout}});
  f.start_s = s.number("start_s", Range{0.0, 1e6});
  f.end_s = s.number("end_s", Range{0.0, 1e6});
  s.finish();
  if (!(f.end_s > f.start_s)) {
    s.fail(s.key_path("end_s"), std::to_string(f.end_s), "must be greater than start_s");
  }
  return f;
}

SlipZone parse_slip_zone(YamlMap s) {
  SlipZone z;
  z.start_m = s.number("start_m", Range{0.0, 1e5});
  z.end_m = s.number("end_m", Range{0.0, 1e5});
  z.slip_ratio = s.number_or("slip_ratio", 0.2, Range{-0.9, 5.0});
  z.lateral_mps = s.number_or("lateral_mps", 0.05, Range{0.0, 2.0});
  s.finish();
  check_zone(s, z.start_m, z.end_m);
  return z;
}

void parse_trajectory(YamlMap s, TrajectoryModel& tr) {
  tr.speed_mps = s.number("speed_mps", Range{0.0, 5.0, true});
  tr.accel_time_s = s.number_or("accel_time_s", 4.0, Range{0.0, 60.0, true});
  tr.still_start_s = s.number_or("still_start_s", 2.0, Range{0.0, 600.0});
  tr.still_end_s = s.number_or("still_end_s", 1.0, Range{0.0, 600.0});
  tr.lateral_offset_m = s.number_or("lateral_offset_m", 0.0, Range{-10.0, 10.0});
  tr.sensor_height_m = s.number_or("sensor_height_m", 0.6, Range{0.05, 10.0});
  tr.max_yaw_rate_radps = s.number_or("max_yaw_rate_radps", 0.2, Range{0.0, 10.0, true});
  tr.wander_offset_m = s.number_or("wander_offset_m", 0.25, Range{0.0, 5.0});
  tr.wander_wavelength_m = s.number_or("wander_wavelength_m", 5.0, Range{0.5, 1000.0});
  tr.floor_roll_rad = s.number_or("floor_roll_deg", 1.0, Range{0.0, 20.0}) * kDeg;
  tr.floor_pitch_rad = s.number_or("floor_pitch_deg", 0.5, Range{0.0, 20.0}) * kDeg;
  tr.floor_wavelength_m = s.number_or("floor_wavelength_m", 3.0, Range{0.2, 1000.0});
  tr.start_position_m = s.vec3_or("start_position_m", Eigen::Vector3d::Zero(), 1e6);
  tr.start_heading_rad = s.number_or("start_heading_deg", 0.0, Range{-360.0, 360.0}) * kDeg;
  s.finish();
}

void parse_imu(YamlMap s, Scenario& sc) {
  Calibration& cal = sc.calibration;
  sc.imu.rate_hz = s.number_or("rate_hz", 200.0, Range{1.0, 2000.0});
  // BMI088-class figures (the AVIA's built-in IMU).
  cal.imu.gyro_noise_density =
      s.number_or("gyro_noise_density_radps_rthz", 2.4e-4, Range{0.0, 1.0});
  cal.imu.acc_noise_density = s.number_or("acc_noise_density_mps2_rthz", 1.8e-3, Range{0.0, 10.0});
  cal.imu.gyro_bias_random_walk =
      s.number_or("gyro_bias_random_walk_radps2_rthz", 2.0e-5, Range{0.0, 1.0});
  cal.imu.acc_bias_random_walk =
      s.number_or("acc_bias_random_walk_mps3_rthz", 3.0e-4, Range{0.0, 1.0});
  sc.imu.gyro_bias0 = s.vec3_or("gyro_bias0_radps", Eigen::Vector3d(0.002, -0.001, 0.0015), 1.0);
  sc.imu.acc_bias0 = s.vec3_or("acc_bias0_mps2", Eigen::Vector3d(0.02, -0.03, 0.01), 5.0);
  sc.imu.gyro_scale = s.vec3_or("gyro_scale_pct", Eigen::Vector3d(0.3, -0.2, 0.25), 10.0) / 100.0;
  sc.imu.acc_scale = s.vec3_or("acc_scale_pct", Eigen::Vector3d(0.2, -0.1, 0.15), 10.0) / 100.0;
  sc.imu.misalignment_rad =
      s.vec3_or("misalignment_deg", Eigen::Vector3d(0.05, -0.04, 0.06), 5.0) * kDeg;
  sc.imu.vibration_acc_mps2 = s.number_or("vibration_acc_mps2", 0.2, Range{0.0, 50.0});
  sc.imu.vibration_gyro_radps = s.number_or("vibration_gyro_radps", 0.01, Range{0.0, 5.0});
  sc.imu.vibration_hz = s.number_or("vibration_hz", 25.0, Range{0.1, 1000.0});
  cal.gravity_mps2 = s.number_or("gravity_mps2", 9.81, Range{9.0, 10.5});
  s.finish();
  if (sc.imu.vibration_hz >= 0.5 * sc.imu.rate_hz) {
    s.fail(s.key_path("vibration_hz"), std::to_string(sc.imu.vibration_hz),
           "must be below half of imu.rate_hz");
  }
  cal.imu_rate_hz = sc.imu.rate_hz;
}

void parse_lidar(YamlMap s, Scenario& sc) {
  Calibration& cal = sc.calibration;
  auto& l = sc.lidar;
  l.rate_hz = s.number_or("rate_hz", 10.0, Range{1.0, 50.0});
  l.points_per_scan = s.integer_or("points_per_scan", 10000, 10, 1000000);
  l.fov_horizontal_rad = s.number_or("fov_horizontal_deg", 70.4, Range{1.0, 180.0}) * kDeg;
  l.fov_vertical_rad = s.number_or("fov_vertical_deg", 77.2, Range{1.0, 180.0}) * kDeg;
  l.lines = s.integer_or("lines", 6, 1, 128);
  l.min_range_m = s.number_or("min_range_m", 1.0, Range{0.0, 10.0});
  l.max_range_m = s.number_or("max_range_m", 200.0, Range{1.0, 1000.0});
  cal.noise.lidar_range_m = s.number_or("range_noise_m", 0.02, Range{0.0, 1.0});
  l.bearing_noise_rad = s.number_or("bearing_noise_deg", 0.05, Range{0.0, 5.0}) * kDeg;
  cal.noise.lidar_bearing_rad = l.bearing_noise_rad;
  reject_removed(s, "false_return_prob",
                 "was renamed lidar.smoke_echo_report_prob with another meaning (issue 8): the "
                 "probability that a detected smoke echo is reported (default 1); smoke echoes "
                 "now follow from the link budget");
  l.smoke_echo_report_prob = s.number_or("smoke_echo_report_prob", 1.0, Range{0.0, 1.0});
  l.ideal_residual_floor_m2 = s.number_or("ideal_residual_floor_m2", 1.0e-3, Range{0.0, 1.0});
  l.detect_threshold = s.number_or("detect_threshold", 0.1 / (190.0 * 190.0), Range{0.0, 1.0});
  l.return_mode = optional_choice<LidarReturnMode>(s, "return_mode", LidarReturnMode::kFirst,
                                                   {{"first", LidarReturnMode::kFirst},
                                                    {"strongest", LidarReturnMode::kStrongest},
                                                    {"dual", LidarReturnMode::kDual}});
  l.pulse_width_ns = s.number_or("pulse_width_ns", 4.0, Range{0.1, 100.0});
  l.full_overlap_m = s.number_or("full_overlap_m", 3.0, Range{0.0, 100.0});
  l.smoke_lidar_ratio_sr = s.number_or("smoke_lidar_ratio_sr", 1.0e4, Range{1.0, 1e6});
  l.smoke_fluctuation_shape = s.number_or("smoke_fluctuation_shape", 4.0, Range{0.1, 1000.0});
  cal.T_I_L =
      extrinsic(s, "T_I_L", Eigen::Vector3d(0.05, 0.0, 0.08), Eigen::Vector3d::Zero(), false);
  s.finish();
  if (l.full_overlap_m < l.min_range_m) {
    s.fail(s.key_path("full_overlap_m"), std::to_string(l.full_overlap_m),
           "must be at least lidar.min_range_m");
  }
  if (l.max_range_m <= l.min_range_m) {
    s.fail(s.key_path("max_range_m"), std::to_string(l.max_range_m),
           "must exceed lidar.min_range_m");
  }
  cal.lidar_rate_hz = l.rate_hz;
}

void parse_radar(YamlMap s, Scenario& sc) {
  Calibration& cal = sc.calibration;
  auto& r = sc.radar;
  reject_removed(s, "rays_per_scan",
                 "was removed (issue 8): detections come from persistent scatterers, see "
                 "radar.scatterers_per_m2 and radar.metal_scatterers_per_m2");
  reject_removed(s, "detect_prob",
                 "was removed (issue 8): detection follows the radar equation, see "
                 "radar.snr_1m2_at_1m_db and radar.snr_threshold_db");
  reject_removed(s, "multipath_prob",
                 "was removed (issue 8): ghosts follow from the mirror geometry, see "
                 "radar.multipath_loss_smooth_db and radar.multipath_loss_rough_db");
  r.rate_hz = s.number_or("rate_hz", 12.5, Range{1.0, 50.0});
  r.fov_azimuth_rad = s.number_or("fov_azimuth_deg", 120.0, Range{1.0, 180.0}) * kDeg;
  r.fov_elevation_rad = s.number_or("fov_elevation_deg", 40.0, Range{1.0, 180.0}) * kDeg;
  r.max_range_m = s.number_or("max_range_m", 120.0, Range{1.0, 1000.0});
  r.snr_1m2_at_1m_db = s.number_or("snr_1m2_at_1m_db", 105.0, Range{0.0, 300.0});
  r.snr_threshold_db = s.number_or("snr_threshold_db", 12.0, Range{-20.0, 100.0});
  r.scatterers_per_m2 = s.number_or("scatterers_per_m2", 1.0, Range{0.0, 1000.0});
  r.metal_scatterers_per_m2 = s.number_or("metal_scatterers_per_m2", 5.0, Range{0.0, 1000.0});
  r.rcs_spread_db = s.number_or("rcs_spread_db", 5.0, Range{0.0, 30.0});
  r.fluctuation_length_m = s.number_or("fluctuation_length_m", 0.3, Range{1e-3, 1e3, true});
  r.multipath_loss_smooth_db = s.number_or("multipath_loss_smooth_db", 14.0, Range{0.0, 200.0});
  r.multipath_loss_rough_db = s.number_or("multipath_loss_rough_db", 12.0, Range{0.0, 200.0});
  r.bistatic_loss_db = s.number_or("bistatic_loss_db", 15.0, Range{0.0, 200.0});
  r.dynamic_range_db = s.number_or("dynamic_range_db", 20.0, Range{0.0, 200.0});
  r.false_alarms_per_scan = s.integer_or("false_alarms_per_scan", 5, 0, 10000);
  r.range_step_m = s.number_or("range_step_m", 0.1, Range{0.0, 10.0});
  r.doppler_step_mps = s.number_or("doppler_step_mps", 0.05, Range{0.0, 10.0});
  r.angle_step_rad = s.number_or("angle_step_deg", 0.125, Range{0.0, 10.0}) * kDeg;
  r.doppler_scale_error = s.number_or("doppler_scale_error_pct", 0.3, Range{-20.0, 20.0}) / 100.0;
  cal.noise.radar_range_m = s.number_or("range_noise_m", 0.05, Range{0.0, 5.0});
  cal.noise.radar_azimuth_rad = s.number_or("azimuth_noise_deg", 0.5, Range{0.0, 20.0}) * kDeg;
  cal.noise.radar_elevation_rad = s.number_or("elevation_noise_deg", 1.0, Range{0.0, 20.0}) * kDeg;
  cal.noise.radar_doppler_mps = s.number_or("doppler_noise_mps", 0.05, Range{0.0, 5.0});
  cal.T_I_R =
      extrinsic(s, "T_I_R", Eigen::Vector3d(0.15, 0.0, -0.05), Eigen::Vector3d::Zero(), false);
  s.finish();
  cal.radar_rate_hz = r.rate_hz;
}

void parse_camera(YamlMap s, Scenario& sc) {
  Calibration& cal = sc.calibration;
  auto& c = sc.camera;
  auto& k = cal.camera;
  c.rate_hz = s.number_or("rate_hz", 10.0, Range{0.1, 100.0});
  k.width = s.integer_or("width_px", 320, 8, 8192);
  k.height = s.integer_or("height_px", 256, 8, 8192);
  k.fx = s.number_or("fx_px", 0.8 * k.width, Range{1.0, 1e5});
  k.fy = s.number_or("fy_px", 0.8 * k.width, Range{1.0, 1e5});
  k.cx = s.number_or("cx_px", 0.5 * k.width, Range{0.0, static_cast<double>(k.width)});
  k.cy = s.number_or("cy_px", 0.5 * k.height, Range{0.0, static_cast<double>(k.height)});
  k.k1 = s.number_or("k1", -0.05, Range{-1.0, 1.0});
  k.k2 = s.number_or("k2", 0.01, Range{-1.0, 1.0});
  k.p1 = s.number_or("p1", 0.0, Range{-0.1, 0.1});
  k.p2 = s.number_or("p2", 0.0, Range{-0.1, 0.1});
  c.exposure_s = s.number_or("exposure_ms", 10.0, Range{0.0, 1000.0, true}) * 1e-3;
  c.auto_exposure = s.boolean_or("auto_exposure", true);
  c.ae_target_dn = s.number_or("ae_target_dn", 100.0, Range{1.0, 254.0});
  c.exposure_min_s = s.number_or("exposure_min_ms", 0.05, Range{0.0, 1000.0, true}) * 1e-3;
  c.exposure_max_s = s.number_or("exposure_max_ms", 50.0, Range{0.0, 1000.0, true}) * 1e-3;
  c.ae_rate = s.number_or("ae_rate", 0.5, Range{0.0, 1.0, true});
  c.light_range_m = s.number_or("light_range_m", 2.0, Range{0.1, 1000.0});
  c.gain = s.number_or("gain", 6.0, Range{0.0, 100.0, true});
  c.ambient = s.number_or("ambient", 0.03, Range{0.0, 1.0});
  c.lamp_power = s.number_or("lamp_power", 1.0, Range{0.0, 1000.0});
  c.lamp_spacing_m = s.number_or("lamp_spacing_m", 0.4, Range{0.0, 10.0});
  c.lamp_half_angle_rad = s.number_or("lamp_half_angle_deg", 30.0, Range{1.0, 89.0}) * kDeg;
  c.smoke_phase_g = s.number_or("smoke_phase_g", 0.7, Range{-0.95, 0.95});
  c.forward_scatter_fraction = s.number_or("forward_scatter_fraction", 0.5, Range{0.0, 1.0});
  c.forward_blur_rad = s.number_or("forward_blur_mrad", 20.0, Range{0.0, 1000.0}) * 1e-3;
  c.glint_strength = s.number_or("glint_strength", 3.0, Range{0.0, 100.0});
  cal.noise.camera_intensity = s.number_or("noise_dn", 2.0, Range{0.0, 50.0});
  cal.T_I_C = extrinsic(s, "T_I_C", Eigen::Vector3d(0.1, 0.0, 0.02), Eigen::Vector3d::Zero(), true);
  s.finish();
  if (c.exposure_max_s < c.exposure_min_s) {
    s.fail(s.key_path("exposure_max_ms"), std::to_string(c.exposure_max_s * 1e3),
           "must be at least camera.exposure_min_ms");
  }
  cal.camera_rate_hz = c.rate_hz;
}

void parse_wheel(YamlMap s, Scenario& sc) {
  Calibration& cal = sc.calibration;
  auto& w = sc.wheel;
  w.rate_hz = s.number_or("rate_hz", 50.0, Range{1.0, 1000.0});
  w.scale = s.number_or("scale", 1.0, Range{0.5, 1.5});
  w.yaw_rate = s.boolean_or("yaw_rate", true);
  w.track_m = s.number_or("track_m", 0.555, Range{0.05, 10.0});
  w.driver_track_multiplier = s.number_or("driver_track_multiplier", 1.5, Range{0.5, 5.0});
  w.effective_track_multiplier = s.number_or("effective_track_multiplier", 1.7, Range{0.5, 5.0});
  w.effective_track_variation_pct =
      s.number_or("effective_track_variation_pct", 15.0, Range{0.0, 50.0});
  w.latency_s = s.number_or("latency_ms", 20.0, Range{0.0, 1000.0}) * 1e-3;
  w.stamp_jitter_s = s.number_or("stamp_jitter_ms", 2.0, Range{0.0, 100.0}) * 1e-3;
  w.slip_bursts_per_100m = s.number_or("slip_bursts_per_100m", 2.0, Range{0.0, 100.0});
  w.slip_burst_length_m = s.number_or("slip_burst_length_m", 1.0, Range{0.0, 100.0});
  w.slip_burst_ratio = s.number_or("slip_burst_ratio", 0.3, Range{-0.9, 5.0});
  cal.noise.wheel_speed_mps = s.number_or("speed_noise_mps", 0.02, Range{0.0, 1.0});
  cal.noise.wheel_yaw_rate_radps = s.number_or("yaw_rate_noise_radps", 0.01, Range{0.0, 1.0});
  cal.p_I_W = s.vec3_or("p_I_W_m", Eigen::Vector3d(0.0, 0.0, -0.35), 10.0);
  cal.R_I_W = rpy_to_matrix(s.vec3_or("R_I_W_rpy_deg", Eigen::Vector3d::Zero(), 360.0) * kDeg);
  s.finish();
  cal.wheel_rate_hz = w.rate_hz;
  cal.wheel_scale = 1.0;  // what a pipeline assumes; the true error stays in the scenario
}

}  // namespace

Scenario parse_scenario_yaml(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::invalid_argument(source + ": the scenario must be a YAML map");
  YamlMap top(root, "", source);
  Scenario sc;
  sc.yaml = yaml_text;
  sc.name = top.text("name");
  sc.seed = top.unsigned_integer("seed");
  sc.control_points = top.integer_or("control_points", 20, 2, 1000);
  sc.noiseless = top.boolean_or("noiseless", false);
  parse_tunnel(top.child("tunnel"), sc);
  for (YamlMap& s : top.maps("sections", true))
    sc.sections.push_back(parse_section(s, sc.sections.size()));
  for (YamlMap& s : top.maps("smoke", false)) sc.smoke.push_back(parse_smoke_zone(s));
  for (YamlMap& s : top.maps("slip", false)) sc.slip.push_back(parse_slip_zone(s));
  for (YamlMap& s : top.maps("faults", false)) sc.faults.push_back(parse_fault(s));
  parse_trajectory(top.child("trajectory"), sc.trajectory);
  parse_imu(top.child_or_empty("imu"), sc);
  parse_lidar(top.child_or_empty("lidar"), sc);
  parse_radar(top.child_or_empty("radar"), sc);
  parse_camera(top.child_or_empty("camera"), sc);
  parse_wheel(top.child_or_empty("wheel"), sc);
  top.finish();
  validate_scenario(sc);
  return sc;
}

void validate_scenario(const Scenario& sc) {
  const std::string src = sc.name.empty() ? "<scenario>" : sc.name;
  if (sc.name.empty()) yaml_fail(src, "name", "", "must not be empty");
  if (sc.sections.empty()) yaml_fail(src, "sections", "[]", "must not be empty");
  const double length = sc.path_length_m();
  const auto& tr = sc.trajectory;
  if (std::abs(tr.lateral_offset_m) > 0.5 * sc.width_m - 0.3) {
    yaml_fail(src, "trajectory.lateral_offset_m", std::to_string(tr.lateral_offset_m),
              "puts the robot outside the tunnel of width " + std::to_string(sc.width_m) + " m");
  }
  if (std::abs(tr.lateral_offset_m) + tr.wander_offset_m > 0.5 * sc.width_m - 0.3) {
    yaml_fail(src, "trajectory.wander_offset_m", std::to_string(tr.wander_offset_m),
              "with lateral_offset_m puts the robot within 0.3 m of the walls (width " +
                  std::to_string(sc.width_m) + " m)");
  }
  if (tr.sensor_height_m >= sc.wall_height_m + sc.arch_height_m) {
    yaml_fail(src, "trajectory.sensor_height_m", std::to_string(tr.sensor_height_m),
              "is above the tunnel roof");
  }
  if (tr.speed_mps * tr.accel_time_s > length) {
    yaml_fail(
        src, "trajectory.accel_time_s", std::to_string(tr.accel_time_s),
        "the start and stop ramps are longer than the path (" + std::to_string(length) + " m)");
  }
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const auto& s = sc.sections[i];
    // Peak curvature of the smooth bump profile is 1.875·turn/length (see trajectory.cpp).
    const double peak_yaw_rate = 1.875 * std::abs(s.turn_rad) / s.length_m * tr.speed_mps;
    if (peak_yaw_rate > tr.max_yaw_rate_radps) {
      yaml_fail(src, "sections[" + std::to_string(i) + "].turn_deg",
                std::to_string(s.turn_rad / kDeg),
                "needs a yaw rate of " + std::to_string(peak_yaw_rate) +
                    " rad/s, above trajectory.max_yaw_rate_radps");
    }
    const double min_radius = s.length_m / (1.875 * std::abs(s.turn_rad) + 1e-12);
    if (min_radius < 0.5 * sc.width_m + 0.5) {
      yaml_fail(src, "sections[" + std::to_string(i) + "].turn_deg",
                std::to_string(s.turn_rad / kDeg), "bends tighter than the tunnel half-width");
    }
  }
  for (std::size_t i = 0; i < sc.smoke.size(); ++i) {
    if (sc.smoke[i].start_m > length) {
      yaml_fail(src, "smoke[" + std::to_string(i) + "].start_m",
                std::to_string(sc.smoke[i].start_m), "lies beyond the path end");
    }
  }
  const auto& cam = sc.calibration.camera;
  if (cam.cx >= cam.width || cam.cy >= cam.height) {
    yaml_fail(src, "camera.cx_px", std::to_string(cam.cx), "principal point outside the image");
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
