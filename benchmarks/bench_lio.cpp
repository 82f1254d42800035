// One LIO frame on a 10 Hz Livox-AVIA-like scan (10 000 points) of the simulated `mine`
// scenario, after a warm-up of 100 frames; target: median ≤ 5 ms on one core. The argument is
// LioConfig::max_update_points (the default 1800 and half / double of it as a baseline of the
// cost-accuracy trade). Counters: frame median and p99, and the per-stage medians [ms].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

constexpr std::size_t kWarmup = 100;
constexpr std::size_t kMeasured = 250;

struct Recording {
  Scenario scenario;
  std::vector<LioFrame> frames;
  Pose start;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    r.scenario = resolve_scenario("mine");
    SimulatorOptions opt;
    opt.radar = opt.camera = opt.wheel = false;
    Simulator sim(r.scenario, opt);
    const TrajectoryState x0 = sim.trajectory().at(0.0);
    r.start = Pose{x0.R_G_I, x0.p_G_I};
    FrameAssembler assembler;
    Measurement m;
    LioFrame f;
    while (r.frames.size() < kWarmup + kMeasured + 5 && sim.next(m)) {
      assembler.add(std::move(m));
      while (assembler.next(f)) r.frames.push_back(f);
    }
    return r;
  }();
  return rec;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double p99(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(v.size())))];
}

void BM_LioFrame(benchmark::State& state) {
  const Recording& rec = recording();
  const Calibration& cal = rec.scenario.calibration;
  LioConfig config;
  config.imu_noise = cal.imu;
  config.initializer.gravity_m_s2 = cal.gravity_mps2;
  config.lidar.max_update_points = static_cast<int>(state.range(0));
  // Second argument: 1 = degeneracy-aware update (default), 0 = the plain update (baseline).
  config.lidar.degeneracy.enabled = state.range(1) != 0;
  // Third argument: 1 = the planes' fitting error common to their matches too
  // (lidar.map_error_plane_fit), 0 = only per point (the default).
  config.lidar.map_error_plane_fit = state.range(2) != 0;
  LioOdometry lio(config, Pose{cal.T_I_L.linear(), cal.T_I_L.translation()});
  lio.set_initial_pose(rec.start);
  std::size_t i = 0;
  for (; i < kWarmup && i < rec.frames.size(); ++i) lio.process(rec.frames[i]);
  std::vector<double> total, prop, prep, det, upd, map, matched, points;
  int not_ok = 0;
  for (auto _ : state) {
    if (i >= rec.frames.size()) {
      state.SkipWithError("recording exhausted");
      break;
    }
    const LioFrameResult r = lio.process(rec.frames[i++]);
    benchmark::DoNotOptimize(r.T_G_I.p.data());
    not_ok += r.status != LioStatus::kOk;
    total.push_back(r.timing.total_ms);
    prop.push_back(r.timing.propagate_ms);
    prep.push_back(r.timing.prepare_ms);
    det.push_back(r.timing.detect_ms);
    upd.push_back(r.timing.update_ms);
    map.push_back(r.timing.map_ms);
    matched.push_back(r.counts.matched);
    points.push_back(static_cast<double>(r.counts.points_in));
  }
  state.counters["median_ms"] = median(total);
  state.counters["p99_ms"] = p99(total);
  state.counters["propagate_ms"] = median(prop);
  state.counters["prepare_ms"] = median(prep);
  state.counters["detect_ms"] = median(det);
  state.counters["update_ms"] = median(upd);
  state.counters["map_ms"] = median(map);
  state.counters["points_in"] = median(points);
  state.counters["matched"] = median(matched);
  state.counters["frames_not_ok"] = not_ok;
}
BENCHMARK(BM_LioFrame)
    ->ArgNames({"points", "aware", "plane_fit"})
    ->Args({900, 1, 1})
    ->Args({1800, 0, 1})
    ->Args({1800, 1, 0})
    ->Args({1800, 1, 1})
    ->Args({3600, 1, 1})
    ->Iterations(static_cast<benchmark::IterationCount>(kMeasured))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fire_livwo

BENCHMARK_MAIN();
