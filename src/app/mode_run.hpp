#pragma once
/// @file One mode's pipeline in `fire_livwo run`: the odometry of that mode, its frame assembler
/// and its recorder. It is fed measurements in time order (from the source directly, or from the
/// fan-out of `--modes`), then finished, written and printed.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <fire_livwo/sensors/measurement.hpp>

#include "frame_output.hpp"
#include "run_options.hpp"
#include "run_report.hpp"
#include "run_source.hpp"
#include "switch_score.hpp"

namespace fire_livwo {
class EchoVerdictCache;
class VoxelMap;
}  // namespace fire_livwo

namespace fire_livwo::app {

/// Called after every frame a ModeRun processes, with what the frame gave.
using FrameHook = std::function<void(const FrameOutput&)>;

/// The pipeline of one mode (odometry, assembler, recorder).
class ModeRun {
 public:
  /// Builds the mode's odometry from the source's calibration and the options; throws
  /// CommandError naming the option on a bad configuration. `shared_echo_verdicts`: the echo
  /// filter's verdicts shared with the other modes on the same stream (used when it was made
  /// for this mode's filter configuration, ignored otherwise; null filters alone).
  ModeRun(const std::string& mode, const RunOptions& options, const RunSource& source,
          std::shared_ptr<EchoVerdictCache> shared_echo_verdicts = nullptr);
  ~ModeRun();
  ModeRun(const ModeRun&) = delete;
  ModeRun& operator=(const ModeRun&) = delete;

  /// The mode's name.
  const std::string& mode() const;
  /// One measurement, in time order; processes every frame it completes. Once the run failed
  /// (and RunOptions::continue_after_failure is false) it is ignored: see stopped().
  void add(Measurement m);
  /// The run failed and stopped processing (its outputs end at the failure frame).
  bool stopped() const;
  /// Flushes the assembler, then checks that the run saw IMU and scans and initialised (throws
  /// CommandError naming the topic otherwise) and scores the run.
  void finish();
  /// trajectory.tum, map.pcd, frames.csv, summary.json (and ground_truth.tum when simulated).
  void write_outputs(const std::filesystem::path& dir) const;
  /// trajectory.png and degeneracy.png (run_figures.hpp), up to the failure of a failed run;
  /// a figure with nothing to plot says so on stderr. Without OpenCV: a note on stderr.
  void write_figures(const std::filesystem::path& dir) const;
  /// The run as the figures see it (for the trajectories.png of `--modes`).
  FigureRun figure_run() const;
  /// D_V's intervals against the simulator's true transmittance (switch_score.hpp), scored by
  /// finish(); empty before, without conditions or without images.
  const std::optional<BoundaryScore>& visual_boundaries() const;
  /// D_G's intervals against the ideal geometry (ConditionSample::ideal_s_p / ideal_s_r), scored
  /// by finish(); empty before, without conditions with ideal scores or without O_G.
  const std::optional<BoundaryScore>& geometric_boundaries() const;
  /// The figures and the channels' counts on stdout.
  void print(const std::filesystem::path& dir) const;
  /// The recorder (frames so far; scores after finish()).
  const RunRecorder& recorder() const;
  /// Calls `hook` after every frame from now on (a live consumer: the ROS node); {} stops it.
  void set_frame_hook(FrameHook hook);
  /// The odometry's map so far.
  const VoxelMap& map() const;

 private:
  void process_ready_frames();  // the assembler's complete frames, until the run stops
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fire_livwo::app
