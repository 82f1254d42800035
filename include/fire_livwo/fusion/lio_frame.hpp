#pragma once
/// @file One odometry frame: a LiDAR scan and the IMU samples that carry the filter to its end
/// (FAST-LIO2's MeasureGroup). Later modalities (radar scans, image, wheel twists) join here.

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>

#include <vector>

namespace fire_livwo {

/// A LiDAR scan with the IMU samples from the previous frame's last one up to the first sample at
/// or after the scan end (so the end state can be interpolated).
struct LioFrame {
  LidarScan scan;              ///< the sweep (stamp = start, per-point offsets)
  double t_end = 0.0;          ///< scan end: start + the largest finite point offset [s]
  std::vector<ImuSample> imu;  ///< IMU samples of this frame, in arrival order
  /// True when an IMU sample at or after t_end arrived, i.e. the IMU covers the whole scan.
  bool imu_covers_end = false;
};

}  // namespace fire_livwo
