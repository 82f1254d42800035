/// @file `fire_livwo run`: odometry on a built-in / YAML scenario simulated in-process
/// (`--scenario`) or on a bag written by `fire_livwo sim` (`--bag`). Writes DIR/trajectory.tum,
/// DIR/map.pcd, DIR/frames.csv (one row per frame: status, tracking, error and σ against ground
/// truth, NEES, O_G / D_G, degenerate direction, counts, timing), DIR/summary.json (keys in
/// docs/lio.md) and DIR/odometry.yaml (the configuration the mode ran with, every key; `--config`
/// takes it back, docs/configuration.md); a progress bar on stderr; the figures on stdout at the
/// end. The failure criterion and the scoring up to the failure are in run_report.hpp. With
/// `--modes a,b,...` (or `--all-modes`) the stream is simulated or read once and fanned out to one
/// thread per mode; each writes DIR/<mode>/ and the comparison table goes to DIR/modes.md and
/// modes.csv.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fire_livwo/fusion/echo_verdict_cache.hpp>
#include <fire_livwo/io/odometry_config_io.hpp>

#include "command_registry.hpp"
#include "measurement_fanout.hpp"
#include "mode_run.hpp"
#include "mode_table.hpp"
#include "run_options.hpp"
#include "run_source.hpp"

namespace fire_livwo::app {
namespace {

namespace fs = std::filesystem;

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
  /// Without frame figures (several modes run at once).
  void update_stream(double fraction, double t_s, bool force = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    std::fprintf(stderr, "\r stream %5.1f %%  t %7.1f s ",
                 100.0 * std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0), t_s);
    std::fflush(stderr);
  }
  void done() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point last_{};
};

void create_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw CommandError("cannot create --out folder " + dir.string() + ": " + ec.message(), 2);
  }
}

/// The configuration one mode runs with, as a file (--print-config; DIR/odometry.yaml, which
/// reproduces the run with --config).
std::string effective_config_yaml(const std::string& mode, const RunOptions& o,
                                  const RunSource& source) {
  OdometryFileConfig f;
  f.odometry = odometry_config_for(source.calibration, o, mode, source.radar_config);
  f.camera = camera_config_for(o);
  return odometry_config_yaml(f);
}

void write_effective_config(const std::string& mode, const RunOptions& o, const RunSource& source,
                            const fs::path& dir) {
  std::ofstream((dir / "odometry.yaml").string()) << effective_config_yaml(mode, o, source);
}

/// One mode, fed straight from the source.
void run_one(const std::string& mode, const RunOptions& o, RunSource& source, bool figures) {
  ModeRun run(mode, o, source);
  ProgressBar progress(!o.quiet);
  Measurement m;
  double data_t = 0.0;
  while (source.next(m)) {
    data_t = stamp_of(m);
    if (data_t > o.max_time_s) break;
    run.add(std::move(m));
    progress.update(source.progress(data_t), data_t, run.recorder().frames(),
                    run.recorder().last_frame_ms());
    if (run.stopped()) break;  // failed: the rest of the stream is not read (or simulated)
  }
  run.finish();
  progress.update(1.0, data_t, run.recorder().frames(), run.recorder().last_frame_ms(), true);
  progress.done();
  run.write_outputs(o.out);
  write_effective_config(mode, o, source, o.out);
  run.print(o.out);
  if (figures) run.write_figures(o.out);
}

/// DIR/trajectories.png: every mode that ran to the end over the truth.
void write_trajectories_figure(const std::vector<std::unique_ptr<ModeRun>>& runs,
                               const std::vector<std::string>& errors, const fs::path& dir) {
#ifdef FIRE_LIVWO_HAVE_FIGURES
  std::vector<FigureRun> figure_runs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (errors[i].empty()) figure_runs.push_back(runs[i]->figure_run());
  }
  const std::string path = (dir / "trajectories.png").string();
  const std::string note = write_trajectories_png(path, figure_runs).note;
  if (!note.empty()) std::fprintf(stderr, "warning: trajectories.png: %s\n", note.c_str());
  std::printf("figures         %s\n", path.c_str());
#else
  (void)runs, (void)errors, (void)dir;
#endif
}

