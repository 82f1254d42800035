#pragma once
/// @file `fire_livwo run`'s options and the odometry configuration they select, shared by the
/// single-mode run and the fan-out over several modes (`--modes`).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fire_livwo/fusion/lio_config.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/sensors/calibration.hpp>

#include "run_report.hpp"

namespace fire_livwo::app {

/// The options of `fire_livwo run` (CLI flags in cmd_run.cpp).
struct RunOptions {
  std::string scenario;      ///< built-in name or YAML file
  std::string bag;           ///< bag written by `fire_livwo sim`
  std::string calib;         ///< calibration.yaml (default: beside the bag)
  std::string radar_config;  ///< a driver radar + IMU bag's front-end file (topics, fields, ...)
  std::string config;        ///< a bag preset (config/presets/*.yaml: topics, layouts, clocks)
  std::string mode = "lio";  ///< one mode ...
  std::string modes;         ///< ... or a comma-separated list run on one stream (`--modes`)
  bool all_modes = false;    ///< every available mode (`--all-modes`)
  std::string out;
  double max_time_s = std::numeric_limits<double>::infinity();  ///< stop after this data time
  bool quiet = false;
  FailureCriterion failure;
  // Odometry overrides (NaN / 0: keep the default).
  double downsample_m = std::numeric_limits<double>::quiet_NaN();
  int max_points = 0;
  double min_intensity = 0.0;
  double min_range_m = std::numeric_limits<double>::quiet_NaN();
  bool plain_update = false;                 ///< degeneracy-aware update off (the plain update)
  bool map_error_independent = false;        ///< the map's pose term as independent per-point noise
  bool map_error_offset_only = false;        ///< the common map error without its rotation
  bool map_error_uncorrelated = false;       ///< the map's position error independent of the prior
  bool map_error_heading_inherited = false;  ///< the map's heading error inherited too
  bool map_error_plane_fit = false;  ///< planes' fit error common too (lidar.map_error_plane_fit)
  bool wheel_fixed_calibration = false;  ///< wheel lever arm and scale held at the calibration
  bool radar_points_off = false;  ///< livr/rio: no radar point-to-plane rows, no radar map points
};

/// The modes `fire_livwo run` can run today, in the order of the comparison table.
const std::vector<std::string>& available_modes();

/// The modes a run asks for: `--all-modes`, the `--modes` list or the single `--mode`.
/// Throws CommandError (status 2) naming an unknown or repeated mode.
std::vector<std::string> requested_modes(const RunOptions& o);

/// True when the mode runs the full system (FullOdometry: every channel, weights from the mode
/// policy): `livrw` and `all`, with the vision module. `full` (adaptive) is LIO + wheel
/// (LiwOdometry) under the policy for now (run_options.cpp says why).
bool uses_full_system(const std::string& mode);
/// True when the mode reads the wheel encoders.
bool uses_wheel(const std::string& mode);
/// True when the mode reads the radar.
bool uses_radar(const std::string& mode);
/// True when the mode reads the camera (`base`: LIV, the paper's FIRE-Base).
bool uses_camera(const std::string& mode);

/// The odometry configuration of one mode: the calibration's noise, the options' overrides and,
/// for a driver radar bag, its front-end file. Throws CommandError naming the option.
LioConfig odometry_config_for(const Calibration& cal, const RunOptions& o, const std::string& mode,
                              const std::optional<RadarConfig>& radar);

}  // namespace fire_livwo::app
