/// @file `fire_livwo ego-velocity --bag FILE --config FILE.yaml --out FILE.csv`: the radar's ego
/// velocity for every scan of a ROS1 bag (field mapping, scan filter, RANSAC + least squares;
/// radar/radar_front_end.hpp), written as CSV, with a summary on stdout. The tool to check a radar
/// mount and its calibration before any fusion. Keys of the config: docs/radar.md.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/sensor_bag_reader.hpp>
#include <fire_livwo/radar/radar_front_end.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

struct EgoVelocityOptions {
  std::string bag;
  std::string config;
  std::string out;
};

std::string csv_number(double v, const char* fmt = "%.6f") {
  char b[64];
  std::snprintf(b, sizeof(b), fmt, v);
  return b;
}

/// The radar clouds of a bag, read with a radar configuration file (RadarBagReader) or a bag
/// preset (SensorBagReader, its radar only).
class CloudSource {
 public:
  CloudSource(const std::string& bag, const std::string& config) {
    try {
      if (is_sensor_bag_config(config)) {
        SensorBagConfig preset = load_sensor_bag_config(config);
        if (!preset.radar) {
          throw std::invalid_argument(config + ": the preset has no 'sensors.radar' section");
        }
        cfg_ = preset.radar->front_end;
        preset.imu.reset();  // the tool needs the radar only
        preset.lidar.reset();
        preset.camera.reset();
        preset.wheel.reset();
        SensorBagReaderOptions options;
        options.keep_radar_clouds = true;
        preset_ = std::make_unique<SensorBagReader>(bag, std::move(preset), options);
        return;
      }
      cfg_ = load_radar_config(config);
    } catch (const std::invalid_argument& e) {
      throw CommandError(e.what(), 2);
    } catch (const std::runtime_error& e) {
      throw CommandError(e.what(), 2);
    }
    RadarBagOptions bag_options = cfg_.bag;
    bag_options.imu_topic.clear();  // the tool needs the radar only
    radar_ = std::make_unique<RadarBagReader>(bag, bag_options);
  }
  [[nodiscard]] const RadarConfig& config() const { return cfg_; }
  /// The next cloud; nullptr at the end.
  const PointCloudMessage* next() {
    if (preset_) {
      Measurement m;
      while (preset_->next(m)) {
        if (std::holds_alternative<RadarScan>(m)) return &preset_->last_radar_cloud();
      }
      return nullptr;
    }
    while (radar_->next(item_)) {
      if (const auto* cloud = std::get_if<PointCloudMessage>(&item_)) return cloud;
    }
    return nullptr;
  }
  /// The reader's counts, in RadarBagReport's terms.
  [[nodiscard]] RadarBagReport report() const {
    if (radar_) return radar_->report();
    RadarBagReport r;
    const SensorBagReport& p = preset_->report();
    if (const SensorReport* s = p.find("radar")) {
      r.clouds = s->measurements;
      r.skipped_no_stamp = s->zero_stamp + s->no_trigger;
      r.skipped_malformed = s->malformed;
    }
    r.triggers = p.triggers;
    r.problems = p.problems;
    return r;
  }

 private:
  RadarConfig cfg_;
  std::unique_ptr<RadarBagReader> radar_;
  std::unique_ptr<SensorBagReader> preset_;
  RadarBagItem item_;
};

