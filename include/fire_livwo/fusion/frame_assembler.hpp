#pragma once
/// @file Frame assembly: turns a time-ordered stream of measurements into LioFrames, one per
/// LiDAR scan. A scan is stamped with its start and arrives before the IMU samples that cover
/// it, so it waits until an IMU sample at or after its end arrives (or until the stream ends or
/// the IMU falls `max_wait_s` behind, when it is released flagged as not covered).

#include <fire_livwo/fusion/lio_frame.hpp>
#include <fire_livwo/sensors/measurement.hpp>

#include <cstddef>
#include <deque>

namespace fire_livwo {

/// Counts of what went through the assembler.
struct FrameAssemblerStats {
  std::size_t imu_samples = 0;  ///< IMU samples received
  std::size_t scans = 0;        ///< LiDAR scans received
  std::size_t frames = 0;       ///< frames released
  std::size_t uncovered = 0;    ///< frames released without IMU up to their end
  std::size_t other = 0;        ///< measurements of other sensors (not used by LIO)
};

/// Groups IMU samples with LiDAR scans; see the file comment.
class FrameAssembler {
 public:
  /// @param max_wait_s a scan whose end lies this far (s) behind the newest stamp seen on any
  ///                   sensor is released even without covering IMU (a missing or stalled IMU)
  explicit FrameAssembler(double max_wait_s = 1.0);

  /// Adds an IMU sample.
  void add(const ImuSample& s);
  /// Adds a LiDAR scan (copied).
  void add(const LidarScan& scan);
  /// Adds a LiDAR scan (moved).
  void add(LidarScan&& scan);
  /// Adds any measurement; sensors LIO does not use are counted in stats().other.
  void add(Measurement&& m);
  /// Marks the end of the stream: the remaining scans are released.
  void finish() { finished_ = true; }

  /// Releases the next complete frame into `out`; false when none is ready.
  bool next(LioFrame& out);

  /// Scans waiting for IMU.
  std::size_t pending_scans() const { return scans_.size(); }
  /// What went through.
  const FrameAssemblerStats& stats() const { return stats_; }

  /// Scan end: start + the largest finite, non-negative point offset (the start for an empty
  /// scan).
  static double scan_end(const LidarScan& scan);

 private:
  struct Pending {
    LidarScan scan;
    double t_end = 0.0;
  };
  void seen(double t);

  double max_wait_s_;
  std::deque<ImuSample> imu_;
  std::deque<Pending> scans_;
  double newest_stamp_ = -1.0e300;
  double newest_imu_ = -1.0e300;
  bool finished_ = false;
  FrameAssemblerStats stats_;
};

}  // namespace fire_livwo
