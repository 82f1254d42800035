// The simulator against real time, on the built-in `mine` scenario (run it on one core:
// `taskset -c 0 bench_sim`).
//
//  - BM_MineStream/<slice>: the full time-ordered stream of all five sensors (the Simulator, as
//    `fire_livwo sim` and `fire_livwo run --scenario mine` use it) over a fixed 60 s slice of
//    simulated time; the counter `x_realtime` is simulated seconds per wall-clock second.
//    Slices (the stream starts where the slice starts): 0 = t 0–60 s (standing, then Tunnel1's
//    smoke zone), 1 = t 300–360 s (Tunnel2/Tunnel3), 2 = t 800–860 s (Tunnel3).
//    `x_realtime_cpu` is the same per second of this process's CPU time.
//  - BM_Lidar / BM_Camera / BM_Radar / BM_Imu / BM_Wheel: one measurement of one sensor at poses
//    spread over the whole route (every 7 s); the per-sensor cost. `share_of_realtime` = cost of
//    one measurement × the sensor's rate: the fraction of one core that sensor needs to keep up
//    with real time (the shares add up to 1 / real-time ratio). BM_Camera reports the ray
//    caster's `rays_per_s`, BM_Lidar its `beams_per_s`.
//  - BM_WorldBuild: building the mine mesh and the embree scene (a one-off cost per run).
#include <benchmark/benchmark.h>

#include <ctime>
#include <vector>

#include <fire_livwo/sim/camera_model.hpp>
#include <fire_livwo/sim/imu_model.hpp>
#include <fire_livwo/sim/lidar_model.hpp>
#include <fire_livwo/sim/radar_model.hpp>
#include <fire_livwo/sim/simulator.hpp>
#include <fire_livwo/sim/wheel_model.hpp>

namespace fl = fire_livwo;

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The mine scenario, its world and trajectory, built once for the per-sensor benchmarks.
struct Mine {
  fl::Scenario sc = fl::resolve_scenario("mine");
  fl::Trajectory traj{sc};
  fl::World world{sc};
  fl::SmokeField smoke{sc.smoke};
  std::vector<double> times;  // sample times along the whole route
  Mine() {
    for (double t = 0.0; t < traj.duration() - 0.2; t += 7.0) times.push_back(t);
  }
  static const Mine& get() {
    static const Mine m;
    return m;
  }
};

void BM_MineStream(benchmark::State& state) {
  const double starts[] = {0.0, 300.0, 800.0};
  const double t_begin = starts[state.range(0)];
  const double slice = 60.0;
  const fl::Scenario sc = fl::resolve_scenario("mine");
  double simulated = 0.0, cpu = 0.0;
  std::size_t messages = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fl::SimulatorOptions opt;
    opt.start_time_s = t_begin;
    opt.max_duration_s = t_begin + slice;
    fl::Simulator sim(sc, opt);  // world build excluded (BM_WorldBuild)
    state.ResumeTiming();
    const double c0 = cpu_seconds();
    fl::Measurement m;
    while (sim.next(m)) {
      ++messages;
      benchmark::DoNotOptimize(m);
    }
    cpu += cpu_seconds() - c0;
    simulated += sim.end_time() - t_begin;
  }
  // Simulated seconds per second: of wall-clock time, and of this process's CPU time (the
  // figure that does not depend on what else the machine runs).
  state.counters["x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["x_realtime_cpu"] = simulated / cpu;
  state.counters["msgs_per_s"] =
      benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MineStream)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

void BM_Lidar(benchmark::State& state) {
  const Mine& mine = Mine::get();
  fl::LidarSimulator lidar(mine.sc, mine.world, mine.smoke, mine.traj.centre_line());
  const auto pose = [&mine](double t) { return mine.traj.at(t); };
  std::size_t i = 0, beams = 0;
  for (auto _ : state) {
    fl::LidarScanStats st;
    const double t = mine.times[i++ % mine.times.size()];
    benchmark::DoNotOptimize(lidar.scan(t, pose, &st));
    beams += static_cast<std::size_t>(st.beams);
  }
  state.counters["beams_per_s"] =
      benchmark::Counter(static_cast<double>(beams), benchmark::Counter::kIsRate);
  state.counters["share_of_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / mine.sc.lidar.rate_hz,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Lidar)->Unit(benchmark::kMillisecond);

void BM_Camera(benchmark::State& state) {
  const Mine& mine = Mine::get();
  fl::CameraSimulator cam(mine.sc, mine.world, mine.smoke, mine.traj.centre_line());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cam.render(mine.traj.at(mine.times[i++ % mine.times.size()])));
  }
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(cam.rays_cast()), benchmark::Counter::kIsRate);
  state.counters["share_of_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / mine.sc.camera.rate_hz,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Camera)->Unit(benchmark::kMillisecond);

void BM_Radar(benchmark::State& state) {
  const Mine& mine = Mine::get();
  fl::RadarSimulator radar(mine.sc, mine.world);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(radar.scan(mine.traj.at(mine.times[i++ % mine.times.size()])));
  }
  state.counters["share_of_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / mine.sc.radar.rate_hz,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Radar)->Unit(benchmark::kMillisecond);

void BM_Imu(benchmark::State& state) {
  const Mine& mine = Mine::get();
  fl::ImuSimulator imu(mine.sc);
  double t = 0.0;
  const double dt = 1.0 / mine.sc.imu.rate_hz;
  for (auto _ : state) {
    benchmark::DoNotOptimize(imu.sample(mine.traj.at(t)));  // includes the trajectory query
    t += dt;
    if (t > mine.traj.duration()) t = 0.0, imu = fl::ImuSimulator(mine.sc);
  }
  state.counters["share_of_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / mine.sc.imu.rate_hz,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Imu)->Unit(benchmark::kMicrosecond);

void BM_Wheel(benchmark::State& state) {
  const Mine& mine = Mine::get();
  fl::WheelSimulator wheel(mine.sc);
  double t = 0.0;
  const double dt = 1.0 / mine.sc.wheel.rate_hz;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wheel.measure(mine.traj.at(t)));
    t += dt;
    if (t > mine.traj.duration()) t = 0.0;
  }
  state.counters["share_of_realtime"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / mine.sc.wheel.rate_hz,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Wheel)->Unit(benchmark::kMicrosecond);

void BM_WorldBuild(benchmark::State& state) {
  const fl::Scenario sc = fl::resolve_scenario("mine");
  for (auto _ : state) {
    fl::World world(sc);
    benchmark::DoNotOptimize(world.mesh().triangles.size());
  }
}
BENCHMARK(BM_WorldBuild)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
