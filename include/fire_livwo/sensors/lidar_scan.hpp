#pragma once
/// @file One LiDAR sweep: points in the LiDAR frame L, each with its own time offset.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fire_livwo {

/// One LiDAR return, in the LiDAR frame L.
struct LidarPoint {
  Eigen::Vector3f p_L = Eigen::Vector3f::Zero();  ///< position in L [m]
  float intensity = 0.0f;                         ///< return intensity (reflectivity, 0..255)
  float time_offset = 0.0f;  ///< time since the scan start stamp LidarScan::t [s], ≥ 0
  std::uint16_t ring = 0;    ///< laser (line) index that produced the return
  /// Ground truth of simulated data: 0 surface, 1 smoke echo (see docs/file_formats.md); 0 for
  /// recorded data without the field.
  std::uint8_t label = 0;
};

/// A LiDAR sweep. The stamp is the scan *start*; point i was measured at t + points[i].time_offset,
/// so motion distortion is real and must be undone by backward propagation.
struct LidarScan {
  double t = 0.0;                  ///< scan start [s]
  std::vector<LidarPoint> points;  ///< returns in acquisition order
};

}  // namespace fire_livwo
