#pragma once
/// @file `fire_livwo run`'s options and the odometry configuration they select, shared by the
/// single-mode run and the fan-out over several modes (`--modes`).

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fire_livwo/fusion/camera_channel_config.hpp>
#include <fire_livwo/fusion/lio_config.hpp>
#include <fire_livwo/io/odometry_config_io.hpp>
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
  /// `--config`: a bag preset (config/presets/*.yaml: topics, layouts, clocks; a file with a
  /// `sensors` section) and / or the odometry configuration (its section `odometry`,
  /// docs/configuration.md).
  std::string config;
  std::string mode = "lio";  ///< one mode ...
  std::string modes;         ///< ... or a comma-separated list run on one stream (`--modes`)
  bool all_modes = false;    ///< every available mode (`--all-modes`)
  /// --mode, --modes or --all-modes was given (else the `--config` file's `policy.mode`, when it
  /// sets one, is the mode).
  bool mode_given = false;
  bool print_config = false;  ///< `--print-config`: print the effective configuration, run nothing
  std::string out;
  double max_time_s = std::numeric_limits<double>::infinity();  ///< stop after this data time
  bool quiet = false;
  FailureCriterion failure;
  /// Keep processing after the failure criterion fired (`--continue-after-failure`; the ROS node
  /// always does). By default a failed mode stops there: its scores end at the failure anyway, and
  /// what would follow is dead reckoning that costs the other modes CPU time.
  bool continue_after_failure = false;
  // Odometry overrides (NaN / 0 / false: not given, the file or the default stands).
  double downsample_m = std::numeric_limits<double>::quiet_NaN();
  int max_points = 0;
  double min_intensity = std::numeric_limits<double>::quiet_NaN();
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
/// The items separated by ", " (mode lists in messages).
std::string joined(const std::vector<std::string>& v);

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

/// True when the `--config` file is a bag preset (it has a `sensors` section). Throws
/// CommandError naming the file when it cannot be read or is not YAML.
bool config_is_bag_preset(const RunOptions& o);

/// The section `odometry` of the `--config` file read onto `base` (`base` itself without
/// --config); `keys_set` receives the keys the file sets. A bag preset may hold other sections, an
/// odometry file only this one. Throws CommandError naming the file, the key and the value.
OdometryFileConfig read_odometry_file(const RunOptions& o, const OdometryFileConfig& base,
                                      std::vector<std::string>* keys_set = nullptr);

/// The odometry configuration of one mode, in this order of precedence (later wins): the code
/// defaults; the calibration's noise (and, for a driver radar bag or a preset with a radar
/// front end, its filter, estimator and Doppler noise); the `--config` file's `odometry`
/// section; the explicit CLI flags (--downsample, --plain-update, ...); the mode. Throws
/// CommandError naming the option.
LioConfig odometry_config_for(const Calibration& cal, const RunOptions& o, const std::string& mode,
                              const std::optional<RadarConfig>& radar);

/// The camera channel's configuration: the defaults under the `--config` file's
/// `odometry.camera` section. Throws CommandError as read_odometry_file().
CameraChannelConfig camera_config_for(const RunOptions& o);

}  // namespace fire_livwo::app