/// Several modes on one stream: the source is read (simulated) once on this thread and every
/// measurement is handed to each mode's thread; each mode writes DIR/<mode>/, then the table.
void run_many(const std::vector<std::string>& modes, const RunOptions& o, RunSource& source,
              bool figures) {
  // The modes' LiDAR channels filter the same scans: the echo filter runs once a scan and the
  // others take its verdict (fusion/echo_verdict_cache.hpp; a mode with another filter
  // configuration filters alone).
  const LioConfig first =
      odometry_config_for(source.calibration, o, modes.front(), source.radar_config);
  const auto echo_verdicts =
      std::make_shared<EchoVerdictCache>(first.lidar.echo_filter, first.lidar.noise);
  std::vector<std::unique_ptr<ModeRun>> runs;
  for (const std::string& mode : modes) {
    runs.push_back(std::make_unique<ModeRun>(mode, o, source, echo_verdicts));
  }
  // Measurements per mode waiting to be processed: ≈ 14 s of the simulated mine's stream (≈ 50 MB
  // of shared scans and images), so that the producer runs on through a stretch where one mode is
  // slow instead of leaving a core idle; handed over in batches of ≈ 0.2 s
  // (measurement_fanout.hpp).
  constexpr std::size_t kQueueCapacity = 4096;
  constexpr std::size_t kQueueBatch = 64;
  std::vector<std::unique_ptr<MeasurementQueue>> queues;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    queues.push_back(std::make_unique<MeasurementQueue>(kQueueCapacity, kQueueBatch));
  }
  std::vector<std::string> errors(runs.size());
  std::vector<std::thread> workers;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    workers.emplace_back([&, i] {
      try {
        std::deque<MeasurementQueue::Item> batch;
        while (!runs[i]->stopped() && queues[i]->pop_all(batch)) {
          for (const MeasurementQueue::Item& m : batch) {
            runs[i]->add(*m);
            if (runs[i]->stopped()) break;
          }
        }
        if (runs[i]->stopped()) queues[i]->abandon();  // failed: release the producer
        runs[i]->finish();
      } catch (const std::exception& e) {
        errors[i] = e.what();
        queues[i]->abandon();
      }
    });
  }
  ProgressBar progress(!o.quiet);
  Measurement m;
  double data_t = 0.0;
  try {
    while (source.next(m)) {
      data_t = stamp_of(m);
      if (data_t > o.max_time_s) break;
      auto shared = std::make_shared<const Measurement>(std::move(m));
      for (auto& q : queues) q->push(shared);
      progress.update_stream(source.progress(data_t), data_t);
    }
  } catch (...) {
    for (auto& q : queues) q->close();
    for (std::thread& w : workers) w.join();
    throw;
  }
  for (auto& q : queues) q->close();
  for (std::thread& w : workers) w.join();
  progress.update_stream(1.0, data_t, true);
  progress.done();

  std::vector<ModeTableRow> rows;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const fs::path dir = fs::path(o.out) / modes[i];
    std::printf("\n== %s ==\n", modes[i].c_str());
    ModeTableRow row{modes[i], {}, errors[i]};
    if (errors[i].empty()) {
      create_folder(dir);
      runs[i]->write_outputs(dir);
      write_effective_config(modes[i], o, source, dir);
      runs[i]->print(dir);
      if (figures) runs[i]->write_figures(dir);
      row.scores = runs[i]->recorder().scores();
    } else {
      std::printf("error           %s\n", errors[i].c_str());
    }
    rows.push_back(row);
  }
  const EchoVerdictCacheStats echo = echo_verdicts->stats();
  std::printf("\necho filter     %zu scans filtered, %zu verdicts reused by other modes\n",
              echo.computed, echo.reused);
  const std::string table = mode_table_markdown(rows, source.description);
  std::ofstream((fs::path(o.out) / "modes.md").string()) << table;
  std::ofstream((fs::path(o.out) / "modes.csv").string()) << mode_table_csv(rows);
  std::printf("\n%s\ntable           %s/{modes.md, modes.csv}\n", table.c_str(), o.out.c_str());
  if (figures) write_trajectories_figure(runs, errors, fs::path(o.out));
  std::size_t n_errors = 0;
  for (const std::string& e : errors) n_errors += e.empty() ? 0 : 1;
  if (n_errors > 0) {
    throw CommandError(std::to_string(n_errors) + " of " + std::to_string(modes.size()) +
                       " modes did not run to the end (see the table)");
  }
}

