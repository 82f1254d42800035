#pragma once
/// @file `fire_livwo run`'s bookkeeping: one row per frame (error and σ against ground truth,
/// NEES, tracking state, mode, O_G / D_G, channel counts, per-stage time), the failure
/// criterion, and the outputs frames.csv and summary.json (keys in docs/lio.md).
///
/// Failure (`failed` in summary.json), declared at the first frame where
///  - the state or covariance is not finite, or the update solver failed 3 frames in a row;
///  - the odometry stayed lost for `lost_frames` frames in a row (it did not recover);
///  - the position covariance blew up: 1σ along its worst axis above `max_sigma_m`;
///  - with ground truth: the position error exceeds max(`max_err_m`, `max_err_pct` % of the
///    distance travelled so far).
/// Every score in summary.json (AvgErr, ATE, drift, consistency) covers the trajectory up to the
/// failure only: what came after is dead reckoning, not the system's result.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/eval/stamped_pose.hpp>
#include <fire_livwo/fusion/lio_result.hpp>
#ifdef FIRE_LIVWO_HAVE_LIV
#include <fire_livwo/fusion/liv_odometry.hpp>
#endif
#include <fire_livwo/fusion/liw_odometry.hpp>

#include "run_figures.hpp"
#include "run_source.hpp"

namespace fire_livwo::app {

/// When a run counts as failed (see the file comment).
struct FailureCriterion {
  int lost_frames = 20;       ///< frames in a row in the lost state
  double max_sigma_m = 2.0;   ///< position 1σ along the worst axis [m]
  double max_err_m = 5.0;     ///< position error [m] ...
  double max_err_pct = 10.0;  ///< ... and % of the distance travelled
};

/// One frames.csv row.
struct FrameRow {
  double t = 0.0, s = 0.0;
  const char* status = "";
  const char* reason = "";
  const char* tracking = "";
  const char* mode = "";
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< estimated position p_G_I [m]
  Eigen::Vector3d err = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();         ///< per axis of G [m]
  double sigma_max = 0.0;                                  ///< worst axis [m]
  double nees = std::numeric_limits<double>::quiet_NaN();  ///< position NEES (3 DoF)
  /// Attitude error Log(R̂ R_trueᵀ) as a rotation of G, and its 1σ per axis of G (rad).
  Eigen::Vector3d att_err = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d att_sigma = Eigen::Vector3d::Zero();
  double o_g = std::numeric_limits<double>::quiet_NaN(), s_p = 0.0, s_r = 0.0;
  double o_g_threshold = std::numeric_limits<double>::quiet_NaN();  ///< what O_G was compared with
  int d_g = 0, dropped = 0, iterations = 0, converged = 0, map_written = 0;
  Eigen::Matrix<double, 6, 1> weak = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 1> lambda = Eigen::Matrix<double, 6, 1>::Zero();
  double range_m = 0.0;
  double info_weak = 0.0;  ///< information the filter received along weak_p (1/m²)
  std::size_t valid = 0, echoes = 0, downsampled = 0;
  int offered = 0, matched_first = 0, matched = 0;
  double noise_scale = 1.0;
  // Wheel channel (NaN / 0 without one).
  int wheel_used = 0;                                             ///< the twist entered the update
  double wheel_chi2 = std::numeric_limits<double>::quiet_NaN();   ///< its innovation d² (3 DoF)
  double wheel_scale = std::numeric_limits<double>::quiet_NaN();  ///< s_W estimate
  double wheel_scale_sigma = std::numeric_limits<double>::quiet_NaN();  ///< its 1σ
  Eigen::Vector3d lever_arm = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d lever_arm_sigma =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // Velocity (NaN without ground truth) and the radar channels (0 / NaN without them).
  double speed = 0.0;                                             ///< |v_G| estimate [m/s]
  double vel_err = std::numeric_limits<double>::quiet_NaN();      ///< |v̂ − v_true| [m/s]
  double vel_sigma_max = 0.0;                                     ///< worst-axis 1σ of v_G [m/s]
  int doppler_used = 0;                                           ///< Doppler rows in the update
  double doppler_nis = std::numeric_limits<double>::quiet_NaN();  ///< largest scan NIS (3 DoF)
  int radar_matched = 0;                                          ///< radar point-to-plane rows
  // Camera channel (NaN / 0 without one).
  double o_v = std::numeric_limits<double>::quiet_NaN();  ///< O_V of the frame's image (eq. 15)
  int d_v = 0;                                            ///< D_V (eq. 17)
  int d_v_policy = 0;      ///< D_V after the policy's hysteresis (what `full` switches on)
  int camera_used = 0;     ///< the visual update entered
  int camera_patches = 0;  ///< level-0 patches in it
  LioStageTimes timing;
};

/// The headline figures of a run (for the comparison table of `run --modes`).
struct RunScores {
  bool failed = false;
  std::string failure_reason;                                     ///< "" when completed
  double failure_t_s = std::numeric_limits<double>::quiet_NaN();  ///< failure time
  double failure_s_m = std::numeric_limits<double>::quiet_NaN();  ///< path position there
  bool ground_truth = false;                                      ///< error figures exist
  OdometryMetrics metrics;                                        ///< up to the failure
  double within_3sigma_pct = std::numeric_limits<double>::quiet_NaN();
  double nees_mean = std::numeric_limits<double>::quiet_NaN();  ///< position NEES (3 DoF)
  double vel_err_mean_mps = std::numeric_limits<double>::quiet_NaN();
  double frame_ms_median = std::numeric_limits<double>::quiet_NaN();
  double frame_ms_p99 = std::numeric_limits<double>::quiet_NaN();
  double realtime_factor = 0.0;  ///< odometry CPU only
  std::size_t frames = 0;
};

/// Collects the frames of one run and writes its outputs.
class RunRecorder {
 public:
  RunRecorder(const GroundTruth& truth, const FailureCriterion& criterion)
      : truth_(truth), criterion_(criterion) {}

