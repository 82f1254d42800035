#pragma once
/// @file LiDAR model (Livox AVIA-like): a non-repetitive precessing rosette over a 70.4° × 77.2°
/// field of view, each point taken at its own time from the moving pose, range and bearing noise,
/// and the link budget of lidar_link_budget.hpp: surfaces and smoke range bins (a soft target
/// along the beam) detected against one threshold, reported as first, strongest or dual returns.

#include <functional>

#include <Eigen/Core>

#include <fire_livwo/sensors/lidar_scan.hpp>
#include <fire_livwo/sim/lidar_link_budget.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smoke_field.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// The body pose at a time; the simulator passes the trajectory, tests a fixed pose.
using PoseFunction = std::function<TrajectoryState(double)>;

/// Per-scan statistics (ground truth for detectors and tests).
struct LidarScanStats {
  int beams = 0;          ///< beams emitted
  int wall_returns = 0;   ///< points off surfaces
  int smoke_returns = 0;  ///< points off smoke particles (label 1)
  int lost = 0;           ///< beams with no detectable echo
  /// The scan's ideal geometric information over the body pose error (δθ, δp), as
  /// detect/geometric_hessian.hpp accumulates it: one row per beam whose surface echo would be
  /// detected in clear air (at or beyond the minimum range), on the true surface and normal at
  /// the true pose of its time, weighted as the odometry weighs a LiDAR row: the LiDAR's own
  /// point-to-plane variance σ_r² cos²θ + r² σ_b² sin²θ (θ the incidence angle) plus
  /// LidarModel::ideal_residual_floor_m2 (the odometry's residual floor; without it grazing rows
  /// at millimetres dominate and the score is 4–5× off the detector's scale). Smoke, map error
  /// and downsampling are not in it: ConditionSample::ideal_s_p / ideal_s_r, the truth of the
  /// geometric detector.
  Eigen::Matrix<double, 6, 6> ideal_information = Eigen::Matrix<double, 6, 6>::Zero();
};

/// Generates LiDAR scans.
class LidarSimulator {
 public:
  /// Uses the scenario's LiDAR model, T_I_L, range noise and seed.
  LidarSimulator(const Scenario& scenario, const World& world, const SmokeField& smoke,
                 const CentreLine& line);
  /// The scan starting at t0; `pose` gives the body state at each point's time.
  LidarScan scan(double t0, const PoseFunction& pose, LidarScanStats* stats = nullptr);
  /// Unit direction of beam i of the scan starting at t0, in L (deterministic pattern).
  [[nodiscard]] Eigen::Vector3d beam_direction(double t_abs, int line) const;

 private:
  LidarModel model_;
  Eigen::Isometry3d T_I_L_;
  double range_sigma_;
  double bearing_sigma_;
  LidarLinkBudget budget_;
  bool noiseless_;
  const World& world_;
  const SmokeField& smoke_;
  const CentreLine& line_;
  Random rng_;
  double s_hint_ = 0.0;
};

}  // namespace fire_livwo
