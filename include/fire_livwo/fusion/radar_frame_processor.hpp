#pragma once
/// @file The radar front end of one odometry frame, shared by the two radar channels: every radar
/// scan of the frame filtered (range / FOV / power, radar_scan_filter.hpp), its ego velocity
/// estimated (RANSAC + LS, the static inliers flagged) and its timing against the frame end taken
/// from the pose track. The Doppler channel (velocity stage) and the radar point-to-plane channel
/// (geometric stage) both read it; the first to ask processes the frame, the second gets the same
/// result (the frame is identified by its address and end time, which strictly increases).

#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/fusion/frame.hpp>
#include <fire_livwo/fusion/radar_channel_config.hpp>
#include <fire_livwo/radar/radar_front_end.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace fire_livwo {

/// One processed radar scan of a frame.
struct ProcessedRadarScan {
  double t = 0.0;              ///< stamp on the IMU clock (time_offset_s applied) [s]
  RadarFrontEndOutput output;  ///< filtered points, ego velocity (inlier flags), filter counts
  StampMotion timing;          ///< motion between t and the frame end (pose track)
  Pose T_end_t;                ///< body pose at t in the body frame at the frame end (undistortion)
};

/// What the radar front end saw over a run.
struct RadarFrontEndStats {
  std::size_t scans = 0;             ///< radar scans processed
  std::size_t non_finite_stamp = 0;  ///< scans whose stamp was not finite (skipped)
  std::size_t moving = 0;            ///< ego velocity estimated (kOk)
  std::size_t zero_velocity = 0;     ///< standing still detected
  std::size_t rejected = 0;          ///< no usable ego velocity (too few points, no consensus, ...)
  std::size_t outliers = 0;          ///< points the ego velocity flagged non-static (dropped)
  RadarFilterCounts filter;          ///< what the scan filter dropped
};

/// Processes each frame's radar scans once; see the file comment.
class RadarFrameProcessor {
 public:
  /// @param config validated by the caller (RadarChannelConfig::validate)
  explicit RadarFrameProcessor(const RadarChannelConfig& config)
      : config_(config), front_end_(mapping(config), config.filter, config.ego_velocity) {}

  /// The frame's processed scans (cached for the same frame).
  const std::vector<ProcessedRadarScan>& process(const Frame& frame, const PoseTrack& track) {
    if (&frame == frame_ && frame.t_end == t_end_) return scans_;
    frame_ = &frame;
    t_end_ = frame.t_end;
    scans_.clear();
    if (track.empty()) return scans_;
    const Pose T_G_end = track.pose_at(frame.t_end);
    const Pose T_end_G = T_G_end.inverse();
    for (const RadarScan& scan : frame.radar) {
      const double t = scan.t + config_.time_offset_s;
      if (!std::isfinite(t)) {
        ++stats_.non_finite_stamp;
        continue;
      }
      ProcessedRadarScan& s = scans_.emplace_back();
      s.t = t;
      front_end_.process(scan, s.output);
      s.timing = stamp_motion(track, t, frame.t_end);
      s.T_end_t = T_end_G * track.pose_at(t);
      ++stats_.scans;
      stats_.filter += s.output.counts;
      const EgoVelocityResult& ego = s.output.ego;
      if (ego.status == EgoVelocityStatus::kOk) {
        ++stats_.moving;
        stats_.outliers += ego.points - ego.inliers;
      } else if (ego.zero_velocity()) {
        ++stats_.zero_velocity;
        stats_.outliers += ego.points - ego.inliers;
      } else {
        ++stats_.rejected;
      }
    }
    return scans_;
  }

  /// Counts over the run.
  const RadarFrontEndStats& stats() const { return stats_; }
  /// The configuration in use.
  const RadarChannelConfig& config() const { return config_; }

 private:
  static RadarFieldMapping mapping(const RadarChannelConfig& c) {
    RadarFieldMapping m;  // the scans arrive decoded: only "is there a power value" matters
    m.power = c.use_power ? "power" : "";
    return m;
  }

  RadarChannelConfig config_;
  RadarFrontEnd front_end_;
  const Frame* frame_ = nullptr;
  double t_end_ = std::nan("");
  std::vector<ProcessedRadarScan> scans_;
  RadarFrontEndStats stats_;
};

}  // namespace fire_livwo