  /// Books one frame's result (State: NavState, LiwState or LivState, instantiated in
  /// run_report.cpp).
  template <class State>
  void record(const OdometryFrameResult<State>& r);

  /// The estimated trajectory (every frame with a new pose).
  const StampedTrajectory& estimate() const { return estimate_; }
  /// True once the failure criterion fired.
  bool failed() const { return failed_; }
  /// Why it fired ("" when it did not).
  const std::string& failure_reason() const { return failure_reason_; }
  /// Frames booked.
  std::size_t frames() const { return frames_; }
  /// CPU time of the last frame [ms].
  double last_frame_ms() const { return frame_ms_.empty() ? 0.0 : frame_ms_.back(); }

  /// Scores the estimate up to the failure (or the end) against the ground truth.
  void evaluate();
  /// The headline figures (after evaluate()).
  RunScores scores() const;

  /// frames.csv.
  void write_frames_csv(const std::string& path) const;
  /// summary.json; `map` figures and timing of the whole run come from the caller, and
  /// `visual_boundaries_json`, `geometric_boundaries_json` (JSON objects, switch_score.hpp; ""
  /// writes null).
  void write_summary_json(const std::string& path, const std::string& mode,
                          const std::string& source, double wall_s, std::size_t map_voxels,
                          std::size_t map_planes, std::size_t map_points,
                          const std::string& visual_boundaries_json = "",
                          const std::string& geometric_boundaries_json = "") const;
  /// The frames as the figures see them (run_figures.hpp), with the failure and AvgErr (after
  /// evaluate()); `o_v_threshold` is the policy's.
  FigureRun figure_run(const std::string& mode, const std::string& source,
                       double o_v_threshold) const;
  /// The figures on stdout.
  void print(const std::string& mode, const std::string& source, const std::string& out,
             bool simulated, double wall_s) const;

 private:
  template <class State>
  void check_failure(const OdometryFrameResult<State>& r, const FrameRow& row);
  void fail(double t, const std::string& why);

  const GroundTruth& truth_;
  FailureCriterion criterion_;
  StampedTrajectory estimate_;
  std::vector<FrameRow> rows_;
  std::vector<double> frame_ms_, prop_ms_, prep_ms_, upd_ms_, map_ms_, matched_, iters_;
  std::size_t frames_ = 0, n_ok_ = 0, n_no_update_ = 0, n_init_ = 0, imu_rejected_ = 0,
              imu_gaps_ = 0, n_lost_ = 0, n_degraded_ = 0, n_tracking_ = 0, n_map_written_ = 0;
  std::size_t lidar_points_ = 0, echoes_ = 0, echo_skipped_ = 0;  // the echo filter's tally
  std::vector<std::size_t> by_reason_ = std::vector<std::size_t>(16, 0);
  int consecutive_lost_ = 0, consecutive_solver_ = 0, times_lost_ = 0;
  bool was_lost_ = false;
  bool failed_ = false;
  std::string failure_reason_;
  double failure_t_ = std::numeric_limits<double>::quiet_NaN();
  double lio_ms_total_ = 0.0, first_t_ = std::numeric_limits<double>::quiet_NaN(), last_t_ = 0.0;
  // Scores (evaluate()).
  OdometryMetrics metrics_;
  std::size_t scored_frames_ = 0, within_3sigma_ = 0, nees_in_bound_ = 0;
  double nees_mean_ = std::numeric_limits<double>::quiet_NaN();
  std::size_t vel_frames_ = 0, nis_frames_ = 0, nis_in_bound_ = 0;
  double vel_err_mean_ = std::numeric_limits<double>::quiet_NaN();
  double vel_err_rms_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace fire_livwo::app
