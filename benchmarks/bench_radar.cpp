// Radar front end: ego velocity per scan (RANSAC + least squares) at TI size (43 points) and at
// imaging-radar size (400 points), 30 % outliers; the Doppler factor per point, residual with its
// Jacobian rows vs residual only (the baseline).
#include <fire_livwo/factors/doppler_factor.hpp>
#include <fire_livwo/radar/ego_velocity_estimator.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace fl = fire_livwo;

namespace {

fl::RadarScan scan_of(int n, double outlier_share, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-1.0, 1.0), el(-0.35, 0.35), wild(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, 0.03);
  const Eigen::Vector3d v(1.0, 0.2, -0.1);
  fl::RadarScan s;
  for (int i = 0; i < n; ++i) {
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    fl::RadarPoint p;
    p.p_R = (10.0 * u).cast<float>();
    const bool outlier = i < static_cast<int>(outlier_share * n);
    p.doppler = static_cast<float>(outlier ? wild(rng) : -u.dot(v) + noise(rng));
    s.points.push_back(p);
  }
  return s;
}

void BM_EgoVelocity(benchmark::State& state) {
  const fl::RadarScan s = scan_of(static_cast<int>(state.range(0)), 0.3, 7);
  fl::EgoVelocityEstimator est;
  fl::EgoVelocityResult r;
  for (auto _ : state) {
    est.estimate(s, r);
    benchmark::DoNotOptimize(r.v_R.data());
  }
  state.SetLabel(fl::to_string(r.status));
}
BENCHMARK(BM_EgoVelocity)->Arg(43)->Arg(400)->Unit(benchmark::kMicrosecond);

std::vector<fl::DopplerMeasurement> doppler_points(int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  std::vector<fl::DopplerMeasurement> out(static_cast<std::size_t>(n));
  for (auto& m : out) {
    m.u_R = Eigen::Vector3d(1.0 + c(rng), c(rng), 0.3 * c(rng)).normalized();
    m.range_rate_mps = c(rng);
    m.p_I_R = Eigen::Vector3d(0.03, 0.03, -0.06);
    m.timing.omega_m = Eigen::Vector3d(0.1, -0.2, 0.3);
  }
  return out;
}

void BM_DopplerRows(benchmark::State& state) {
  const auto pts = doppler_points(static_cast<int>(state.range(0)));
  const fl::Mat3d R = fl::so3::Exp(fl::Vec3d(0.1, 0.2, 0.3));
  const fl::Vec3d v(1.0, 0.1, 0.0), bg(0.01, 0.0, 0.0);
  fl::DopplerRows rows;
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& m : pts) {
      fl::doppler_linearize(R, v, bg, fl::Mat3d::Identity(), m, &rows);
      sum += rows.residual + rows.d_r_d_theta(0) + rows.d_r_d_v(0) + rows.d_r_d_bg(0);
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DopplerRows)->Arg(43)->Arg(400);

void BM_DopplerResidualOnly(benchmark::State& state) {
  const auto pts = doppler_points(static_cast<int>(state.range(0)));
  const fl::Mat3d R = fl::so3::Exp(fl::Vec3d(0.1, 0.2, 0.3));
  const fl::Vec3d v(1.0, 0.1, 0.0), bg(0.01, 0.0, 0.0);
  for (auto _ : state) {
    double sum = 0.0;
    for (const auto& m : pts) sum += fl::doppler_linearize(R, v, bg, fl::Mat3d::Identity(), m);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_DopplerResidualOnly)->Arg(43)->Arg(400);

}  // namespace

BENCHMARK_MAIN();
