/// @file `fire_livwo run`: odometry on a built-in / YAML scenario simulated in-process
/// (`--scenario`) or on a bag written by `fire_livwo sim` (`--bag`). Writes DIR/trajectory.tum,
/// DIR/map.pcd, DIR/frames.csv (one row per frame: status, tracking, error and σ against ground
/// truth, NEES, O_G / D_G, degenerate direction, counts, timing) and DIR/summary.json (keys in
/// docs/lio.md); a progress bar on stderr; the figures on stdout at the end. The failure
/// criterion and the scoring up to the failure are in run_report.hpp.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/fusion/liw_odometry.hpp>
#include <fire_livwo/fusion/radar_odometry.hpp>
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/map/pcd_io.hpp>

#include "command_registry.hpp"
#include "run_report.hpp"
#include "run_source.hpp"

namespace fire_livwo::app {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;      // built-in name or YAML file
  std::string bag;           // bag written by `fire_livwo sim`
  std::string calib;         // calibration.yaml (default: beside the bag)
  std::string radar_config;  // a driver radar + IMU bag's front-end file (topics, fields, ...)
  std::string mode = "lio";
  std::string out;
  double max_time_s = std::numeric_limits<double>::infinity();  // stop after this data time
  bool quiet = false;
  FailureCriterion failure;
  // Odometry overrides (NaN / 0: keep the default).
  double downsample_m = std::numeric_limits<double>::quiet_NaN();
  int max_points = 0;
  double min_intensity = 0.0;
  double min_range_m = std::numeric_limits<double>::quiet_NaN();
  bool plain_update = false;  // degeneracy-aware update off (the plain update, for comparison)
  bool map_error_independent = false;   // the map's pose term as independent per-point noise
  bool map_error_offset_only = false;   // the common map error without its rotation
  bool map_error_uncorrelated = false;  // the map's position error independent of the prior
  bool wheel_fixed_calibration = false;
  bool radar_points_off =
      false;  // livr/rio: no radar point-to-plane rows, no radar points in the map
  bool map_error_heading_inherited = false;  // the map's heading error inherited too  // wheel
                                             // lever arm and scale held at the calibration
};

/// Progress bar on stderr, redrawn at most 4 times a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled) {}
  void update(double fraction, double t_s, std::size_t frames, double frame_ms,
              bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    constexpr int kWidth = 30;
    std::string bar(kWidth, ' ');
    if (std::isfinite(fraction)) {
      const int fill = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * kWidth);
      std::fill(bar.begin(), bar.begin() + fill, '#');
      std::fprintf(stderr, "\r[%s] %5.1f %%  t %7.1f s  frames %6zu  frame %5.2f ms ", bar.c_str(),
                   100.0 * std::clamp(fraction, 0.0, 1.0), t_s, frames, frame_ms);
    } else {
      std::fprintf(stderr, "\r t %7.1f s  frames %6zu  frame %5.2f ms ", t_s, frames, frame_ms);
    }
    std::fflush(stderr);
  }
  void done() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

