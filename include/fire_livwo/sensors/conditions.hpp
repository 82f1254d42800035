#pragma once
/// @file Ground truth of the operating conditions along a run (smoke density, geometric
/// richness, wheel slip), one record per LiDAR scan, so that degeneracy detectors can be scored
/// against the true boundaries. Produced by the simulator (sim/), written and read as
/// conditions.csv (io/csv_io.hpp).

#include <limits>

namespace fire_livwo {

/// Ground truth of the conditions at one LiDAR scan (to score degeneracy detectors).
struct ConditionSample {
  double t = 0.0;           ///< scan start [s]
  double s = 0.0;           ///< path position [m]
  int section = 0;          ///< section index
  double beta_per_m = 0.0;  ///< visible-light scattering coefficient at the robot [1/m]
  double camera_mean_transmittance = 1.0;  ///< of the last camera frame (eq. (15)-like)
  int clutter_10m = 0;                     ///< clutter objects within ±5 m (geometric richness)
  int lidar_wall_returns = 0;              ///< LiDAR returns off surfaces in this scan
  int lidar_smoke_returns = 0;             ///< LiDAR false returns off smoke in this scan
  double wheel_slip = 0.0;                 ///< slip ratio in force
  /// The geometric scores s_p, s_r of eq. (21) of the ideal information of the scans within ±1 m
  /// of path around this one: every beam that hits a surface detectable in clear air, on the
  /// true surface, at the true pose, with the LiDAR's own point-to-plane noise (range and bearing
  /// noise projected on the normal). What the geometry itself constrains, without smoke, map
  /// error or downsampling: the truth a detector's D_G is scored against (NaN: not computed,
  /// e.g. an older conditions.csv).
  double ideal_s_p = std::numeric_limits<double>::quiet_NaN();
  double ideal_s_r = std::numeric_limits<double>::quiet_NaN();  ///< see ideal_s_p
};

}  // namespace fire_livwo
