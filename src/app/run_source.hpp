#pragma once
/// @file `fire_livwo run`'s data source: a scenario simulated in-process or a bag written by
/// `fire_livwo sim`, with its calibration and (when there is one) the ground truth.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/eval/stamped_pose.hpp>
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/io/sensor_bag_reader.hpp>
#include <fire_livwo/sensors/calibration.hpp>
#include <fire_livwo/sensors/conditions.hpp>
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
  /// Velocity in G at t, a central difference of the poses over ±10 ms [m/s] (NaN outside).
  Eigen::Vector3d velocity_at(double t) const;
};

/// Which sensors a simulated scenario runs besides the IMU and the LiDAR.
struct SimulatedSensors {
  bool wheel = false;   ///< wheel encoders
  bool radar = false;   ///< the 4D radar
  bool camera = false;  ///< the camera (rendering dominates the simulation: only when read)
};

/// Where the measurements come from.
class RunSource {
 public:
  /// Opens a scenario (built-in name or YAML file) or a bag: written by `fire_livwo sim` (with
  /// `calib` or the calibration.yaml beside it), or — with `radar_config` — a driver's radar +
  /// IMU bag read as that file says (topics, field mapping, trigger stamps; the extrinsic and
  /// the IMU noise from its `extrinsic` and `imu` sections), or — with `preset` — any bag read
  /// as the preset says (SensorBagReader; the calibration from `calib`, else the preset's
  /// `calibration`, then the radar's `extrinsic` and the IMU's `noise` from the preset). A
  /// simulated scenario runs the sensors the odometry reads: IMU + LiDAR and those in
  /// `sensors`. Throws CommandError naming the option and the value.
  static RunSource open(const std::string& scenario, const std::string& bag,
                        const std::string& calib, SimulatedSensors sensors = {},
                        const std::string& radar_config = "", const std::string& preset = "");

  /// A source fed from outside (the ROS node, src/ros): the calibration, the radar front end
  /// and the IMU noise of `preset` (loaded from the file `preset_path`) as open() takes them for
  /// `--config`, with `calib` naming the calibration option (e.g. "~calib") in errors; no reader
  /// (next() returns false), no ground truth. A preset whose calibration is `beside_bag` needs
  /// `calib`. Throws CommandError naming the option and the file.
  static RunSource for_preset(const SensorBagConfig& preset, const std::string& preset_path,
                              const std::string& calib, const std::string& calib_option);

  /// The next measurement in time order; false at the end. A driver radar cloud that does not
  /// decode is skipped, counted and its first problem kept (radar_problems()).
  bool next(Measurement& m);
  /// Fraction of the source read (NaN when unknown).
  double progress(double data_t) const;
  /// True for an in-process simulation.
  bool simulated() const { return sim_ != nullptr; }
  /// The ground truth of the conditions (smoke, transmittance, slip per LiDAR scan): the
  /// simulation's so far, or conditions.csv beside a simulator's bag; empty otherwise.
  const std::vector<ConditionSample>& conditions() const {
    return sim_ ? sim_->conditions() : conditions_;
  }

  std::string description;  ///< "scenario mine" or "bag FILE"
  Calibration calibration;  ///< sensor calibration
  GroundTruth truth;        ///< empty for a bag without ground_truth.tum beside it
  double duration_s = 0.0;  ///< data span when known (NaN otherwise)
  /// The radar front-end file, for a driver bag read with one (else nullopt).
  std::optional<RadarConfig> radar_config;

  /// Driver radar clouds skipped because they did not decode.
  std::size_t radar_clouds_rejected() const { return radar_rejected_; }
  /// The driver radar bag's counts (nullptr for other sources; for a preset with a radar, the
  /// radar's counts of the SensorBagReader).
  const RadarBagReport* radar_bag_report() const {
    if (radar_bag_) return &radar_bag_->report();
    return sensor_bag_ && sensor_bag_->report().find("radar") ? &preset_radar_report_ : nullptr;
  }
  /// The preset reader's report (nullptr for other sources).
  const SensorBagReport* sensor_bag_report() const {
    return sensor_bag_ ? &sensor_bag_->report() : nullptr;
  }
  /// The first decode problem of a driver radar cloud ("" when none).
  const std::string& radar_problem() const { return radar_problem_; }

 private:
  std::unique_ptr<Simulator> sim_;
  std::unique_ptr<BagReader> bag_;
  std::unique_ptr<RadarBagReader> radar_bag_;
  std::unique_ptr<SensorBagReader> sensor_bag_;
  RadarBagReport preset_radar_report_;  // the radar's counts of sensor_bag_, as radar_bag_'s
  void update_preset_radar_report();
  static void open_preset(RunSource& src, const std::string& bag, const std::string& calib,
                          const std::string& preset);
  static void apply_preset(RunSource& src, const SensorBagConfig& cfg, const std::string& preset,
                           const std::string& calib, const std::string& bag,
                           const std::string& calib_option);
  std::size_t radar_rejected_ = 0;
  std::string radar_problem_;
  std::vector<ConditionSample> conditions_;  // beside a bag
};

}  // namespace fire_livwo::app
