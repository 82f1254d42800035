// The velocity-stage channels per frame: the Doppler channel (front end + gates in prepare(), then
// one iterated update over its rows) on one radar scan of 43 (TI) and 150 (imaging radar in the
// mine) points with 30 % outliers, and the wheel channel (twist selection, gate, NHC rows) — each
// against the baseline of the same iterated update with a channel that adds nothing (the filter's
// own cost), in the same run.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/fusion/doppler_channel.hpp>
#include <fire_livwo/fusion/liw_odometry.hpp>
#include <fire_livwo/fusion/wheel_channel.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

namespace fl = fire_livwo;

namespace {

template <class State>
struct Frame {
  fl::PoseTrack track;
  State x;
  Eigen::Matrix<double, State::kDof, State::kDof> P;
  fl::Frame frame;
  Frame() {
    fl::TrackKnot k;
    k.v_G = fl::Vec3d(1.0, 0.0, 0.0);
    for (int i = 0; i <= 20; ++i) {  // 200 Hz IMU over 0.1 s
      k.t = 0.005 * i;
      k.p_G_I = k.v_G * k.t;
      track.push_back(k);
    }
    x.template get<fl::nav::p_G_I>() = fl::Vec3d(0.1, 0.0, 0.0);
    x.template get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
    P.setIdentity();
    P *= 1e-3;
    frame.t_end = 0.1;
  }
  fl::ChannelContext<State> context() const {
    fl::ChannelContext<State> ctx;
    ctx.frame = &frame;
    ctx.track = &track;
    ctx.x = &x;
    ctx.P = &P;
    return ctx;
  }
};

fl::RadarScan radar_scan(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-1.0, 1.0), el(-0.35, 0.35), wild(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  fl::RadarScan s;
  s.t = 0.06;
  for (int i = 0; i < n; ++i) {
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    fl::RadarPoint p;
    p.p_R = (10.0 * u).cast<float>();
    p.power = 20.0f;
    p.doppler = static_cast<float>(i < 3 * n / 10 ? wild(rng) : -u.x() + noise(rng));
    s.points.push_back(p);
  }
  return s;
}

// A channel that adds nothing: the baseline (the iterated update's own cost).
template <class State>
struct NoRows {
  void accumulate(const State&, int, fl::InformationAccumulator<State>&) {}
};

void BM_DopplerChannelFrame(benchmark::State& state) {
  using State = fl::NavState;
  Frame<State> f;
  f.frame.radar.push_back(radar_scan(static_cast<int>(state.range(0)), 3));
  fl::RadarChannelConfig c;
  auto fe = std::make_shared<fl::RadarFrameProcessor>(c);
  fl::DopplerChannel<State> ch(fe, fl::RadarMounting{});
  ch.set_weight(1.0);
  fl::ChannelReport report;
  for (auto _ : state) {
    f.frame.t_end += 1e-9;  // a new frame: the front end runs again
    fl::IteratedEskf<State> filter(f.x, f.P);
    ch.prepare(f.context(), report);
    benchmark::DoNotOptimize(filter.update(fl::IeskfOptions{4, 1e-3}, ch));
  }
  state.counters["rows"] = static_cast<double>(report.matched_first);
}
BENCHMARK(BM_DopplerChannelFrame)->Arg(43)->Arg(150)->Unit(benchmark::kMicrosecond);

void BM_WheelChannelFrame(benchmark::State& state) {
  using State = fl::LiwState;
  Frame<State> f;
  f.x.get<fl::nav::s_W>()(0) = 1.0;
  for (int i = 0; i <= 6; ++i) {  // 50 Hz twists
    fl::WheelTwist w;
    w.t = 0.02 * i;
    w.v_W = fl::Vec3d(1.0, 0.0, 0.0);
    f.frame.wheel.push_back(w);
  }
  fl::WheelChannel<State> ch(fl::WheelChannelConfig{}, fl::WheelMounting{});
  ch.set_weight(1.0);
  fl::ChannelReport report;
  for (auto _ : state) {
    fl::IteratedEskf<State> filter(f.x, f.P);
    ch.prepare(f.context(), report);
    benchmark::DoNotOptimize(filter.update(fl::IeskfOptions{4, 1e-3}, ch));
  }
}
BENCHMARK(BM_WheelChannelFrame)->Unit(benchmark::kMicrosecond);

template <class State>
void BM_UpdateWithoutRows(benchmark::State& state) {
  Frame<State> f;
  NoRows<State> none;
  for (auto _ : state) {
    fl::IteratedEskf<State> filter(f.x, f.P);
    benchmark::DoNotOptimize(filter.update(fl::IeskfOptions{4, 1e-3}, none));
  }
}
BENCHMARK_TEMPLATE(BM_UpdateWithoutRows, fl::NavState)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_UpdateWithoutRows, fl::LiwState)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
