#pragma once
/// @file 4D radar model (Oculii Eagle-like): sparse detections off walls and clutter in a
/// 120° × 30° field of view, range/angle noise, Doppler as range rate (static point: −u·v_R),
/// power, false alarms and multipath ghosts. Smoke does not affect it.

#include <fire_livwo/sensors/radar_scan.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// Velocity of the radar in its own frame: v_R = R_I_Rᵀ(R_G_Iᵀ v_G + ω_I × p_I_R).
Eigen::Vector3d radar_velocity(const TrajectoryState& x, const Eigen::Isometry3d& T_I_R);

/// Per-scan statistics.
struct RadarScanStats {
  int detections = 0;    ///< true detections
  int false_alarms = 0;  ///< uniformly spread false alarms
  int ghosts = 0;        ///< multipath ghosts (mirror images behind walls)
};

/// Generates radar scans.
class RadarSimulator {
 public:
  /// Uses the scenario's radar model, T_I_R, noise figures and seed.
  RadarSimulator(const Scenario& scenario, const World& world);
  /// The scan at time t from the true state x (the frame is short: one pose).
  RadarScan scan(const TrajectoryState& x, RadarScanStats* stats = nullptr);

 private:
  RadarModel model_;
  Eigen::Isometry3d T_I_R_;
  SensorNoise noise_;
  bool noiseless_;
  const World& world_;
  Random rng_;
};

}  // namespace fire_livwo
