// `fire_livwo run`'s mode selection and odometry configuration (see run_options.hpp).
#include "run_options.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fire_livwo/io/sensor_bag_config.hpp>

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

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& m : v) s += (s.empty() ? "" : ", ") + m;
  return s;
}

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
  // `full` is the system: FullOdometry under the adaptive policy (LIV nominal). With the camera in
  // a stage of its own and the visual map's pose error in its information (docs/vision.md) it is
  // on `smoke` AvgErr 0.022 m, NEES 1.2, against LIO + wheel's 0.027 m. `base`, `livw`, `livr`
  // keep their lighter odometries (no radar / wheel / camera state they would not use).
  return mode == "full" || mode == "livrw" || mode == "all";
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

bool config_is_bag_preset(const RunOptions& o) {
  if (o.config.empty()) return false;
  if (!std::ifstream(o.config)) throw CommandError("--config " + o.config + " cannot be opened", 2);
  try {
    return is_sensor_bag_config(o.config);
  } catch (const std::exception& e) {
    throw CommandError(std::string("--config: ") + e.what(), 2);
  }
}

OdometryFileConfig read_odometry_file(const RunOptions& o, const OdometryFileConfig& base,
                                      std::vector<std::string>* keys_set) {
  if (o.config.empty()) return base;
  const bool preset = config_is_bag_preset(o);
  try {
    return load_odometry_config(o.config, base, preset, keys_set);
  } catch (const std::exception& e) {
    throw CommandError(std::string("--config: ") + e.what(), 2);
  }
}

LioConfig odometry_config_for(const Calibration& cal, const RunOptions& o, const std::string& mode,
                              const std::optional<RadarConfig>& radar) {
  // 1. The code defaults; 2. what the calibration and the sensor description say.
  LioConfig c;
  c.imu_noise = cal.imu;
  c.initializer.gravity_m_s2 = cal.gravity_mps2;
  c.lidar.noise.range_sigma_m = cal.noise.lidar_range_m;
  c.lidar.noise.bearing_sigma_deg = cal.noise.lidar_bearing_rad * 180.0 / M_PI;
  c.wheel.sigma_forward_mps = cal.noise.wheel_speed_mps;
  c.wheel.sigma_yaw_rate_radps = cal.noise.wheel_yaw_rate_radps;
  c.radar.noise.range_sigma_m = cal.noise.radar_range_m;
  c.radar.noise.azimuth_sigma_deg = cal.noise.radar_azimuth_rad * 180.0 / M_PI;
  c.radar.noise.elevation_sigma_deg = cal.noise.radar_elevation_rad * 180.0 / M_PI;
  c.radar.doppler_sigma_mps = cal.noise.radar_doppler_mps;
  if (radar) {
    c.radar.filter = radar->filter;
    c.radar.ego_velocity = radar->ego_velocity;
    c.radar.use_power = !radar->fields.power.empty();
    c.radar.doppler_sigma_mps = radar->doppler_sigma_mps;
    c.radar.time_offset_s = radar->time_offset_s;
  }
  // 3. The --config file's section `odometry`.
  OdometryFileConfig base;
  base.odometry = c;
  c = read_odometry_file(o, base).odometry;
  // 4. The CLI flags that were given.
  if (std::isfinite(o.downsample_m)) c.lidar.downsample_voxel_m = o.downsample_m;
  if (o.max_points > 0) c.lidar.max_update_points = o.max_points;
  if (std::isfinite(o.min_intensity)) c.lidar.min_intensity = o.min_intensity;
  if (std::isfinite(o.min_range_m)) c.lidar.min_range_m = o.min_range_m;
  if (o.plain_update) c.lidar.degeneracy.enabled = false;
  if (o.map_error_independent) c.lidar.map_error_common = false;
  if (o.map_error_offset_only) c.lidar.map_error_rotation = false;
  if (o.map_error_uncorrelated) c.lidar.map_error_correlated = false;
  if (o.map_error_heading_inherited) c.lidar.map_error_inherit_heading = true;
  if (o.map_error_plane_fit) c.lidar.map_error_plane_fit = true;
  if (o.wheel_fixed_calibration) c.wheel.estimate_calibration = false;
  if (o.radar_points_off) {
    c.radar.insert_into_map = false;
    c.radar.min_matched_points = std::numeric_limits<int>::max();  // never constrains
  }
  // 5. The mode (--mode, or the file's policy.mode when no mode option was given: cmd_run.cpp).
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
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("odometry configuration: ") + e.what(), 2);
  }
  return c;
}

CameraChannelConfig camera_config_for(const RunOptions& o) {
  return read_odometry_file(o, OdometryFileConfig{}).camera;
}

}  // namespace fire_livwo::app
