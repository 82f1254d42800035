// `fire_livwo run`'s data source (see run_source.hpp).
#include "run_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <variant>

#include <fire_livwo/eval/interpolate.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/sim/scenario.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {

namespace fs = std::filesystem;

void GroundTruth::finish() {
  s_m.assign(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    s_m[i] = s_m[i - 1] + (poses[i].p_G_I - poses[i - 1].p_G_I).norm();
  }
}

double GroundTruth::s_at(double t) const {
  if (!available() || !(t >= poses.front().t) || !(t <= poses.back().t)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto hi = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const StampedPose& p, double v) { return p.t < v; });
  const auto i = static_cast<std::size_t>(hi - poses.begin());
  if (i == 0) return 0.0;
  const double a = (t - poses[i - 1].t) / (poses[i].t - poses[i - 1].t);
  return (1.0 - a) * s_m[i - 1] + a * s_m[i];
}

Eigen::Vector3d GroundTruth::velocity_at(double t) const {
  constexpr double kH = 0.01;
  const auto a = interpolate_pose(poses, t - kH);
  const auto b = interpolate_pose(poses, t + kH);
  if (!a || !b) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  return (b->p_G_I - a->p_G_I) / (2.0 * kH);
}

void RunSource::update_preset_radar_report() {
  const SensorBagReport& r = sensor_bag_->report();
  const SensorReport* radar = r.find("radar");
  if (radar == nullptr) return;
  preset_radar_report_.clouds = radar->measurements;
  preset_radar_report_.triggers = r.triggers;
  preset_radar_report_.skipped_no_stamp = radar->zero_stamp + radar->no_trigger;
  preset_radar_report_.skipped_malformed = radar->malformed;
}

bool RunSource::next(Measurement& m) {
  if (sim_) return sim_->next(m);
  if (bag_) return bag_->next(m);
  if (sensor_bag_) {
    const bool more = sensor_bag_->next(m);
    if (!more || m.index() == static_cast<std::size_t>(SensorKind::kRadar)) {
      update_preset_radar_report();
    }
    return more;
  }
  if (!radar_bag_) return false;  // fed from outside (for_preset)
  RadarBagItem item;
  while (radar_bag_->next(item)) {
    if (auto* imu = std::get_if<ImuSample>(&item)) {
      m = *imu;
      return true;
    }
    const auto& cloud = std::get<PointCloudMessage>(item);
    RadarScan scan;
    try {
      decode_radar_cloud(cloud, radar_config->fields, scan,
                         "topic '" + radar_config->bag.radar_topic + "' record time " +
                             std::to_string(cloud.record_time) + " s");
    } catch (const std::invalid_argument& e) {
      if (radar_rejected_++ == 0) radar_problem_ = e.what();
      continue;
    }
    m = std::move(scan);
    return true;
  }
  return false;
}

double RunSource::progress(double data_t) const {
  if (sim_) return sim_->progress();
  return std::isfinite(duration_s) && duration_s > 0.0 ? data_t / duration_s
                                                       : std::numeric_limits<double>::quiet_NaN();
}

namespace {
/// Ground truth beside a bag (ground_truth.tum, control_points.csv, conditions.csv), when there.
void read_truth_beside(const fs::path& bag_path, RunSource& src,
                       std::vector<ConditionSample>& conditions) {
  const fs::path gt_file = bag_path.parent_path() / "ground_truth.tum";
  const fs::path cp_file = bag_path.parent_path() / "control_points.csv";
  const fs::path cond_file = bag_path.parent_path() / "conditions.csv";
  if (fs::is_regular_file(cond_file)) conditions = read_conditions(cond_file.string());
  if (fs::is_regular_file(gt_file)) {
    src.truth.poses = read_tum(gt_file.string());
    if (fs::is_regular_file(cp_file)) {
      src.truth.control_points = read_control_points(cp_file.string());
    }
    if (!src.truth.poses.empty()) src.duration_s = src.truth.poses.back().t;
  }
}
}  // namespace

void RunSource::apply_preset(RunSource& src, const SensorBagConfig& cfg, const std::string& preset,
                             const std::string& calib, const std::string& bag,
                             const std::string& calib_option) {
  fs::path calib_path;
  if (!calib.empty()) {
    calib_path = calib;
  } else if (cfg.calibration == "beside_bag") {
    if (bag.empty()) {
      throw CommandError(preset + ": calibration: beside_bag needs " + calib_option +
                             " FILE.yaml (there is no bag to look beside)",
                         2);
    }
    calib_path = fs::path(bag).parent_path() / "calibration.yaml";
  } else if (!cfg.calibration.empty()) {
    calib_path = fs::path(preset).parent_path() / cfg.calibration;
  }
  if (!calib_path.empty()) {
    if (!fs::is_regular_file(calib_path)) {
      throw CommandError("calibration " + calib_path.string() + " does not exist (give " +
                             calib_option + " FILE.yaml)",
                         2);
    }
    src.calibration = load_calibration(calib_path.string());
  }
  if (cfg.imu && cfg.imu->noise) src.calibration.imu = *cfg.imu->noise;
  if (cfg.radar) {
    RadarConfig rc = cfg.radar->front_end;
    if (rc.has_extrinsic) src.calibration.T_I_R = rc.T_I_R;
    rc.imu = src.calibration.imu;
    if (cfg.radar->odometry_from_preset) src.radar_config = rc;
  }
}

