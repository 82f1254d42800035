/// @file `fire_livwo run`: odometry on a built-in / YAML scenario simulated in-process
/// (`--scenario`) or on a bag written by `fire_livwo sim` (`--bag`). Writes DIR/trajectory.tum,
/// DIR/map.pcd, DIR/frames.csv (one row per frame: status, error vs ground truth, path position,
/// timing) and DIR/summary.json (keys in docs/lio.md); a progress bar on stderr; the figures on
/// stdout at the end. Only `--mode lio` exists so far.
///
/// `failed` (docs/lio.md): the filter is declared diverged at the first frame where
///  - the state or covariance is not finite, or the update solver failed 3 frames in a row;
///  - tracking is lost: `--lost-frames` consecutive frames without a LiDAR update;
///  - the position covariance blew up: 1σ along its worst axis above `--max-sigma` m;
///  - with ground truth: the position error exceeds max(`--max-err`, `--max-err-pct` % of the
///    distance travelled so far).
/// The run continues to the end so that the figures describe the whole trajectory.

#include <CLI/CLI.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fire_livwo/eval/interpolate.hpp>
#include <fire_livwo/eval/metrics_json.hpp>
#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/map/pcd_io.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;  // built-in name or YAML file
  std::string bag;       // bag written by `fire_livwo sim`
  std::string calib;     // calibration.yaml (default: beside the bag)
  std::string mode = "lio";
  std::string out;
  double max_time_s = std::numeric_limits<double>::infinity();  // stop after this data time
  bool quiet = false;
  // Failure criterion.
  int lost_frames = 20;
  double max_sigma_m = 2.0;
  double max_err_m = 5.0;
  double max_err_pct = 10.0;
  // LIO overrides (NaN / 0: keep the default).
  double downsample_m = std::numeric_limits<double>::quiet_NaN();
  int max_points = 0;
  double min_intensity = 0.0;
};

/// Ground truth of a run: trajectory, control points and path position s(t).
struct GroundTruth {
  StampedTrajectory poses;
  std::vector<ControlPointRef> control_points;
  std::vector<double> s_m;  // cumulative path length at each pose
  bool available() const { return poses.size() >= 2; }

  void finish() {
    s_m.assign(poses.size(), 0.0);
    for (std::size_t i = 1; i < poses.size(); ++i) {
      s_m[i] = s_m[i - 1] + (poses[i].p_G_I - poses[i - 1].p_G_I).norm();
    }
  }
  /// Path position at t (NaN outside).
  double s_at(double t) const {
    if (!available() || !(t >= poses.front().t) || !(t <= poses.back().t)) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const auto hi = std::lower_bound(poses.begin(), poses.end(), t,
                                     [](const StampedPose& p, double v) { return p.t < v; });
    const auto i = static_cast<std::size_t>(hi - poses.begin());
    if (i == 0) return 0.0;
    const double a = (t - poses[i - 1].t) / (poses[i].t - poses[i - 1].t);
    return (1.0 - a) * s_m[i - 1] + a * s_m[i];
  }
};

/// Median and 99th percentile of a sample (nearest rank), NaN when empty.
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1.0));
  return v[std::max<std::size_t>(k, 0)];
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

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

LioConfig lio_config_for(const Calibration& cal, const RunOptions& o) {
  LioConfig c;
  c.imu_noise = cal.imu;
  c.initializer.gravity_m_s2 = cal.gravity_mps2;
  c.lidar_noise.range_sigma_m = cal.noise.lidar_range_m;
  c.lidar_noise.bearing_sigma_deg = cal.noise.lidar_bearing_rad * 180.0 / M_PI;
  if (std::isfinite(o.downsample_m)) c.downsample_voxel_m = o.downsample_m;
  if (o.max_points > 0) c.max_update_points = o.max_points;
  c.min_intensity = o.min_intensity;
  c.validate();
  return c;
}

struct FrameRow {
  double t = 0.0, s = 0.0, err = 0.0, sigma_p = 0.0, total_ms = 0.0;
  const char* status = "";
  const char* reason = "";
  int matched = 0, iterations = 0;
  std::size_t valid = 0, downsampled = 0;
};

