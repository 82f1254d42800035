/// @file `fire_livwo sim --scenario NAME|FILE.yaml --out DIR [--seed N] [--duration S]`: writes a
/// simulated dataset (docs/simulator.md, docs/file_formats.md):
///   sim.bag             the five sensors as a ROS1 bag (io/bag_io.hpp)
///   ground_truth.tum    IMU-rate poses of I in G
///   control_points.csv  the total-station points (id,t,s,x,y,z)
///   conditions.csv      smoke, richness, slip and LiDAR returns per LiDAR scan
///   calibration.yaml    what a pipeline may know of the rig
///   scenario.yaml       the scenario text (with the seed that was used)
///   overview.png        top view and camera frames clear vs in smoke
/// Progress goes to stderr.

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/sim/overview.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

struct SimOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
};

/// The scenario text as written to scenario.yaml: the original, with the top-level seed line
/// replaced when --seed overrode it (checked by parsing the result).
std::string scenario_text(const Scenario& sc, const std::optional<std::uint64_t>& seed) {
  if (!seed) return sc.yaml;
  const std::string line = "seed: " + std::to_string(*seed) + "  # set by fire_livwo sim --seed";
  const std::regex top_level_seed("^seed:[^\\n]*", std::regex::multiline);
  std::string text =
      std::regex_replace(sc.yaml, top_level_seed, line, std::regex_constants::format_first_only);
  try {
    if (parse_scenario_yaml(text).seed == *seed) return text;
  } catch (const std::exception&) {
  }
  return "# fire_livwo sim ran this scenario with --seed " + std::to_string(*seed) + "\n" + sc.yaml;
}

std::string clock_text(double seconds) {
  char buf[32];
  const long s = std::lround(std::max(0.0, seconds));
  std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  return buf;
}

void run_sim(const SimOptions& o) {
  namespace fs = std::filesystem;
  Scenario sc;
  try {
    sc = resolve_scenario(o.scenario);
  } catch (const std::invalid_argument& e) {
    throw CommandError(e.what(), 2);
  }
  if (o.seed) sc.seed = *o.seed;
  SimulatorOptions so;
  if (o.duration_s) {
    if (!(*o.duration_s > 0.0)) {
      throw CommandError("--duration must be positive, got " + std::to_string(*o.duration_s), 2);
    }
    so.max_duration_s = *o.duration_s;
  }
  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) {
    throw CommandError("--out " + o.out + " cannot be created" + (ec ? ": " + ec.message() : ""),
                       2);
  }
  const auto file = [&](const char* name) { return (dir / name).string(); };

  Simulator sim(sc, so);
  const double end = sim.end_time();
  std::fprintf(stderr, "sim: scenario '%s' (seed %llu): %.1f m, %.1f s simulated of %.1f s\n",
               sc.name.c_str(), static_cast<unsigned long long>(sc.seed), sc.path_length_m(), end,
               sim.duration());

#ifdef FIRE_LIVWO_HAVE_ROSBAG_STORAGE
  auto bag = std::make_unique<BagWriter>(file("sim.bag"));
#else
  std::fprintf(stderr, "sim: warning: built without librosbag-storage, sim.bag is not written\n");
#endif
  std::array<std::size_t, 5> counts{};
  std::size_t lidar_points = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_report = t0;
  int last_percent = -5;
  Measurement m;
  while (sim.next(m)) {
    ++counts[static_cast<std::size_t>(m.index())];
    if (const auto* scan = std::get_if<LidarScan>(&m)) lidar_points += scan->points.size();
#ifdef FIRE_LIVWO_HAVE_ROSBAG_STORAGE
    bag->write(m);
#endif
    const auto now = std::chrono::steady_clock::now();
    const int percent = static_cast<int>(100.0 * sim.progress());
    if (percent >= last_percent + 5 || now - last_report > std::chrono::seconds(15)) {
      const double wall = std::chrono::duration<double>(now - t0).count();
      const double simulated = stamp_of(m);
      const double rate = wall > 0.0 ? simulated / wall : 0.0;
      std::fprintf(stderr, "sim: %3d%%  %7.1f / %.1f s simulated  %5.2fx real time  ETA %s\n",
                   percent, simulated, end, rate,
                   rate > 0.0 ? clock_text((end - simulated) / rate).c_str() : "?");
      last_percent = percent - percent % 5;
      last_report = now;
    }
  }
#ifdef FIRE_LIVWO_HAVE_ROSBAG_STORAGE
  bag->close();
  bag.reset();
#endif
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Ground truth at the IMU rate (the stamps of the IMU samples).
  StampedTrajectory gt;
  const Trajectory& traj = sim.trajectory();
  const double rate = sc.imu.rate_hz;
  for (long k = 0; static_cast<double>(k) / rate <= end + 1e-9; ++k) {
    const double t = static_cast<double>(k) / rate;
    const TrajectoryState x = traj.at(t);
    StampedPose p;
    p.t = t;
    p.p_G_I = x.p_G_I;
    p.q_G_I = Eigen::Quaterniond(x.R_G_I).normalized();
    gt.push_back(p);
  }
  write_tum(file("ground_truth.tum"), gt);

  std::vector<ControlPointRef> cps;
  std::vector<double> cp_s;
  for (const ControlPoint& c : sim.control_points()) {
    ControlPointRef r;
    r.id = c.id;
    r.t = c.t;
    r.p_G = c.p_G;
    cps.push_back(r);
    cp_s.push_back(c.s);
  }
  write_control_points(file("control_points.csv"), cps, cp_s);
  write_conditions(file("conditions.csv"), sim.conditions());
  save_calibration(file("calibration.yaml"), sc.calibration);
  {
    std::ofstream out(file("scenario.yaml"), std::ios::binary);
    out << scenario_text(sc, o.seed);
    if (!out) throw std::runtime_error("cannot write " + file("scenario.yaml"));
  }
  write_overview_png(file("overview.png"), sim);

  std::printf("wrote %s\n", dir.string().c_str());
#ifdef FIRE_LIVWO_HAVE_ROSBAG_STORAGE
  std::printf(
      "  sim.bag             %zu IMU, %zu LiDAR (%zu points), %zu radar, %zu camera, %zu wheel; "
      "%.1f MB\n",
      counts[0], counts[1], lidar_points, counts[2], counts[3], counts[4],
      static_cast<double>(fs::file_size(dir / "sim.bag")) / 1e6);
#endif
  std::printf("  ground_truth.tum    %zu poses (%.0f Hz)\n", gt.size(), rate);
  std::printf("  control_points.csv  %zu points\n", cps.size());
  std::printf("  conditions.csv      %zu rows\n", sim.conditions().size());
  std::printf("  calibration.yaml, scenario.yaml, overview.png\n");
  std::printf("simulated %.1f s in %.1f s (%.2fx real time)\n", end, wall,
              wall > 0.0 ? end / wall : 0.0);
}

void add(CLI::App& sub) {
  auto o = std::make_shared<SimOptions>();
  sub.add_option("--scenario", o->scenario,
                 "built-in scenario (mine, corridor, smoke, room) or a scenario YAML file")
      ->required();
  sub.add_option("--out", o->out, "output folder (created if missing; files are replaced)")
      ->required();
  sub.add_option("--seed", o->seed, "random seed, overriding the scenario's");
  sub.add_option("--duration", o->duration_s, "simulate only the first S seconds [s]");
  sub.callback([o] { run_sim(*o); });
}

const CommandRegistrar kRegistrar{"sim", "write a simulated dataset (ROS1 bag + ground truth)",
                                  &add};

}  // namespace
}  // namespace fire_livwo::app