RunSource RunSource::for_preset(const SensorBagConfig& preset, const std::string& preset_path,
                                const std::string& calib, const std::string& calib_option) {
  RunSource src;
  src.duration_s = std::numeric_limits<double>::quiet_NaN();
  apply_preset(src, preset, preset_path, calib, "", calib_option);
  src.description = "live topics (preset " + preset_path + ")";
  src.truth.finish();
  return src;
}

void RunSource::open_preset(RunSource& src, const std::string& bag, const std::string& calib,
                            const std::string& preset) {
  const fs::path bag_path(bag);
  if (!fs::is_regular_file(bag_path)) throw CommandError("--bag " + bag + " does not exist", 2);
  SensorBagConfig cfg;
  try {
    cfg = load_sensor_bag_config(preset);
  } catch (const std::exception& e) {
    throw CommandError(std::string("--config: ") + e.what(), 2);
  }
  apply_preset(src, cfg, preset, calib, bag, "--calib");
  try {
    src.sensor_bag_ = std::make_unique<SensorBagReader>(bag_path.string(), cfg);
  } catch (const std::exception& e) {
    throw CommandError(std::string("--bag: ") + e.what(), 2);
  }
  for (const SensorReport& s : src.sensor_bag_->report().sensors) {
    if (!s.available) {
      std::fprintf(stderr, "warning: %s: sensor '%s' unavailable: topic %s is not in the bag\n",
                   preset.c_str(), s.sensor.c_str(), s.topic.c_str());
    }
  }
  src.description = "bag " + bag_path.string() + " (preset " + preset + ")";
  read_truth_beside(bag_path, src, src.conditions_);
}

RunSource RunSource::open(const std::string& scenario, const std::string& bag,
                          const std::string& calib, SimulatedSensors sensors,
                          const std::string& radar_config, const std::string& preset) {
  RunSource src;
  src.duration_s = std::numeric_limits<double>::quiet_NaN();
  if (!scenario.empty() && !preset.empty()) {
    throw CommandError("--config reads a bag: give --bag, not --scenario", 2);
  }
  if (!preset.empty()) {
    open_preset(src, bag, calib, preset);
  } else if (!scenario.empty()) {
    Scenario sc;
    try {
      sc = resolve_scenario(scenario);
    } catch (const std::exception& e) {
      throw CommandError(std::string("--scenario ") + scenario + ": " + e.what(), 2);
    }
    SimulatorOptions so;
    so.camera = sensors.camera;  // only for the modes that read it (`base`)
    so.radar = sensors.radar;
    so.wheel = sensors.wheel;
    src.sim_ = std::make_unique<Simulator>(sc, so);
    src.calibration = sc.calibration;
    src.description = "scenario " + sc.name;
    src.duration_s = src.sim_->duration();
    constexpr double kGtRateHz = 100.0;
    for (long k = 0;; ++k) {
      const double t = static_cast<double>(k) / kGtRateHz;
      if (t > src.duration_s) break;
      const TrajectoryState x = src.sim_->trajectory().at(t);
      src.truth.poses.push_back(StampedPose{t, x.p_G_I, Eigen::Quaterniond(x.R_G_I)});
    }
    for (const ControlPoint& c : src.sim_->control_points()) {
      src.truth.control_points.push_back(ControlPointRef{c.id, c.t, c.p_G});
    }
  } else if (!radar_config.empty()) {
    if (!fs::is_regular_file(bag)) throw CommandError("--bag " + bag + " does not exist", 2);
    try {
      src.radar_config = load_radar_config(radar_config);
    } catch (const std::exception& e) {
      throw CommandError(std::string("--radar-config: ") + e.what(), 2);
    }
    const RadarConfig& rc = *src.radar_config;
    if (!rc.has_extrinsic) {
      throw CommandError("--radar-config " + radar_config +
                             ": no 'extrinsic' section (R_I_R, p_I_R_m): the odometry needs the "
                             "radar's mounting",
                         2);
    }
    if (rc.bag.imu_topic.empty()) {
      throw CommandError("--radar-config " + radar_config +
                             ": key 'bag.imu_topic' is empty: the odometry needs the IMU",
                         2);
    }
    src.calibration.T_I_R = rc.T_I_R;
    src.calibration.imu = rc.imu;
    try {
      src.radar_bag_ = std::make_unique<RadarBagReader>(bag, rc.bag);
    } catch (const std::exception& e) {
      throw CommandError(std::string("--bag: ") + e.what(), 2);
    }
    src.description = "bag " + bag + " (radar config " + radar_config + ")";
  } else {
    const fs::path bag_path(bag);
    if (!fs::is_regular_file(bag_path)) throw CommandError("--bag " + bag + " does not exist", 2);
    const fs::path calib_path =
        calib.empty() ? bag_path.parent_path() / "calibration.yaml" : fs::path(calib);
    if (!fs::is_regular_file(calib_path)) {
      throw CommandError(
          "calibration " + calib_path.string() + " does not exist (give --calib FILE.yaml)", 2);
    }
    src.calibration = load_calibration(calib_path.string());
    src.bag_ = std::make_unique<BagReader>(bag_path.string());
    src.description = "bag " + bag_path.string();
    read_truth_beside(bag_path, src, src.conditions_);
  }
  src.truth.finish();
  return src;
}

}  // namespace fire_livwo::app
