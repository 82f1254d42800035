#pragma once
/// @file Ground truth of the operating conditions along a run (smoke density, geometric
/// richness, wheel slip), one record per LiDAR scan, so that degeneracy detectors can be scored
/// against the true boundaries. Produced by the simulator (sim/), written and read as
/// conditions.csv (io/csv_io.hpp).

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
};

}  // namespace fire_livwo
