/// @file `fire_livwo eval --traj FILE.tum --gt DIR`: scores any TUM trajectory (ours or another
/// system's) against a simulated dataset's ground truth with the figures of `fire_livwo run`
/// (eval/odometry_metrics.hpp): AvgErr at the control points, ATE after SE(3) alignment, drift.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <fire_livwo/eval/metrics_json.hpp>
#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

struct EvalOptions {
  std::string trajectory;    // TUM file to score
  std::string ground_truth;  // folder with ground_truth.tum and control_points.csv
  std::string json;          // optional output file
  double max_gap_s = 0.5;
};

void run_eval(const EvalOptions& o) {
  namespace fs = std::filesystem;
  const fs::path gt_dir(o.ground_truth);
  if (!fs::is_directory(gt_dir)) {
    throw CommandError("--gt " + o.ground_truth + " is not a folder", 2);
  }
  const fs::path gt_file = gt_dir / "ground_truth.tum";
  const fs::path cp_file = gt_dir / "control_points.csv";
  for (const fs::path& f : {gt_file, cp_file}) {
    if (!fs::is_regular_file(f)) {
      throw CommandError(
          "ground-truth file " + f.string() + " is missing (written by fire_livwo sim)", 2);
    }
  }
  const StampedTrajectory estimate = read_tum(o.trajectory);
  const StampedTrajectory truth = read_tum(gt_file.string());
  const std::vector<ControlPointRef> control_points = read_control_points(cp_file.string());
  OdometryMetricsOptions options;
  options.max_interpolation_gap_s = o.max_gap_s;
  const OdometryMetrics m = evaluate_odometry(estimate, truth, control_points, options);
  if (m.poses_matched == 0) {
    throw CommandError("no pose of " + o.trajectory +
                       " falls inside the ground truth's time span [" +
                       std::to_string(truth.empty() ? 0.0 : truth.front().t) + ", " +
                       std::to_string(truth.empty() ? 0.0 : truth.back().t) + "] s");
  }
  std::printf("trajectory      %s (%zu poses, %zu matched)\n", o.trajectory.c_str(),
              estimate.size(), m.poses_matched);
  std::printf("distance        %.2f m\n", m.distance_m);
  std::printf("AvgErr          %.3f m over %zu/%zu control points (max %.3f m)\n", m.avg_err_m,
              m.control_points_used, m.control_points_total, m.max_err_m);
  std::printf("ATE RMSE        %.3f m (SE(3)-aligned)\n", m.ate_rmse_m);
  std::printf("drift           %.3f %% (final error %.3f m)\n", m.drift_pct, m.final_err_m);
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    if (!out) throw CommandError("cannot write --json " + o.json);
    out << "{\n" << metrics_json_members(m) << "}\n";
    if (!out) throw CommandError("writing --json " + o.json + " failed");
  }
}

void add_eval(CLI::App& sub) {
  auto o = std::make_shared<EvalOptions>();
  sub.add_option("--traj", o->trajectory, "TUM trajectory to score (poses of the IMU in G)")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option(
         "--gt", o->ground_truth,
         "dataset folder written by `fire_livwo sim` (ground_truth.tum, control_points.csv)")
      ->required();
  sub.add_option("--json", o->json, "also write the figures to this JSON file");
  sub.add_option("--max-gap", o->max_gap_s, "largest gap bridged by interpolation [s]")
      ->check(CLI::PositiveNumber);
  sub.callback([o] { run_eval(*o); });
}

const CommandRegistrar kRegistrar{"eval", "score a TUM trajectory against simulated ground truth",
                                  &add_eval};

}  // namespace
}  // namespace fire_livwo::app
