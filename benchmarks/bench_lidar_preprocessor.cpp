// The LiDAR channel's point filters per scan (LidarPreprocessor::filter) on 10 Hz Livox-AVIA-like
// scans (10 000 points) of the simulated `mine`, with the smoke-echo filter on and off (the
// baseline, same scans): in Tunnel1's dense smoke (t = 30–40 s: a third of the near points are
// echoes) and in clear air (t = 400–410 s). Counters: echoes dropped and points kept per scan.
#include <benchmark/benchmark.h>

#include <vector>

#include <fire_livwo/fusion/lidar_preprocessor.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

std::vector<LidarScan> scans_between(double t0, double t1) {
  SimulatorOptions opt;
  opt.imu = opt.radar = opt.camera = opt.wheel = false;
  opt.start_time_s = t0;
  opt.max_duration_s = t1;
  Simulator sim(resolve_scenario("mine"), opt);
  std::vector<LidarScan> scans;
  Measurement m;
  while (sim.next(m)) {
    if (auto* s = std::get_if<LidarScan>(&m)) scans.push_back(std::move(*s));
  }
  return scans;
}

const std::vector<LidarScan>& smoke_scans() {
  static const std::vector<LidarScan> s = scans_between(30.0, 40.0);
  return s;
}
const std::vector<LidarScan>& clear_scans() {
  static const std::vector<LidarScan> s = scans_between(400.0, 410.0);
  return s;
}

void run(benchmark::State& state, const std::vector<LidarScan>& scans) {
  LidarChannelConfig config;
  config.echo_filter.enabled = state.range(0) != 0;
  LidarPreprocessor pre(config, Pose{});
  LidarPointCounts counts;
  std::size_t i = 0, echoes = 0, kept = 0, n = 0;
  for (auto _ : state) {
    counts = LidarPointCounts{};
    pre.filter(scans[i], counts);
    benchmark::DoNotOptimize(pre.valid_points_L().data());
    echoes += counts.dropped_echo;
    kept += counts.valid;
    ++n;
    i = (i + 1) % scans.size();
  }
  state.counters["echoes_per_scan"] = static_cast<double>(echoes) / static_cast<double>(n);
  state.counters["kept_per_scan"] = static_cast<double>(kept) / static_cast<double>(n);
}

void BM_FilterDenseSmoke(benchmark::State& state) { run(state, smoke_scans()); }
void BM_FilterClearAir(benchmark::State& state) { run(state, clear_scans()); }

BENCHMARK(BM_FilterDenseSmoke)
    ->ArgName("echo_filter")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FilterClearAir)->ArgName("echo_filter")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fire_livwo

BENCHMARK_MAIN();