LioConfig odometry_config_for(const Calibration& cal, const RunOptions& o,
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
  try {
    c.policy.mode = parse_fusion_mode(o.mode);
  } catch (const std::invalid_argument& e) {
    throw CommandError(std::string("--") + e.what(), 2);
  }
  const FusionMode m = c.policy.mode;
  if (m != FusionMode::kLio && m != FusionMode::kLivw && m != FusionMode::kAdaptive &&
      m != FusionMode::kRio && m != FusionMode::kLivr) {
    throw CommandError("--mode " + o.mode +
                           " is not available yet (modes: lio, livw, livr, rio, full = LiDAR + "
                           "wheel with the wheel switched on by D_G until the camera arrives)",
                       2);
  }
  if (!o.radar_config.empty() && m != FusionMode::kRio) {
    throw CommandError("--radar-config reads a radar + IMU bag: it needs --mode rio, not " + o.mode,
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

/// True when the mode reads the wheel encoders.
bool uses_wheel(const std::string& mode) { return mode == "livw" || mode == "full"; }
/// True when the mode reads the radar.
bool uses_radar(const std::string& mode) { return mode == "rio" || mode == "livr"; }

template <class Odo>
void run_with(Odo& odometry, const LioConfig& config, RunSource& source, const RunOptions& o) {
  const GroundTruth& gt = source.truth;
  if (gt.available()) {
    odometry.set_initial_pose(
        Pose{gt.poses.front().q_G_I.toRotationMatrix(), gt.poses.front().p_G_I});
  }

  // The radar–inertial odometry's frames are the radar scans.
  FrameAssembler assembler(1.0, o.mode == "rio" ? FrameClock::kRadar : FrameClock::kLidar);
  RunRecorder recorder(gt, o.failure);
  ProgressBar progress(!o.quiet);
  const auto t_wall = std::chrono::steady_clock::now();
  Measurement m;
  LioFrame frame;
  double data_t = 0.0;
  while (source.next(m)) {
    data_t = stamp_of(m);
    if (data_t > o.max_time_s) break;
    assembler.add(std::move(m));
    while (assembler.next(frame)) {
      recorder.record(odometry.process(frame));
      progress.update(source.progress(data_t), data_t, recorder.frames(), recorder.last_frame_ms());
    }
  }
  assembler.finish();
  while (assembler.next(frame)) recorder.record(odometry.process(frame));
  progress.update(1.0, data_t, recorder.frames(), recorder.last_frame_ms(), true);
  progress.done();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall).count();

  const FrameAssemblerStats& as = assembler.stats();
  if (as.imu_samples == 0) {
    throw CommandError(source.description + ": no IMU samples (topic " + BagTopics{}.imu +
                       "): the odometry needs the IMU");
  }
  if (as.scans == 0) {
    const bool radar_clock = assembler.clock() == FrameClock::kRadar;
    const std::string topic = !radar_clock          ? BagTopics{}.lidar
                              : source.radar_config ? source.radar_config->bag.radar_topic
                                                    : BagTopics{}.radar;
    std::string why = source.description + (radar_clock ? ": no radar scans" : ": no LiDAR scans") +
                      " (topic " + topic + ")";
    if (!source.radar_problem().empty()) why += "; first rejected cloud: " + source.radar_problem();
    throw CommandError(why);
  }
  if (!odometry.initialised()) {
    throw CommandError(source.description +
                       ": the IMU never stood still long enough to initialise (" +
                       std::to_string(config.initializer.window_samples) + " samples)");
  }

  const fs::path out(o.out);
  write_tum((out / "trajectory.tum").string(), recorder.estimate());
  if (source.simulated()) write_tum((out / "ground_truth.tum").string(), gt.poses);
  save_map_pcd((out / "map.pcd").string(), odometry.map());
  recorder.evaluate();
  recorder.write_frames_csv((out / "frames.csv").string());
  const VoxelMapStats ms = odometry.map().stats();
  recorder.write_summary_json((out / "summary.json").string(), o.mode, source.description, wall_s,
                              ms.root_voxels, ms.planes, ms.points);
  recorder.print(o.mode, source.description, o.out, source.simulated(), wall_s);
}

void print_radar(const DopplerChannel<NavState>& doppler, const RadarPointChannel<NavState>& points,
                 const RunSource& source) {
  const RadarFrontEndStats& fe = doppler.front_end().stats();
  const DopplerChannelStats& ds = doppler.stats();
  const RadarPointChannelStats& ps = points.stats();
  std::printf(
      "radar           %zu scans (%zu moving, %zu zero velocity, %zu without ego velocity), "
      "%zu non-static points dropped\n",
      fe.scans, fe.moving, fe.zero_velocity, fe.rejected, fe.outliers);
  std::printf(
      "doppler         %zu scans used (%zu as zero velocity), %zu gated, %zu rows; %zu points "
      "gated\n",
      ds.scans_used, ds.zero_velocity_used, ds.scans_gated, ds.points_used, ds.points_gated);
  std::printf(
      "radar geometry  %zu frames constrained, %zu too few matches, %zu points in the map\n",
      ps.frames_used, ps.frames_too_few, ps.points_inserted);
  if (source.radar_clouds_rejected() > 0) {
    std::printf("radar input     %zu clouds rejected; first: %s\n", source.radar_clouds_rejected(),
                source.radar_problem().c_str());
  }
  if (const RadarBagReport* rep = source.radar_bag_report()) {
    std::printf("radar bag       %zu clouds, %zu triggers, %zu without a stamp, %zu malformed\n",
                rep->clouds, rep->triggers, rep->skipped_no_stamp, rep->skipped_malformed);
  }
}

void run(const RunOptions& o) {
  if (o.scenario.empty() == o.bag.empty()) {
    throw CommandError("give exactly one of --scenario NAME|FILE.yaml and --bag FILE.bag", 2);
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) {
    throw CommandError("cannot create --out folder " + o.out + ": " + ec.message(), 2);
  }
  RunSource source =
      RunSource::open(o.scenario, o.bag, o.calib,
                      SimulatedSensors{uses_wheel(o.mode), uses_radar(o.mode)}, o.radar_config);
  const LioConfig config = odometry_config_for(source.calibration, o, source.radar_config);
  const Calibration& cal = source.calibration;
  const Pose T_I_L{cal.T_I_L.linear(), cal.T_I_L.translation()};
  const RadarMounting radar_mount{cal.T_I_R.linear(), cal.T_I_R.translation()};
  if (o.mode == "rio") {
    RioOdometry odometry(config, radar_mount);
    run_with(odometry, config, source, o);
    print_radar(odometry.doppler(), odometry.radar_points(), source);
  } else if (o.mode == "livr") {
    LivrOdometry odometry(config, T_I_L, radar_mount);
    run_with(odometry, config, source, o);
    print_radar(odometry.doppler(), odometry.radar_points(), source);
  } else if (uses_wheel(o.mode)) {
    LiwOdometry odometry(config, T_I_L, WheelMounting{cal.R_I_W, cal.p_I_W, cal.wheel_scale});
    run_with(odometry, config, source, o);
    const WheelChannelStats& ws = odometry.wheel_stats();
    if (ws.frames_with_twist == 0) {
      std::fprintf(stderr, "warning: --mode %s read no wheel twist (topic %s): ran as LIO\n",
                   o.mode.c_str(), BagTopics{}.wheel.c_str());
    }
    std::printf(
        "wheel           %zu frames with a twist (%zu interpolated, %zu at own stamp), "
        "%zu gated, %zu stale, %zu non-finite\n",
        ws.frames_with_twist, ws.interpolated, ws.at_own_stamp, ws.gated, ws.stale, ws.non_finite);
  } else {
    LioOdometry odometry(config, T_I_L);
    run_with(odometry, config, source, o);
  }
}

void add_run(CLI::App& sub) {
  auto o = std::make_shared<RunOptions>();
  sub.add_option("--scenario", o->scenario,
                 "built-in scenario (mine, corridor, smoke, room) or a scenario YAML file, "
                 "simulated in-process");
  sub.add_option("--bag", o->bag,
                 "bag written by `fire_livwo sim` (ground truth read from its folder)");
  sub.add_option("--calib", o->calib,
                 "calibration YAML (default: calibration.yaml beside the bag)");
  sub.add_option("--mode", o->mode,
                 "fusion mode: lio, livw (LiDAR + wheel), livr (LiDAR + radar), rio (radar + IMU), "
                 "full (wheel on while D_G = 1)");
  sub.add_option("--radar-config", o->radar_config,
                 "with --mode rio: read --bag as a driver's radar + IMU bag with this front-end "
                 "file (topics, fields, filter, extrinsic, IMU noise; docs/radar.md)");
  sub.add_option("--out", o->out, "output folder")->required();
  sub.add_option("--max-time", o->max_time_s, "stop after this much data [s]")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--quiet", o->quiet, "no progress bar");
  sub.add_option("--lost-frames", o->failure.lost_frames,
                 "failure: this many consecutive frames in the lost state")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-sigma", o->failure.max_sigma_m, "failure: position 1-sigma above this [m]")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-err", o->failure.max_err_m, "failure: position error above this [m] ...")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-err-pct", o->failure.max_err_pct, "... and above this % of the distance")
      ->check(CLI::PositiveNumber);
  sub.add_option("--downsample", o->downsample_m, "LIO downsampling cell [m] (default 0.2)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-points", o->max_points, "LIO points per update (default 1800)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--min-intensity", o->min_intensity,
                 "LIO: drop points below this intensity (default 0: keep all)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--min-range", o->min_range_m,
                 "LIO: drop points closer than this to the LiDAR [m] (default 0.3)")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--plain-update", o->plain_update,
               "degeneracy-aware update off: every direction receives the LiDAR information");
  sub.add_flag("--map-error-independent", o->map_error_independent,
               "the map's pose uncertainty as independent noise per point (not one common offset)");
  sub.add_flag("--map-error-offset-only", o->map_error_offset_only,
               "the map's common error without its rotation (an offset only)");
  sub.add_flag("--map-error-uncorrelated", o->map_error_uncorrelated,
               "the map's position error independent of the pose prior (Woodbury bound)");
  sub.add_flag("--map-error-heading-inherited", o->map_error_heading_inherited,
               "the map's heading error inherited with its position (default: independent)");
  sub.add_flag(
      "--radar-points-off", o->radar_points_off,
      "livr / rio: Doppler only (no radar point-to-plane rows, no radar points in the map)");
  sub.add_flag("--wheel-fixed-calibration", o->wheel_fixed_calibration,
               "wheel lever arm and scale held at the calibration (not estimated online)");
  sub.callback([o] { run(*o); });
}

const CommandRegistrar kRegistrar{"run", "run the odometry on a scenario or a bag", &add_run};

}  // namespace
}  // namespace fire_livwo::app
