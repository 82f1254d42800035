// `fire_livwo run`'s mode selection and odometry configuration (see run_options.hpp).
#include "run_options.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "command_registry.hpp"

namespace fire_livwo::app {

const std::vector<std::string>& available_modes() {
  // `full` first: it is the system; then the fixed modes it switches between (`base` = LIV, the
  // paper's FIRE-Base, when the vision module is built), the radar–inertial one and `all`
  // (every channel always on).
#ifdef FIRE_LIVWO_HAVE_LIV
  static const std::vector<std::string> modes{"full", "base",  "lio", "livw",
                                              "livr", "livrw", "rio", "all"};
#else
  static const std::vector<std::string> modes{"full", "lio", "livw", "livr", "rio"};
#endif
  return modes;
}

namespace {
std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& m : v) s += (s.empty() ? "" : ", ") + m;
  return s;
}
}  // namespace

std::vector<std::string> requested_modes(const RunOptions& o) {
  if (o.all_modes && !o.modes.empty()) {
    throw CommandError("give either --all-modes or --modes, not both", 2);
  }
  if (o.all_modes) return available_modes();
  if (o.modes.empty()) return {o.mode};
  std::vector<std::string> modes;
  std::stringstream list(o.modes);
  std::string m;
  while (std::getline(list, m, ',')) {
    m.erase(0, m.find_first_not_of(" \t"));
    m.erase(m.find_last_not_of(" \t") + 1);
    const auto& known = available_modes();
    if (std::find(known.begin(), known.end(), m) == known.end()) {
      throw CommandError("--modes: unknown mode '" + m + "' (available: " + joined(known) + ")", 2);
    }
    if (std::find(modes.begin(), modes.end(), m) != modes.end()) {
      throw CommandError("--modes: mode '" + m + "' given twice", 2);
    }
    modes.push_back(m);
  }
  if (modes.empty()) throw CommandError("--modes: empty list", 2);
  return modes;
}

bool uses_full_system(const std::string& mode) {
#ifdef FIRE_LIVWO_HAVE_LIV
  // `full` stays LiwOdometry under the adaptive policy until FullOdometry switches soundly: on
  // the wheel corridor clip the radar's information (prepared while the radar is off) entered
  // the detector and hid D_G, and on `smoke` the camera channel (D_V never set: O_V ≥ 0.42) made
  // it fail as LIV does (× at s = 13.6 m).
  return mode == "livrw" || mode == "all";
#else
  (void)mode;
  return false;
#endif
}
bool uses_wheel(const std::string& mode) {
  return mode == "livw" || mode == "full" || uses_full_system(mode);
}
bool uses_radar(const std::string& mode) {
  return mode == "rio" || mode == "livr" || uses_full_system(mode);
}
bool uses_camera(const std::string& mode) { return mode == "base" || uses_full_system(mode); }

LioConfig odometry_config_for(const Calibration& cal, const RunOptions& o, const std::string& mode,
                              const std::optional<RadarConfig>& radar) {
  LioConfig c;
  c.imu_noise = cal.imu;
  c.initializer.gravity_m_s2 = cal.gravity_mps2;
  c.lidar.noise.range_sigma_m = cal.noise.lidar_range_m;
  c.lidar.noise.bearing_sigma_deg = cal.noise.lidar_bearing_rad * 180.0 / M_PI;
  if (std::isfinite(o.downsample_m)) c.lidar.downsample_voxel_m = o.downsample_m;
  if (o.max_points > 0) c.lidar.max_update_points = o.max_points;
  c.lidar.min_intensity = o.min_intensity;
  if (std::isfinite(o.min_range_m)) c.lidar.min_range_m = o.min_range_m;
  c.lidar.degeneracy.enabled = !o.plain_update;
  c.lidar.map_error_common = !o.map_error_independent;
  c.lidar.map_error_rotation = !o.map_error_offset_only;
  c.lidar.map_error_correlated = !o.map_error_uncorrelated;
  c.lidar.map_error_inherit_heading = o.map_error_heading_inherited;
  c.lidar.map_error_plane_fit = o.map_error_plane_fit;
  try {
    c.policy.mode = parse_fusion_mode(mode);
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("--") + e.what(), 2);
  }
  const auto& known = available_modes();
  if (std::find(known.begin(), known.end(), mode) == known.end()) {
    throw CommandError("--mode " + mode + " is not available yet (modes: " + joined(known) +
                           "; without the vision module `full` is LiDAR + wheel, the wheel "
                           "switched on by D_G)",
                       2);
  }
  if (!o.radar_config.empty() && mode != "rio") {
    throw CommandError("--radar-config reads a radar + IMU bag: it needs --mode rio, not " + mode,
                       2);
  }
  c.wheel.sigma_forward_mps = cal.noise.wheel_speed_mps;
  c.wheel.sigma_yaw_rate_radps = cal.noise.wheel_yaw_rate_radps;
  c.wheel.estimate_calibration = !o.wheel_fixed_calibration;
  c.radar.noise.range_sigma_m = cal.noise.radar_range_m;
  c.radar.noise.azimuth_sigma_deg = cal.noise.radar_azimuth_rad * 180.0 / M_PI;
  c.radar.noise.elevation_sigma_deg = cal.noise.radar_elevation_rad * 180.0 / M_PI;
  c.radar.doppler_sigma_mps = cal.noise.radar_doppler_mps;
  if (o.radar_points_off) {
    c.radar.insert_into_map = false;
    c.radar.min_matched_points = std::numeric_limits<int>::max();  // never constrains
  }
  if (radar) {
    c.radar.filter = radar->filter;
    c.radar.ego_velocity = radar->ego_velocity;
    c.radar.use_power = !radar->fields.power.empty();
    c.radar.doppler_sigma_mps = radar->doppler_sigma_mps;
    c.radar.time_offset_s = radar->time_offset_s;
  }
  c.validate();
  return c;
}

}  // namespace fire_livwo::app
