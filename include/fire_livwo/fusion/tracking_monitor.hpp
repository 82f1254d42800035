#pragma once
/// @file Tracking health of the odometry: {tracking, degraded, lost} with recovery (DESIGN.md,
/// "an honest estimator"). Pure: it sees one verdict per frame.
///   tracking  the last frame's update was usable (converged, consistent, enough matches) and
///             constrained every direction;
///   degraded  usable, but some directions were projected out (the degeneracy-aware update) or
///             the geometric detector flagged D_G;
///   lost      no usable update for `lost_after_frames` frames in a row, or a divergence (a bias
///             beyond its plausible range). While lost the odometry writes nothing into the map,
///             widens its association and needs `recover_after_frames` usable updates in a row
///             to track again.

#include <fire_livwo/core/detail/require.hpp>

#include <cmath>
#include <string>

namespace fire_livwo {

/// Health of the odometry.
enum class TrackingState { kTracking = 0, kDegraded = 1, kLost = 2 };

/// Readable name ("tracking", "degraded", "lost").
inline const char* to_string(TrackingState s) {
  switch (s) {
    case TrackingState::kTracking:
      return "tracking";
    case TrackingState::kDegraded:
      return "degraded";
    case TrackingState::kLost:
      return "lost";
  }
  return "?";
}

/// Settings of the health monitor; keys under `tracking.` in docs/lio.md.
struct TrackingConfig {
  int lost_after_frames = 10;        ///< K: frames without a usable update before "lost"
  int recover_after_frames = 3;      ///< usable updates in a row that end "lost"
  double max_acc_bias_m_s2 = 0.5;    ///< |b_a| beyond this is a divergence (m/s²)
  double max_gyro_bias_rad_s = 0.1;  ///< |b_g| beyond this is a divergence (rad/s)
  /// On entering "lost" the pose covariance grows by these (1σ) so the widened association can
  /// find the map again: attitude (rad), position (m).
  double lost_inflate_attitude_rad = 0.02;
  double lost_inflate_position_m = 0.3;  ///< see lost_inflate_attitude_rad (m)
  /// A frame whose only update is the velocity stage (Doppler, wheel) counts as usable —
  /// degraded, not lost, and its pose goes into the map. For odometries whose only geometric
  /// sensor is the radar (`rio`): its sparse points match planes only now and then, the Doppler
  /// bounds the drift in between, and the map must grow for the radar geometry ever to match.
  /// False (LiDAR odometries): a pose without a geometric anchor never writes the map.
  bool velocity_only_usable = false;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "TrackingConfig";
    detail::require(lost_after_frames >= 1, kOwner, "lost_after_frames", lost_after_frames,
                    "must be >= 1");
    detail::require(recover_after_frames >= 1, kOwner, "recover_after_frames", recover_after_frames,
                    "must be >= 1");
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    detail::require(positive(max_acc_bias_m_s2), kOwner, "max_acc_bias_m_s2", max_acc_bias_m_s2,
                    "must be finite and > 0");
    detail::require(positive(max_gyro_bias_rad_s), kOwner, "max_gyro_bias_rad_s",
                    max_gyro_bias_rad_s, "must be finite and > 0");
    detail::require(std::isfinite(lost_inflate_attitude_rad) && lost_inflate_attitude_rad >= 0.0,
                    kOwner, "lost_inflate_attitude_rad", lost_inflate_attitude_rad,
                    "must be finite and >= 0");
    detail::require(std::isfinite(lost_inflate_position_m) && lost_inflate_position_m >= 0.0,
                    kOwner, "lost_inflate_position_m", lost_inflate_position_m,
                    "must be finite and >= 0");
  }
};

/// One frame's verdict, as the odometry sees it.
struct FrameVerdict {
  bool usable_update = false;  ///< updated, converged, consistent, enough matches
  bool degenerate = false;     ///< directions projected out, or D_G
  bool diverged = false;       ///< a bias beyond its plausible range
  const char* why = "";        ///< why the update was not usable (for the lost reason)
};

/// The state machine; see the file comment.
class TrackingMonitor {
 public:
  /// Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit TrackingMonitor(const TrackingConfig& config = {}) : config_(config) {
    config_.validate();
  }

  /// Feeds one frame; returns the new state. `entered_lost()` tells whether this frame lost it.
  TrackingState update(const FrameVerdict& v) {
    entered_lost_ = false;
    if (v.usable_update) {
      bad_ = 0;
      ++good_;
    } else {
      good_ = 0;
      ++bad_;
    }
    if (state_ != TrackingState::kLost) {
      if (v.diverged || bad_ >= config_.lost_after_frames) {
        state_ = TrackingState::kLost;
        entered_lost_ = true;
        ++times_lost_;
        reason_ = v.diverged ? std::string("diverged: a bias left its plausible range")
                             : "no usable update for " + std::to_string(bad_) +
                                   " frames (last: " + v.why + ")";
      } else if (v.usable_update) {
        state_ = v.degenerate ? TrackingState::kDegraded : TrackingState::kTracking;
      }
    } else if (!v.diverged && good_ >= config_.recover_after_frames) {
      state_ = v.degenerate ? TrackingState::kDegraded : TrackingState::kTracking;
      ++recoveries_;
    }
    return state_;
  }

  /// Current state.
  TrackingState state() const { return state_; }
  /// True when the last update() moved the state into "lost".
  bool entered_lost() const { return entered_lost_; }
  /// Why the odometry was last lost ("" if never).
  const std::string& lost_reason() const { return reason_; }
  /// Times the odometry became lost.
  int times_lost() const { return times_lost_; }
  /// Times it recovered.
  int recoveries() const { return recoveries_; }
  /// Frames in a row without a usable update.
  int frames_without_update() const { return bad_; }
  /// The configuration in use.
  const TrackingConfig& config() const { return config_; }

 private:
  TrackingConfig config_;
  TrackingState state_ = TrackingState::kTracking;
  int good_ = 0, bad_ = 0, times_lost_ = 0, recoveries_ = 0;
  bool entered_lost_ = false;
  std::string reason_;
};

}  // namespace fire_livwo
