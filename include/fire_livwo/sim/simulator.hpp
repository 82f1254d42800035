#pragma once
/// @file The simulator: a time-ordered stream of measurements of all five sensors for a
/// scenario, with ground truth. Deterministic for a seed.

#include <limits>
#include <memory>
#include <vector>

#include <fire_livwo/sensors/conditions.hpp>
#include <fire_livwo/sensors/measurement.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smoke_field.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// Which sensors to simulate (all by default).
struct SimulatorOptions {
  bool imu = true;     ///< IMU samples
  bool lidar = true;   ///< LiDAR scans
  bool radar = true;   ///< radar scans
  bool camera = true;  ///< camera frames
  bool wheel = true;   ///< wheel twists
  /// End the stream after this much simulated time [s] (see Simulator::end_time(); the
  /// trajectory, control points and duration() still describe the whole run). ∞: whole run.
  double max_duration_s = std::numeric_limits<double>::infinity();
  /// Begin the stream at this time [s] (benchmarks of a slice; the IMU biases then start from
  /// their initial values there). 0: from the start.
  double start_time_s = 0.0;
};

/// A total-station control point (paper Sec. VI: 20 points along the route).
struct ControlPoint {
  int id = 0;                                     ///< index along the route
  double t = 0.0;                                 ///< time the robot passes it [s]
  double s = 0.0;                                 ///< path position [m]
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< IMU position in G [m]
};

/// Pulls measurements in stamp order (ties: IMU, LiDAR, radar, camera, wheel). A LiDAR scan is
/// stamped with its start and emitted at that position of the stream. Scenario faults apply at
/// a message's stamp (a scan's start): a dropout omits the message, a blackout empties it.
class Simulator {
 public:
  /// Builds world, trajectory and sensor models.
  explicit Simulator(const Scenario& scenario, SimulatorOptions options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// The next measurement; false when the scenario is over.
  bool next(Measurement& m);
  /// Duration of the scenario [s].
  [[nodiscard]] double duration() const;
  /// Time at which the stream ends: min(duration(), options.max_duration_s) [s].
  [[nodiscard]] double end_time() const;
  /// Fraction of the stream (up to end_time()) emitted so far [0..1].
  [[nodiscard]] double progress() const;
  /// The scenario.
  [[nodiscard]] const Scenario& scenario() const;
  /// The world (mesh, clutter, texture).
  [[nodiscard]] const World& world() const;
  /// The ground-truth trajectory.
  [[nodiscard]] const Trajectory& trajectory() const;
  /// The smoke field.
  [[nodiscard]] const SmokeField& smoke() const;
  /// Control points, evenly spaced along the path covered by the stream (the whole path unless
  /// options.max_duration_s cuts it short); the first is at t = 0.
  [[nodiscard]] std::vector<ControlPoint> control_points() const;
  /// Conditions recorded so far (one per LiDAR scan).
  [[nodiscard]] const std::vector<ConditionSample>& conditions() const;
  /// Camera rays cast so far.
  [[nodiscard]] std::size_t camera_rays() const;

 private:
  // The next measurement without the faults; its sensor index (IMU 0 … wheel 4), -1 at the end.
  int next_sensor(Measurement& m);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fire_livwo