void run(const RunOptions& o) {
  if (o.mode != "lio") {
    throw CommandError("--mode " + o.mode + " is not available (modes: lio)", 2);
  }
  if (o.scenario.empty() == o.bag.empty()) {
    throw CommandError("give exactly one of --scenario NAME|FILE.yaml and --bag FILE.bag", 2);
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) {
    throw CommandError("cannot create --out folder " + o.out + ": " + ec.message(), 2);
  }

  // Source, calibration, ground truth.
  std::unique_ptr<Simulator> sim;
  std::unique_ptr<BagReader> bag;
  Calibration cal;
  GroundTruth gt;
  std::string source;
  double duration_s = std::numeric_limits<double>::quiet_NaN();
  if (!o.scenario.empty()) {
    Scenario sc;
    try {
      sc = resolve_scenario(o.scenario);
    } catch (const std::exception& e) {
      throw CommandError(std::string("--scenario ") + o.scenario + ": " + e.what(), 2);
    }
    SimulatorOptions so;
    so.camera = false;  // LIO uses IMU + LiDAR
    so.radar = false;
    so.wheel = false;
    sim = std::make_unique<Simulator>(sc, so);
    cal = sc.calibration;
    source = "scenario " + sc.name;
    duration_s = sim->duration();
    constexpr double kGtRateHz = 100.0;
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) / kGtRateHz;
      if (t > duration_s) break;
      const TrajectoryState x = sim->trajectory().at(t);
      gt.poses.push_back(StampedPose{t, x.p_G_I, Eigen::Quaterniond(x.R_G_I)});
    }
    for (const ControlPoint& c : sim->control_points()) {
      gt.control_points.push_back(ControlPointRef{c.id, c.t, c.p_G});
    }
  } else {
    const fs::path bag_path(o.bag);
    if (!fs::is_regular_file(bag_path)) throw CommandError("--bag " + o.bag + " does not exist", 2);
    const fs::path calib =
        o.calib.empty() ? bag_path.parent_path() / "calibration.yaml" : fs::path(o.calib);
    if (!fs::is_regular_file(calib)) {
      throw CommandError(
          "calibration " + calib.string() + " does not exist (give --calib FILE.yaml)", 2);
    }
    cal = load_calibration(calib.string());
    bag = std::make_unique<BagReader>(bag_path.string());
    source = "bag " + bag_path.string();
    const fs::path gt_file = bag_path.parent_path() / "ground_truth.tum";
    const fs::path cp_file = bag_path.parent_path() / "control_points.csv";
    if (fs::is_regular_file(gt_file)) {
      gt.poses = read_tum(gt_file.string());
      if (fs::is_regular_file(cp_file)) gt.control_points = read_control_points(cp_file.string());
      if (!gt.poses.empty()) duration_s = gt.poses.back().t;
    }
  }
  gt.finish();

  const LioConfig config = lio_config_for(cal, o);
  LioOdometry lio(config, Pose{cal.T_I_L.linear(), cal.T_I_L.translation()});
  if (gt.available()) {
    lio.set_initial_pose(Pose{gt.poses.front().q_G_I.toRotationMatrix(), gt.poses.front().p_G_I});
  }
  FrameAssembler assembler;

  StampedTrajectory estimate;
  std::vector<FrameRow> rows;
  std::vector<double> frame_ms, prop_ms, undist_ms, ds_ms, upd_ms, map_ms, valid_pts, ds_pts,
      matched_pts, iters;
  std::size_t n_ok = 0, n_no_update = 0, n_init = 0, imu_rejected = 0, imu_gaps = 0;
  std::vector<std::size_t> by_reason(8, 0);
  bool failed = false;
  std::string failure_reason;
  double failure_t = std::numeric_limits<double>::quiet_NaN();
  int consecutive_no_update = 0, consecutive_solver = 0;
  double lio_ms_total = 0.0, first_t = std::numeric_limits<double>::quiet_NaN(), last_t = 0.0;
  ProgressBar progress(!o.quiet);

  const auto fail = [&](double t, const std::string& why) {
    if (failed) return;
    failed = true;
    failure_reason = why;
    failure_t = t;
  };
  const auto handle = [&](const LioFrameResult& r) {
    lio_ms_total += r.timing.total_ms;
    imu_rejected += static_cast<std::size_t>(r.imu_rejected);
    imu_gaps += r.imu_gap ? 1 : 0;
    if (r.status == LioStatus::kInitialising) {
      ++n_init;
      return;
    }
    by_reason[static_cast<std::size_t>(r.reason)]++;
    frame_ms.push_back(r.timing.total_ms);
    if (r.status == LioStatus::kOk) {
      ++n_ok;
      prop_ms.push_back(r.timing.propagate_ms);
      undist_ms.push_back(r.timing.undistort_ms);
      ds_ms.push_back(r.timing.downsample_ms);
      upd_ms.push_back(r.timing.update_ms);
      map_ms.push_back(r.timing.map_ms);
      valid_pts.push_back(static_cast<double>(r.counts.valid));
      ds_pts.push_back(static_cast<double>(r.counts.downsampled));
      matched_pts.push_back(r.counts.matched);
      iters.push_back(r.update.iterations);
      consecutive_no_update = 0;
    } else if (r.status == LioStatus::kNoUpdate) {
      ++n_no_update;
      ++consecutive_no_update;
    }
    consecutive_solver = r.reason == LioNoUpdateReason::kSolverFailed ? consecutive_solver + 1 : 0;
    if (!(estimate.empty() || r.t > estimate.back().t)) return;  // refused frame: no new pose
    estimate.push_back(StampedPose{r.t, r.T_G_I.p, Eigen::Quaterniond(r.T_G_I.R)});
    if (!std::isfinite(first_t)) first_t = r.t;
    last_t = r.t;

    FrameRow row;
    row.t = r.t;
    row.status = to_string(r.status);
    row.reason = to_string(r.reason);
    row.matched = r.counts.matched;
    row.iterations = r.update.iterations;
    row.valid = r.counts.valid;
    row.downsampled = r.counts.downsampled;
    row.total_ms = r.timing.total_ms;
    const Eigen::Matrix3d P_pp = r.covariance.block<3, 3>(3, 3);
    row.sigma_p = std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P_pp, Eigen::EigenvaluesOnly)
                          .eigenvalues()
                          .maxCoeff()));
    row.s = gt.s_at(r.t);
    row.err = std::numeric_limits<double>::quiet_NaN();
    if (const auto g = interpolate_pose(gt.poses, r.t)) row.err = (g->p_G_I - r.T_G_I.p).norm();
    rows.push_back(row);

    // The failure criterion (file comment).
    if (!r.state.all_finite() || !r.covariance.allFinite()) fail(r.t, "non-finite state");
    if (consecutive_solver >= 3) fail(r.t, "update solver failed 3 frames in a row");
    if (consecutive_no_update >= o.lost_frames) {
      fail(r.t, "lost: " + std::to_string(o.lost_frames) + " frames without a LiDAR update");
    }
    if (row.sigma_p > o.max_sigma_m) fail(r.t, "position sigma above --max-sigma");
    if (std::isfinite(row.err) && std::isfinite(row.s) &&
        row.err > std::max(o.max_err_m, 0.01 * o.max_err_pct * row.s)) {
      fail(r.t, "position error above max(--max-err, --max-err-pct of distance)");
    }
  };

  const auto t_wall = std::chrono::steady_clock::now();
  Measurement m;
  LioFrame frame;
  double data_t = 0.0;
  while (sim ? sim->next(m) : bag->next(m)) {
    data_t = stamp_of(m);
    if (data_t > o.max_time_s) break;
    assembler.add(std::move(m));
    while (assembler.next(frame)) {
      handle(lio.process(frame));
      const double fraction =
          sim ? sim->progress() : (std::isfinite(duration_s) ? data_t / duration_s : NAN);
      progress.update(fraction, data_t, lio.frames(), frame_ms.empty() ? 0.0 : frame_ms.back());
    }
  }
  assembler.finish();
  while (assembler.next(frame)) handle(lio.process(frame));
  progress.update(1.0, data_t, lio.frames(), frame_ms.empty() ? 0.0 : frame_ms.back(), true);
  progress.done();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall).count();

  const FrameAssemblerStats& as = assembler.stats();
  if (as.imu_samples == 0) {
    throw CommandError(source + ": no IMU samples (topic " + BagTopics{}.imu +
                       "): LIO needs the IMU");
  }
  if (as.scans == 0) {
    throw CommandError(source + ": no LiDAR scans (topic " + BagTopics{}.lidar + ")");
  }
  if (!lio.initialised()) {
    throw CommandError(source + ": the IMU never stood still long enough to initialise (" +
                       std::to_string(config.initializer.window_samples) + " samples)");
  }

  // Outputs.
  const fs::path out(o.out);
  write_tum((out / "trajectory.tum").string(), estimate);
  if (sim) write_tum((out / "ground_truth.tum").string(), gt.poses);  // to score other systems
  save_map_pcd((out / "map.pcd").string(), lio.map());
  {
    std::ofstream csv(out / "frames.csv");
    csv << "t,s_m,status,reason,err_m,sigma_p_m,valid,downsampled,matched,iterations,frame_ms\n";
    char line[256];
    for (const FrameRow& r : rows) {
      std::snprintf(line, sizeof(line), "%.6f,%.3f,%s,%s,%.5f,%.5f,%zu,%zu,%d,%d,%.3f\n", r.t, r.s,
                    r.status, r.reason, r.err, r.sigma_p, r.valid, r.downsampled, r.matched,
                    r.iterations, r.total_ms);
      csv << line;
    }
    if (!csv) throw CommandError("writing " + (out / "frames.csv").string() + " failed");
  }

  OdometryMetrics metrics;
  if (gt.available() && !estimate.empty()) {
    metrics = evaluate_odometry(estimate, gt.poses, gt.control_points);
  }
  const double data_span_s = std::isfinite(first_t) ? last_t - first_t : 0.0;
  const double realtime_factor = lio_ms_total > 0.0 ? data_span_s / (1e-3 * lio_ms_total) : 0.0;
  const double wall_realtime_factor = wall_s > 0.0 ? data_span_s / wall_s : 0.0;
  const VoxelMapStats ms = lio.map().stats();
  {
    std::ofstream js(out / "summary.json");
    auto num = [](double v) { return json_number(v); };
    js << "{\n";
    js << "  \"mode\": \"" << o.mode << "\",\n";
    js << "  \"source\": " << json_string(source) << ",\n";
    js << "  \"failed\": " << (failed ? "true" : "false") << ",\n";
    js << "  \"failure_reason\": " << (failed ? json_string(failure_reason) : "null") << ",\n";
    js << "  \"failure_t_s\": " << num(failure_t) << ",\n";
    js << "  \"failure_s_m\": " << num(gt.s_at(failure_t)) << ",\n";
    js << "  \"ground_truth\": " << (gt.available() ? "true" : "false") << ",\n";
    std::string members = metrics_json_members(metrics, "  ");
    members.pop_back();  // the last member's newline: more members follow
    js << members << ",\n";
    js << "  \"realtime_factor\": " << num(realtime_factor) << ",\n";
    js << "  \"wall_realtime_factor\": " << num(wall_realtime_factor) << ",\n";
    js << "  \"data_duration_s\": " << num(data_span_s) << ",\n";
    js << "  \"lio_time_s\": " << num(1e-3 * lio_ms_total) << ",\n";
    js << "  \"wall_time_s\": " << num(wall_s) << ",\n";
    js << "  \"frame_ms_median\": " << num(percentile(frame_ms, 0.5)) << ",\n";
    js << "  \"frame_ms_p99\": " << num(percentile(frame_ms, 0.99)) << ",\n";
    js << "  \"frame_ms_max\": " << num(percentile(frame_ms, 1.0)) << ",\n";
    js << "  \"stage_ms_median\": {\"propagate\": " << num(percentile(prop_ms, 0.5))
       << ", \"undistort\": " << num(percentile(undist_ms, 0.5))
       << ", \"downsample\": " << num(percentile(ds_ms, 0.5))
       << ", \"update\": " << num(percentile(upd_ms, 0.5))
       << ", \"map\": " << num(percentile(map_ms, 0.5)) << "},\n";
    js << "  \"points_median\": {\"valid\": " << num(percentile(valid_pts, 0.5))
       << ", \"downsampled\": " << num(percentile(ds_pts, 0.5))
       << ", \"matched\": " << num(percentile(matched_pts, 0.5)) << "},\n";
    js << "  \"iterations_median\": " << num(percentile(iters, 0.5)) << ",\n";
    js << "  \"frames\": " << lio.frames() << ",\n";
    js << "  \"frames_ok\": " << n_ok << ",\n";
    js << "  \"frames_no_update\": " << n_no_update << ",\n";
    js << "  \"frames_initialising\": " << n_init << ",\n";
    js << "  \"no_update_reasons\": {";
    bool first = true;
    for (std::size_t i = 1; i < by_reason.size(); ++i) {
      if (by_reason[i] == 0) continue;
      js << (first ? "" : ", ") << "\"" << to_string(static_cast<LioNoUpdateReason>(i))
         << "\": " << by_reason[i];
      first = false;
    }
    js << "},\n";
    js << "  \"imu_rejected\": " << imu_rejected << ",\n";
    js << "  \"imu_gaps\": " << imu_gaps << ",\n";
    js << "  \"map\": {\"root_voxels\": " << ms.root_voxels << ", \"planes\": " << ms.planes
       << ", \"points\": " << ms.points << "}\n";
    js << "}\n";
    if (!js) throw CommandError("writing " + (out / "summary.json").string() + " failed");
  }

  std::printf("source          %s\n", source.c_str());
  std::printf("mode            %s  (%s)\n", o.mode.c_str(),
              failed ? ("FAILED: " + failure_reason).c_str() : "ok");
  std::printf("frames          %zu (%zu updated, %zu without update, %zu initialising)\n",
              lio.frames(), n_ok, n_no_update, n_init);
  if (gt.available()) {
    std::printf("distance        %.2f m\n", metrics.distance_m);
    std::printf("AvgErr          %.3f m over %zu/%zu control points (max %.3f m)\n",
                metrics.avg_err_m, metrics.control_points_used, metrics.control_points_total,
                metrics.max_err_m);
    std::printf("ATE RMSE        %.3f m (SE(3)-aligned)\n", metrics.ate_rmse_m);
    std::printf("drift           %.3f %% (final error %.3f m)\n", metrics.drift_pct,
                metrics.final_err_m);
  } else {
    std::printf("ground truth    none beside the bag: no error figures\n");
  }
  std::printf("realtime factor %.1f x (LIO only), %.1f x (wall, with %s)\n", realtime_factor,
              wall_realtime_factor, sim ? "simulation" : "bag reading");
  std::printf("frame time      median %.2f ms, p99 %.2f ms\n", percentile(frame_ms, 0.5),
              percentile(frame_ms, 0.99));
  std::printf("outputs         %s/{trajectory.tum, map.pcd, frames.csv, summary.json%s}\n",
              o.out.c_str(), sim ? ", ground_truth.tum" : "");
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
  sub.add_option("--mode", o->mode, "sensor set: lio (more modes follow)");
  sub.add_option("--out", o->out, "output folder")->required();
  sub.add_option("--max-time", o->max_time_s, "stop after this much data [s]")
      ->check(CLI::PositiveNumber);
  sub.add_flag("--quiet", o->quiet, "no progress bar");
  sub.add_option("--lost-frames", o->lost_frames,
                 "failure: this many consecutive frames without a LiDAR update")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-sigma", o->max_sigma_m, "failure: position 1-sigma above this [m]")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-err", o->max_err_m, "failure: position error above this [m] ...")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-err-pct", o->max_err_pct, "... and above this % of the distance")
      ->check(CLI::PositiveNumber);
  sub.add_option("--downsample", o->downsample_m, "LIO downsampling cell [m] (default 0.2)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--max-points", o->max_points, "LIO points per update (default 1800)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--min-intensity", o->min_intensity,
                 "LIO: drop points below this intensity (default 0: keep all)")
      ->check(CLI::NonNegativeNumber);
  sub.callback([o] { run(*o); });
}

const CommandRegistrar kRegistrar{"run", "run the odometry on a scenario or a bag", &add_run};

}  // namespace
}  // namespace fire_livwo::app