void run(const RunOptions& options, bool figures) {
  RunOptions o = options;
  if (o.scenario.empty() == o.bag.empty()) {
    throw CommandError("give exactly one of --scenario NAME|FILE.yaml and --bag FILE.bag", 2);
  }
  if (o.out.empty() && !o.print_config) throw CommandError("--out DIR is required", 2);
  // --config: a bag preset (with --bag) and / or the odometry's section `odometry`, read here once
  // so that a bad key fails before the stream is simulated or read.
  const bool preset = config_is_bag_preset(o);
  if (preset && !o.scenario.empty()) {
    throw CommandError("--config " + o.config +
                           " is a bag preset (it has a 'sensors' section): with --scenario give "
                           "an odometry file (only the section 'odometry', "
                           "docs/configuration.md), or read a bag with --bag",
                       2);
  }
  if (!o.config.empty()) {
    std::vector<std::string> keys;
    const OdometryFileConfig file = read_odometry_file(o, OdometryFileConfig{}, &keys);
    if (!o.mode_given &&
        std::find(keys.begin(), keys.end(), "odometry.policy.mode") != keys.end()) {
      o.mode = to_string(file.odometry.policy.mode);
    }
  }
  const std::vector<std::string> modes = requested_modes(o);
  if (!o.print_config) create_folder(o.out);
  SimulatedSensors sensors;
  for (const std::string& mode : modes) {
    sensors.wheel = sensors.wheel || uses_wheel(mode);
    sensors.radar = sensors.radar || uses_radar(mode);
    sensors.camera = sensors.camera || uses_camera(mode);
  }
  if (preset && !o.radar_config.empty()) {
    throw CommandError("give either --config PRESET.yaml or --radar-config FILE.yaml, not both", 2);
  }
  RunSource source = RunSource::open(o.scenario, o.bag, o.calib, sensors, o.radar_config,
                                     preset ? o.config : std::string());
  if (o.print_config) {
    for (const std::string& mode : modes) {
      std::printf("# fire_livwo run: the configuration of --mode %s on %s\n%s", mode.c_str(),
                  source.description.c_str(), effective_config_yaml(mode, o, source).c_str());
    }
    return;
  }
  if (modes.size() == 1) {
    run_one(modes.front(), o, source, figures);
  } else {
    run_many(modes, o, source, figures);
  }
}

void add_run(CLI::App& sub) {
  auto o = std::make_shared<RunOptions>();
  sub.add_option("--scenario", o->scenario,
                 "built-in scenario (mine, corridor, smoke, room) or a scenario YAML file, "
                 "simulated in-process");
  sub.add_option("--bag", o->bag,
                 "bag written by `fire_livwo sim` (ground truth read from its folder), or any "
                 "robot's bag with --config PRESET.yaml");
  sub.add_option("--calib", o->calib,
                 "calibration YAML (default: calibration.yaml beside the bag)");
  auto* mode =
      sub.add_option("--mode", o->mode,
                     "fusion mode: lio, base (LiDAR + camera), livw (LiDAR + wheel), livr (LiDAR + "
                     "radar), livrw, rio (radar + IMU), all (every channel), full (adaptive: the "
                     "wheel on while D_G = 1); default lio, or the --config file's "
                     "policy.mode");
  auto* modes = sub.add_option("--modes", o->modes,
                               "several modes, comma-separated, on one stream (simulated or read "
                               "once): DIR/<mode>/ each and the table DIR/modes.md, modes.csv");
  auto* all = sub.add_flag("--all-modes", o->all_modes,
                           "every available mode (full, base, lio, livw, livr, livrw, rio, all; "
                           "without the vision module full, lio, livw, livr, rio), as --modes");
  mode->excludes(modes)->excludes(all);
  modes->excludes(all);
  sub.add_option("--radar-config", o->radar_config,
                 "with --mode rio: read --bag as a driver's radar + IMU bag with this front-end "
                 "file (topics, fields, filter, extrinsic, IMU noise; docs/radar.md)");
  sub.add_option(
      "--config", o->config,
      "with --bag: a preset (a 'sensors' section: topics, message types, field layouts, "
      "clocks; config/presets/*.yaml, docs/bags.md); its section 'odometry' (also alone, "
      "with --scenario or --bag) configures the odometry (docs/configuration.md; "
      "defaults config/odometry.yaml). Precedence: defaults < calibration < this file < "
      "the odometry flags (--downsample, --plain-update, ...) < the mode options");
  sub.add_flag("--print-config", o->print_config,
               "print the effective odometry configuration of each mode (YAML, every key) and "
               "exit without running");
  sub.add_option("--out", o->out, "output folder (also gets odometry.yaml, the configuration)");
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
  sub.add_flag("--continue-after-failure", o->continue_after_failure,
               "keep running a mode after its failure (default: it stops there; its scores end "
               "at the failure either way)");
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
  sub.add_flag("--map-error-plane-fit", o->map_error_plane_fit,
               "the map planes' fitting error also as an error common to each plane's matches "
               "(default: independent noise per point only)");
  sub.add_flag(
      "--radar-points-off", o->radar_points_off,
      "livr / rio: Doppler only (no radar point-to-plane rows, no radar points in the map)");
  sub.add_flag("--wheel-fixed-calibration", o->wheel_fixed_calibration,
               "wheel lever arm and scale held at the calibration (not estimated online)");
  auto no_figures = std::make_shared<bool>(false);
  sub.add_flag("--no-figures", *no_figures,
               "no PNG figures (trajectory.png, degeneracy.png; trajectories.png with --modes)");
  sub.callback([o, no_figures, mode, modes, all] {
    o->mode_given = mode->count() > 0 || modes->count() > 0 || all->count() > 0;
    run(*o, !*no_figures);
  });
}

const CommandRegistrar kRegistrar{"run", "run the odometry on a scenario or a bag", &add_run};

}  // namespace
}  // namespace fire_livwo::app
