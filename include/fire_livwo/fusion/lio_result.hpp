#pragma once
/// @file What LioOdometry reports for every frame: status (with the reason when there was no
/// update), pose and covariance, point counts, the update result (whose information matrix the
/// geometric degeneracy detector reads) and per-stage timing.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>

#include <Eigen/Core>
#include <cstddef>

namespace fire_livwo {

/// Outcome class of one frame.
enum class LioStatus {
  kInitialising,    ///< the static IMU initialisation is not done yet; nothing estimated
  kMapInitialised,  ///< first frame after initialisation: the map was built at the start pose
  kOk,              ///< propagated and updated with the LiDAR
  kNoUpdate,        ///< no LiDAR update (see LioNoUpdateReason); the state is only predicted
};

/// Why a frame gave no update.
enum class LioNoUpdateReason {
  kNone,               ///< there was an update (or initialisation)
  kEmptyScan,          ///< the scan holds no usable point
  kTooSparse,          ///< fewer valid points than min_scan_points
  kTooFewMatches,      ///< fewer plane matches than min_matched_points
  kStampBackwards,     ///< the scan ends before the filter time (nothing done, state untouched)
  kImuMissing,         ///< the IMU does not cover the scan (nothing done, state untouched)
  kSolverFailed,       ///< the normal equations were singular / non-finite (state kept)
  kPropagationFailed,  ///< the IMU propagation refused every step (state kept)
};

/// Readable name of a status ("ok", "no-update", ...).
inline const char* to_string(LioStatus s) {
  switch (s) {
    case LioStatus::kInitialising:
      return "initialising";
    case LioStatus::kMapInitialised:
      return "map-initialised";
    case LioStatus::kOk:
      return "ok";
    case LioStatus::kNoUpdate:
      return "no-update";
  }
  return "?";
}

/// Readable name of a no-update reason ("empty-scan", ...).
inline const char* to_string(LioNoUpdateReason r) {
  switch (r) {
    case LioNoUpdateReason::kNone:
      return "none";
    case LioNoUpdateReason::kEmptyScan:
      return "empty-scan";
    case LioNoUpdateReason::kTooSparse:
      return "too-sparse";
    case LioNoUpdateReason::kTooFewMatches:
      return "too-few-matches";
    case LioNoUpdateReason::kStampBackwards:
      return "stamp-backwards";
    case LioNoUpdateReason::kImuMissing:
      return "imu-missing";
    case LioNoUpdateReason::kSolverFailed:
      return "solver-failed";
    case LioNoUpdateReason::kPropagationFailed:
      return "propagation-failed";
  }
  return "?";
}

/// Point counts of one frame.
struct LioPointCounts {
  std::size_t points_in = 0;           ///< points in the scan
  std::size_t dropped_non_finite = 0;  ///< NaN/Inf position or time offset
  std::size_t dropped_range = 0;       ///< zero range / blind zone (< min_range_m) or > max_range_m
  std::size_t dropped_intensity = 0;   ///< intensity below min_intensity
  std::size_t valid = 0;               ///< points that passed the filters
  std::size_t downsampled = 0;         ///< after the voxel grid
  std::size_t update_points = 0;       ///< offered to the update (after max_update_points)
  int matched = 0;                     ///< plane matches at the last iteration
  std::size_t map_inserted = 0;        ///< points stored in the map
};

/// CPU time of each stage on the calling thread [ms] (independent of other load on the machine).
struct LioStageTimes {
  double propagate_ms = 0.0;   ///< IMU forward propagation to the scan end
  double undistort_ms = 0.0;   ///< filtering + backward propagation of the points
  double downsample_ms = 0.0;  ///< voxel grid
  double update_ms = 0.0;      ///< iterated update with re-association
  double map_ms = 0.0;         ///< map insertion and sliding window
  double total_ms = 0.0;       ///< the whole frame
};

/// Result of LioOdometry::process().
struct LioFrameResult {
  LioStatus status = LioStatus::kInitialising;          ///< what happened
  LioNoUpdateReason reason = LioNoUpdateReason::kNone;  ///< why no update, if none
  double t = 0.0;                                       ///< state time = scan end [s]
  Pose T_G_I;                                           ///< body pose at t
  NavState state;                                       ///< full state at t
  Eigen::Matrix<double, NavState::kDof, NavState::kDof> covariance =
      Eigen::Matrix<double, NavState::kDof, NavState::kDof>::Zero();  ///< error-state covariance
  UpdateResult<NavState::kDof> update;  ///< iterations, convergence, counts, information
  LioPointCounts counts;                ///< points in / dropped / used
  LioStageTimes timing;                 ///< per-stage time [ms]
  PropagationReport propagation;        ///< IMU steps, gaps
  int imu_rejected = 0;                 ///< IMU samples of this frame refused (NaN, stamp back)
  bool imu_gap = false;                 ///< an IMU interval exceeded imu_max_gap_s

  /// True when the state is estimated (initialised and not before the first frame).
  bool has_pose() const { return status != LioStatus::kInitialising; }
  /// True when the LiDAR updated the state.
  bool updated() const { return status == LioStatus::kOk; }
};

}  // namespace fire_livwo
