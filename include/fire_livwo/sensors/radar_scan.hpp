#pragma once
/// @file One 4D radar scan: points with Doppler range rate and power.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace fire_livwo {

/// One radar detection, in the radar frame R.
struct RadarPoint {
  Eigen::Vector3f p_R = Eigen::Vector3f::Zero();  ///< position in R [m]
  /// Doppler as range rate [m/s]: positive when the target recedes, so a static point seen by a
  /// radar moving with velocity v_R gives d = −u·v_R with u = p_R/|p_R| (see docs/conventions.md).
  float doppler = 0.0f;
  float power = 0.0f;  ///< received power / SNR [dB]
  /// Ground truth of simulated data: 0 surface, 2 multipath ghost, 3 false alarm (see
  /// docs/file_formats.md); 0 for recorded data without the field.
  std::uint8_t label = 0;
};

/// A radar scan; all points share the stamp (the frame is short compared with the motion).
struct RadarScan {
  double t = 0.0;                  ///< scan stamp [s]
  std::vector<RadarPoint> points;  ///< detections
};

}  // namespace fire_livwo