void run_ego_velocity(const EgoVelocityOptions& o) {
  CloudSource reader(o.bag, o.config);
  const RadarConfig& cfg = reader.config();
  RadarFrontEnd front_end(cfg.fields, cfg.filter, cfg.ego_velocity);

  std::ofstream csv(o.out);
  if (!csv) throw CommandError("cannot write --out " + o.out);
  csv << "t,v_x,v_y,v_z,sigma_x,sigma_y,sigma_z,inliers,points,zero_velocity,status\n";

  std::size_t scans = 0, usable = 0, zero = 0, moving = 0, rejected_input = 0;
  double sum_vx = 0.0, seconds = 0.0;
  RadarFilterCounts counts;
  std::string first_input_problem;
  RadarFrontEndOutput out;
  while (const PointCloudMessage* cloud = reader.next()) {
    const std::string what = "topic '" + cfg.bag.radar_topic + "' record time " +
                             csv_number(cloud->record_time, "%.6f") + " s";
    const auto t0 = std::chrono::steady_clock::now();
    try {
      front_end.process(*cloud, out, what);
    } catch (const std::invalid_argument& e) {
      ++rejected_input;
      if (first_input_problem.empty()) first_input_problem = e.what();
      continue;
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++scans;
    counts += out.counts;
    const EgoVelocityResult& r = out.ego;
    const Eigen::Vector3d s = r.sigma();
    if (r.usable()) ++usable;
    if (r.zero_velocity()) ++zero;
    if (r.status == EgoVelocityStatus::kOk) {
      ++moving;
      sum_vx += r.v_R.x();
    }
    const bool have_v = r.usable() || r.status == EgoVelocityStatus::kTooUncertain ||
                        r.status == EgoVelocityStatus::kIllConditioned;
    auto num = [&](double v) { return have_v ? csv_number(v) : std::string("nan"); };
    csv << csv_number(cloud->t, "%.9f") << ',' << num(r.v_R.x()) << ',' << num(r.v_R.y()) << ','
        << num(r.v_R.z()) << ',' << num(s.x()) << ',' << num(s.y()) << ',' << num(s.z()) << ','
        << r.inliers << ',' << r.points << ',' << (r.zero_velocity() ? 1 : 0) << ','
        << to_string(r.status) << '\n';
  }
  csv.flush();
  if (!csv) throw CommandError("cannot write --out " + o.out);

  const RadarBagReport rep = reader.report();
  std::printf("scans           %zu (usable %zu: moving %zu, zero velocity %zu; rejected %zu)\n",
              scans, usable, moving, zero, scans - usable);
  if (moving > 0) {
    std::printf("mean v_x        %+.3f m/s over the moving scans (radar frame)\n",
                sum_vx / static_cast<double>(moving));
  }
  std::printf("points          %zu in, %zu kept (non-finite %zu, range %zu, fov %zu, power %zu)\n",
              counts.input, counts.kept, counts.non_finite, counts.range, counts.fov, counts.power);
  if (scans > 0) {
    std::printf("time            %.3f ms per scan (decode, filter, ego velocity)\n",
                1e3 * seconds / static_cast<double>(scans));
  }
  std::printf("bag             %zu clouds, %zu triggers, %zu without a stamp, %zu malformed\n",
              rep.clouds, rep.triggers, rep.skipped_no_stamp, rep.skipped_malformed);
  for (const auto& p : rep.problems) std::printf("  problem: %s\n", p.c_str());
  if (rejected_input > 0) {
    std::printf("input           %zu clouds rejected; first: %s\n", rejected_input,
                first_input_problem.c_str());
  }
  if (scans == 0) {
    throw CommandError("no radar scan of " + o.bag + " could be processed" +
                       (first_input_problem.empty()
                            ? std::string(" (topic '") + cfg.bag.radar_topic + "')"
                            : ": " + first_input_problem));
  }
}

void add_ego_velocity(CLI::App& sub) {
  auto o = std::make_shared<EgoVelocityOptions>();
  sub.add_option("--bag", o->bag, "ROS1 bag holding the radar's sensor_msgs/PointCloud2")
      ->required();
  sub.add_option("--config", o->config,
                 "radar YAML: topics, field mapping, filter, estimator (docs/radar.md), or a bag "
                 "preset with a radar section (config/presets/*.yaml, docs/bags.md)")
      ->required();
  sub.add_option("--out", o->out,
                 "CSV: t, v_x, v_y, v_z (radar frame, m/s), their sigma, inliers, points, "
                 "zero_velocity, status")
      ->required();
  sub.callback([o] { run_ego_velocity(*o); });
}

const CommandRegistrar kRegistrar{"ego-velocity",
                                  "radar ego velocity per scan of a bag (RANSAC + least squares)",
                                  &add_ego_velocity};

}  // namespace
}  // namespace fire_livwo::app
