#pragma once
/// @file What the odometry reports for every frame: status (with the reason when there was no
/// update), tracking health, pose and covariance, the detector's O_G / D_G, the mode and the
/// channels' reports, LiDAR point counts, the update result and per-stage timing.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/lidar_preprocessor.hpp>
#include <fire_livwo/fusion/mode_policy.hpp>
#include <fire_livwo/fusion/tracking_monitor.hpp>

#include <array>

#include <Eigen/Core>
#include <cstddef>

namespace fire_livwo {

/// Outcome class of one frame.
enum class LioStatus {
  kInitialising,    ///< the static IMU initialisation is not done yet; nothing estimated
  kMapInitialised,  ///< first frame after initialisation: the map was built at the start pose
  kOk,              ///< propagated and updated (LiDAR, or only the velocity channels: see reason)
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
  kInconsistent,       ///< the residuals contradicted the noise model (χ² check): update rejected
  kNotConverged,       ///< the iterations did not converge: state updated, map not written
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
    case LioNoUpdateReason::kInconsistent:
      return "inconsistent";
    case LioNoUpdateReason::kNotConverged:
      return "not-converged";
  }
  return "?";
}

/// CPU time of each stage on the calling thread [ms] (independent of other load on the machine).
struct LioStageTimes {
  double propagate_ms = 0.0;  ///< IMU forward propagation to the scan end
  double prepare_ms = 0.0;    ///< channels at the predicted state: filters, undistortion,
                              ///< downsampling, association, information blocks
  double detect_ms = 0.0;     ///< detectors and mode policy
  double update_ms = 0.0;     ///< iterated update with re-association
  double map_ms = 0.0;        ///< map insertion and sliding window
  double total_ms = 0.0;      ///< the whole frame
};

/// Result of Odometry::process() for one frame.
template <class State>
struct OdometryFrameResult {
  static constexpr int kDof = State::kDof;
  LioStatus status = LioStatus::kInitialising;          ///< what happened
  LioNoUpdateReason reason = LioNoUpdateReason::kNone;  ///< why no (usable) update, if none
  TrackingState tracking = TrackingState::kTracking;    ///< health after this frame
  double t = 0.0;                                       ///< state time = scan end [s]
  Pose T_G_I;                                           ///< body pose at t
  State state;                                          ///< full state at t
  Eigen::Matrix<double, kDof, kDof> covariance =
      Eigen::Matrix<double, kDof, kDof>::Zero();  ///< error-state covariance
  /// The geometric stage (LiDAR, radar geometry): iterations, convergence, counts, information.
  UpdateResult<kDof> update;
  /// The velocity stage after it (wheel, Doppler; odometry.hpp), when the odometry has one.
  UpdateResult<kDof> velocity_update;
  /// The appearance stage last (camera; odometry.hpp), when the odometry has one.
  UpdateResult<kDof> appearance_update;
  GeometricDegeneracyResult geometric;  ///< O_G, D_G (eqs. 21–23) at the predicted state
  bool geometric_evaluated = false;     ///< a geometric channel had data (else O_G is not set)
  ModeDecision decision;                ///< mode and channel weights in force
  std::array<ChannelReport, kChannelKinds> channels{};  ///< per kind (has_data false if absent)
  LidarPointCounts counts;                              ///< LiDAR points in / dropped / used
  LioStageTimes timing;                                 ///< per-stage time [ms]
  PropagationReport propagation;                        ///< IMU steps, gaps
  int imu_rejected = 0;          ///< IMU samples of this frame refused (NaN, stamp back)
  bool imu_gap = false;          ///< an IMU interval exceeded imu_max_gap_s
  bool usable = false;           ///< converged, consistent update with enough matches
  bool map_written = false;      ///< this frame's points entered the map
  std::size_t map_inserted = 0;  ///< points stored in the map this frame

  /// True when the state is estimated (initialised and not before the first frame).
  bool has_pose() const { return status != LioStatus::kInitialising; }
  /// True when a channel updated the state.
  bool updated() const { return status == LioStatus::kOk; }
  /// The report of one channel kind.
  const ChannelReport& channel(ChannelKind k) const {
    return channels[static_cast<std::size_t>(k)];
  }
};

/// The per-frame result of the LiDAR-inertial odometry on NavState.
using LioFrameResult = OdometryFrameResult<NavState>;

}  // namespace fire_livwo
