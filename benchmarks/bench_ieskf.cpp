// One iterated update with N scalar residuals touching 6 of the 18 DoF (rotation and position,
// the shape of LiDAR point-to-plane), 5 iterations. Reports ns per residual per iteration.
// Baseline in the same binary: the textbook dense form that stacks the N×18 Jacobian and
// forms HᵀH with dynamic matrices.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/navigation_state.hpp>

#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace fl = fire_livwo;

namespace {

// r = nᵀ(R·p_I + t) − d, whitened by 1/σ: the point-to-plane shape (eq. (5)).
struct PlaneResidual {
  static constexpr int kResidualDim = 1;
  using Components = fl::ComponentList<fl::nav::R_G_I, fl::nav::p_G_I>;
  fl::Vec3d p_I;
  fl::Vec3d n_G;
  double d = 0.0;
  double inv_sigma = 100.0;

  template <class State>
  bool linearize(const State& x, fl::FactorResidual<PlaneResidual>& r,
                 fl::FactorJacobian<PlaneResidual>* J = nullptr) const {
    const fl::Mat3d& R = x.template get<fl::nav::R_G_I>();
    const fl::Vec3d Rp = R * p_I;
    r(0) = inv_sigma * (n_G.dot(Rp + x.template get<fl::nav::p_G_I>()) - d);
    if (J != nullptr) {
      // ∂/∂δθ nᵀR·Exp(δθ)p = −nᵀR[p]× = (p × Rᵀn)ᵀ
      J->template leftCols<3>() = inv_sigma * p_I.cross(R.transpose() * n_G).transpose();
      J->template rightCols<3>() = inv_sigma * n_G.transpose();
    }
    return true;
  }
};

std::vector<PlaneResidual> make_problem(int n, const fl::NavState& truth) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<PlaneResidual> out(static_cast<std::size_t>(n));
  for (auto& f : out) {
    f.p_I = fl::Vec3d(10 * u(rng), 10 * u(rng), 2 * u(rng));
    f.n_G = fl::Vec3d(u(rng), u(rng), u(rng)).normalized();
    const fl::Vec3d p_G = truth.get<fl::nav::R_G_I>() * f.p_I + truth.get<fl::nav::p_G_I>();
    f.d = f.n_G.dot(p_G);
  }
  return out;
}

fl::NavState truth_state() {
  fl::NavState x;
  x.get<fl::nav::R_G_I>() = fl::so3::Exp(fl::Vec3d(0.01, -0.02, 0.03));
  x.get<fl::nav::p_G_I>() = fl::Vec3d(0.05, -0.03, 0.02);
  return x;
}

constexpr int kIterations = 5;

void BM_IeskfUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto factors = make_problem(n, truth_state());
  const fl::NavState x0;
  const fl::NavState::Covariance P0 = fl::NavState::Covariance::Identity() * 1e-2;
  fl::IeskfOptions opt;
  opt.max_iterations = kIterations;
  opt.convergence_threshold = 1e-300;  // always run all iterations
  fl::IteratedEskf<fl::NavState> filter(x0, P0);
  for (auto _ : state) {
    filter.reset(x0, P0);
    auto result = filter.update(opt, factors);
    benchmark::DoNotOptimize(result);
    if (result.iterations != kIterations) state.SkipWithError("did not run all iterations");
  }
  state.counters["ns_per_residual_iter"] =
      benchmark::Counter(static_cast<double>(n) * kIterations * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_IeskfUpdate)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMicrosecond);

// Baseline: dense N×18 H, HᵀH with dynamic matrices, same Gauss–Newton iterations.
void BM_DenseBaselineUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto factors = make_problem(n, truth_state());
  const fl::NavState x0;
  const Eigen::Matrix<double, 18, 18> P0inv = Eigen::Matrix<double, 18, 18>::Identity() * 1e2;
  Eigen::MatrixXd H(n, 18);
  Eigen::VectorXd r(n);
  for (auto _ : state) {
    fl::NavState x = x0;
    for (int it = 0; it < kIterations; ++it) {
      H.setZero();
      for (int i = 0; i < n; ++i) {
        fl::FactorResidual<PlaneResidual> ri;
        fl::FactorJacobian<PlaneResidual> Ji;
        factors[static_cast<std::size_t>(i)].linearize(x, ri, &Ji);
        r(i) = ri(0);
        H.block<1, 6>(i, 0) = Ji;
      }
      const Eigen::MatrixXd HtH = H.transpose() * H;
      const Eigen::VectorXd Htr = H.transpose() * r;
      const fl::NavState::Tangent d = x.minus(x0);
      const Eigen::Matrix<double, 18, 18> A = HtH + P0inv;
      const fl::NavState::Tangent delta = A.ldlt().solve(-(Htr + P0inv * d));
      x = x.plus(delta);
    }
    benchmark::DoNotOptimize(x);
  }
  state.counters["ns_per_residual_iter"] =
      benchmark::Counter(static_cast<double>(n) * kIterations * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DenseBaselineUpdate)->Arg(1000)->Arg(5000)->Arg(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
