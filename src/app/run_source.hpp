#pragma once
/// @file `fire_livwo run`'s data source: a scenario simulated in-process or a bag written by
/// `fire_livwo sim`, with its calibration and (when there is one) the ground truth.

#include <memory>
#include <string>
#include <vector>

#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/eval/stamped_pose.hpp>
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/sensors/calibration.hpp>
#include <fire_livwo/sensors/measurement.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo::app {

/// Ground truth of a run: trajectory, control points and path position s(t).
struct GroundTruth {
  StampedTrajectory poses;
  std::vector<ControlPointRef> control_points;
  std::vector<double> s_m;  ///< cumulative path length at each pose [m]
  /// True with at least two poses.
  bool available() const { return poses.size() >= 2; }
  /// Computes s_m from the poses.
  void finish();
  /// Path position at t [m] (NaN outside the trajectory).
  double s_at(double t) const;
};

/// Where the measurements come from.
class RunSource {
 public:
  /// Opens a scenario (built-in name or YAML file) or a bag (with `calib` or the
  /// calibration.yaml beside it). A simulated scenario runs the sensors the odometry reads:
  /// IMU + LiDAR, and the wheel encoders when `wheel`. Throws CommandError naming the option and
  /// the value.
  static RunSource open(const std::string& scenario, const std::string& bag,
                        const std::string& calib, bool wheel = false);

  /// The next measurement in time order; false at the end.
  bool next(Measurement& m) { return sim_ ? sim_->next(m) : bag_->next(m); }
  /// Fraction of the source read (NaN when unknown).
  double progress(double data_t) const;
  /// True for an in-process simulation.
  bool simulated() const { return sim_ != nullptr; }

  std::string description;  ///< "scenario mine" or "bag FILE"
  Calibration calibration;  ///< sensor calibration
  GroundTruth truth;        ///< empty for a bag without ground_truth.tum beside it
  double duration_s = 0.0;  ///< data span when known (NaN otherwise)

 private:
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<BagReader> bag_;
};

}  // namespace fire_livwo::app
