#pragma once
/// @file Frame assembly: turns a time-ordered stream of measurements into Frames, one per LiDAR
/// scan (FrameClock::kLidar) or one per radar scan (FrameClock::kRadar, for the radar–inertial
/// odometry: the frame ends at the radar stamp and holds that scan and an empty LiDAR scan
/// stamped there; LiDAR scans are counted and dropped). A frame's scan is stamped with its
/// start and arrives before the IMU samples that cover it, so it waits until an IMU sample at
/// or after its end arrives (or until the stream ends or the IMU falls `max_wait_s` behind, when
/// it is released flagged as not covered).
///
/// Radar scans, images and wheel twists wait with it: at release a frame takes those stamped in
/// its window (t_begin, t_end] (see Frame). One that arrives after the frame holding its stamp
/// was released goes to the next frame and is counted as late; one stamped at or before the
/// first scan's start precedes every frame and is dropped (counted). A stamp that is not finite,
/// or lies before the previous one of the same sensor, is dropped and counted. IMU samples and
/// LiDAR scans are handled as before: every IMU sample goes to exactly one frame, a scan with a
/// non-finite stamp is released at once (the odometry reports it).

#include <fire_livwo/fusion/frame.hpp>
#include <fire_livwo/fusion/lio_frame.hpp>
#include <fire_livwo/sensors/measurement.hpp>

#include <cstddef>
#include <deque>
#include <limits>

namespace fire_livwo {

/// Which sensor's scans define the frames.
enum class FrameClock {
  kLidar = 0,  ///< one frame per LiDAR scan (every odometry with a LiDAR)
  kRadar = 1   ///< one frame per radar scan, ending at its stamp (radar–inertial odometry)
};

/// Counts of what went through the assembler.
struct FrameAssemblerStats {
  std::size_t imu_samples = 0;   ///< IMU samples received
  std::size_t scans = 0;         ///< scans that open frames (LiDAR; radar under FrameClock::kRadar)
  std::size_t frames = 0;        ///< frames released
  std::size_t uncovered = 0;     ///< frames released without IMU up to their end
  std::size_t radar_scans = 0;   ///< radar scans accepted (attached or waiting)
  std::size_t images = 0;        ///< images accepted
  std::size_t wheel_twists = 0;  ///< wheel twists accepted
  std::size_t late_radar_scans = 0;      ///< accepted after their frame left: in the next one
  std::size_t late_images = 0;           ///< likewise for images
  std::size_t late_wheel_twists = 0;     ///< likewise for wheel twists
  std::size_t dropped_radar_scans = 0;   ///< non-finite stamp or before the previous radar scan
  std::size_t dropped_images = 0;        ///< non-finite stamp or before the previous image
  std::size_t dropped_wheel_twists = 0;  ///< non-finite stamp or before the previous twist
  /// Radar scans, images and wheel twists stamped at or before the first scan's start (no frame
  /// covers them; dropped).
  std::size_t before_first_frame = 0;
  std::size_t ignored_lidar_scans = 0;  ///< LiDAR scans dropped under FrameClock::kRadar
};

namespace detail {

/// Measurements of one sensor waiting for their frame, in stamp order.
template <typename T>
struct SensorQueue {
  std::deque<T> waiting;                                     ///< accepted, not yet in a frame
  double last_t = -std::numeric_limits<double>::infinity();  ///< newest accepted stamp [s]
};

}  // namespace detail

/// Groups IMU samples, radar scans, images and wheel twists with LiDAR scans; see the file
/// comment.
class FrameAssembler {
 public:
  /// @param max_wait_s a scan whose end lies this far (s) behind the newest stamp seen on any
  ///                   sensor is released even without covering IMU (a missing or stalled IMU)
  /// @param clock      which scans define the frames
  /// @throws std::invalid_argument unless max_wait_s is finite and > 0
  explicit FrameAssembler(double max_wait_s = 1.0, FrameClock clock = FrameClock::kLidar);

  /// Adds an IMU sample.
  void add(const ImuSample& s);
  /// Adds a LiDAR scan (copied).
  void add(const LidarScan& scan);
  /// Adds a LiDAR scan (moved).
  void add(LidarScan&& scan);
  /// Adds a radar scan (copied).
  void add(const RadarScan& scan);
  /// Adds a radar scan (moved).
  void add(RadarScan&& scan);
  /// Adds an image (copied).
  void add(const Image& image);
  /// Adds an image (moved).
  void add(Image&& image);
  /// Adds a wheel twist.
  void add(const WheelTwist& twist);
  /// Adds any measurement (dispatches on the sensor).
  void add(Measurement&& m);
  /// Marks the end of the stream: the remaining scans are released.
  void finish() { finished_ = true; }

  /// Releases the next complete frame into `out` (every member is overwritten); false when none
  /// is ready.
  bool next(Frame& out);

  /// Which scans define the frames.
  FrameClock clock() const { return clock_; }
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
  void take_imu(double t_end, bool covered, Frame& out);
  template <typename T>
  bool accept(detail::SensorQueue<T>& q, T&& x, std::size_t& accepted, std::size_t& late,
              std::size_t& dropped);
  template <typename T>
  void take(detail::SensorQueue<T>& q, double t_begin, double t_end, std::vector<T>& out);

  double max_wait_s_;
  FrameClock clock_;
  std::deque<ImuSample> imu_;
  std::deque<Pending> scans_;
  detail::SensorQueue<RadarScan> radar_;
  detail::SensorQueue<Image> images_;
  detail::SensorQueue<WheelTwist> wheel_;
  double newest_stamp_ = -1.0e300;
  double newest_imu_ = -1.0e300;
  bool released_any_ = false;
  double last_end_ = -std::numeric_limits<double>::infinity();  ///< largest finite t_end released
  bool finished_ = false;
  FrameAssemblerStats stats_;
};

}  // namespace fire_livwo
