#pragma once
/// @file One odometry frame: a LiDAR scan, the IMU samples that carry the filter to its end
/// (FAST-LIO2's MeasureGroup) and the radar scans, images and wheel twists stamped within it.
/// FrameAssembler builds them from a time-ordered stream.

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>
#include <fire_livwo/sensors/radar_scan.hpp>
#include <fire_livwo/sensors/wheel_twist.hpp>

#include <vector>

namespace fire_livwo {

/// A LiDAR scan with everything the other sensors measured during it. The frame covers the time
/// window (t_begin, t_end]. Exceptions, all counted in FrameAssemblerStats: a radar scan, image
/// or wheel twist that arrives after the frame holding its stamp was released goes to the next
/// frame (`late_*`), so its stamp may lie at or before that frame's t_begin.
struct Frame {
  LidarScan scan;      ///< the sweep (stamp = start, per-point offsets)
  double t_end = 0.0;  ///< scan end: start + the largest finite point offset [s]
  /// IMU samples from the previous frame's last one up to the first sample at or after t_end
  /// (so the end state can be interpolated), in arrival order; the first frame also holds the
  /// samples before its scan start.
  std::vector<ImuSample> imu;
  /// True when an IMU sample at or after t_end arrived, i.e. the IMU covers the whole scan.
  bool imu_covers_end = false;
  std::vector<RadarScan> radar;  ///< radar scans stamped in (t_begin, t_end], in time order
  std::vector<Image> images;     ///< images stamped in (t_begin, t_end], in time order
  /// Wheel twists stamped in (t_begin, t_end], in time order, followed by the first twist after
  /// t_end when it had arrived at release (for interpolation to t_end; it belongs to the next
  /// frame too). Tell it apart by its stamp: `wheel.back().t > t_end`.
  std::vector<WheelTwist> wheel;
  /// Start of the window: the previous frame's t_end (the largest finite one released so far);
  /// the scan start for the first frame.
  double t_begin = 0.0;
};

}  // namespace fire_livwo
