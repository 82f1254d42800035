// The iterated ESKF: equality with the closed-form Kalman filter on a linear model, MAP
// optimality on a nonlinear model, scatter of non-contiguous factors, bad-input handling.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/position_factor.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

namespace fl = fire_livwo;

namespace {

struct A : fl::Component<fl::EuclideanManifold<3>> {};
struct B : fl::Component<fl::EuclideanManifold<2>> {};
struct C : fl::Component<fl::EuclideanManifold<4>> {};
using LinearState = fl::ManifoldState<double, A, B, C>;  // 9 DoF, Euclidean

// z = H·[a; c] + noise, touching two components that are not adjacent in the state (A and C),
// listed in reverse order to exercise the general scatter.
struct LinearFactor {
  static constexpr int kResidualDim = 2;
  using Components = fl::ComponentList<C, A>;
  Eigen::Matrix<double, 2, 7> H;  // columns: c (4), a (3)
  Eigen::Vector2d z;
  Eigen::Matrix2d L;  // sqrt information

  template <class State>
  bool linearize(const State& x, fl::FactorResidual<LinearFactor>& r,
                 fl::FactorJacobian<LinearFactor>* J = nullptr) const {
    Eigen::Matrix<double, 7, 1> v;
    v << x.template get<C>(), x.template get<A>();
    r = L * (H * v - z);
    if (J) *J = L * H;
    return true;
  }
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 2, 1>& r) const {
    using T = typename State::Scalar;
    Eigen::Matrix<T, 7, 1> v;
    v << x.template get<C>(), x.template get<A>();
    r = L.cast<T>() * (H.cast<T>() * v - z.cast<T>());
    return true;
  }
};

// A factor that may be told to emit NaN or refuse, to test skipping.
struct FlakyFactor {
  static constexpr int kResidualDim = 1;
  using Components = fl::ComponentList<B>;
  enum Mode { kGood, kNaN, kInf, kRefuse } mode = kGood;
  double z = 0.0;
  template <class State>
  bool linearize(const State& x, fl::FactorResidual<FlakyFactor>& r,
                 fl::FactorJacobian<FlakyFactor>* J = nullptr) const {
    if (mode == kRefuse) return false;
    r(0) = x.template get<B>()(0) - z;
    if (mode == kNaN) r(0) = std::numeric_limits<double>::quiet_NaN();
    if (J) {
      *J << 1.0, 0.0;
      if (mode == kInf) (*J)(0, 1) = std::numeric_limits<double>::infinity();
    }
    return true;
  }
};

template <int N>
Eigen::Matrix<double, N, N> random_spd(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Matrix<double, N, N> M;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) M(i, j) = n(rng);
  return scale * (M * M.transpose() + 0.5 * Eigen::Matrix<double, N, N>::Identity());
}

}  // namespace

TEST(Ieskf, LinearMeasurementEqualsClosedFormKalmanFilter) {
  std::mt19937 rng(1234);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const LinearState x0 = fl::testing::random_state<LinearState>(rng, 2.0);
    const LinearState::Covariance P0 = random_spd<9>(rng, 0.5);
    std::vector<LinearFactor> factors(3);
    Eigen::Matrix<double, 6, 9> Hfull = Eigen::Matrix<double, 6, 9>::Zero();
    Eigen::Matrix<double, 6, 1> zfull;
    Eigen::Matrix<double, 6, 6> Rfull = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 3; ++k) {
      LinearFactor& f = factors[static_cast<std::size_t>(k)];
      for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 7; ++j) f.H(i, j) = n(rng);
        f.z(i) = 3.0 * n(rng);
      }
      const Eigen::Matrix2d R = random_spd<2>(rng, 0.1);
      f.L = R.llt().matrixL().solve(Eigen::Matrix2d::Identity());  // LᵀL = R⁻¹
      // Full-state H: columns of C are at offset 5, of A at offset 0.
      Hfull.block<2, 4>(2 * k, 5) = f.H.leftCols<4>();
      Hfull.block<2, 3>(2 * k, 0) = f.H.rightCols<3>();
      zfull.segment<2>(2 * k) = f.z;
      Rfull.block<2, 2>(2 * k, 2 * k) = R;
    }
    fl::IteratedEskf<LinearState> filter(x0, P0);
    const auto result = filter.update(fl::IeskfOptions{}, factors);
    ASSERT_TRUE(result.updated);
    EXPECT_TRUE(result.converged);
    EXPECT_LE(result.iterations, 2);
    EXPECT_EQ(result.counts.residual_rows, 6);

    // Closed form: K = P Hᵀ (H P Hᵀ + R)⁻¹, x⁺ = x + K(z − Hx), P⁺ = (I − KH) P (Joseph form).
    Eigen::Matrix<double, 9, 1> xv;
    xv << x0.get<A>(), x0.get<B>(), x0.get<C>();
    const Eigen::Matrix<double, 6, 6> S = Hfull * P0 * Hfull.transpose() + Rfull;
    const Eigen::Matrix<double, 9, 6> K = P0 * Hfull.transpose() * S.inverse();
    const Eigen::Matrix<double, 9, 1> x_kf = xv + K * (zfull - Hfull * xv);
    const Eigen::Matrix<double, 9, 9> IKH = Eigen::Matrix<double, 9, 9>::Identity() - K * Hfull;
    const Eigen::Matrix<double, 9, 9> P_kf = IKH * P0 * IKH.transpose() + K * Rfull * K.transpose();

    Eigen::Matrix<double, 9, 1> x_it;
    const LinearState& xs = filter.state();
    x_it << xs.get<A>(), xs.get<B>(), xs.get<C>();
    EXPECT_LT((x_it - x_kf).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    EXPECT_LT((filter.covariance() - P_kf).cwiseAbs().maxCoeff(), 1e-10) << "trial " << trial;
    // The reported information is HᵀR⁻¹H.
    EXPECT_LT((result.information - Hfull.transpose() * Rfull.inverse() * Hfull).cwiseAbs().maxCoeff(),
              1e-9);
  }
}

// On a nonlinear problem (position of a prism at a lever arm: rotation enters nonlinearly) the
// fixed point of the iterations is the MAP of eq. (4): the gradient of the full cost vanishes.
TEST(Ieskf, IteratedUpdateReachesTheMapOnTheManifold) {
  std::mt19937 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  fl::NavState truth = fl::testing::random_state<fl::NavState>(rng, 1.0);
  fl::NavState::Tangent err = fl::NavState::Tangent::Zero();
  err.segment<3>(0) = fl::Vec3d(0.4, -0.3, 0.5);  // large attitude error: needs iterations
  err.segment<3>(3) = fl::Vec3d(0.5, 0.2, -0.4);
  const fl::NavState prior = truth.plus(err);
  fl::NavState::Covariance P = fl::NavState::Covariance::Identity() * 1e-2;
  P.block<3, 3>(0, 0) = fl::Mat3d::Identity() * 0.5;
  P.block<3, 3>(3, 3) = fl::Mat3d::Identity() * 1.0;

  std::vector<fl::PositionFactor> factors;
  for (int k = 0; k < 6; ++k) {
    const fl::Vec3d lever(2.0 * n(rng), 2.0 * n(rng), 2.0 * n(rng));
    const fl::Vec3d z = truth.get<fl::nav::R_G_I>() * lever + truth.get<fl::nav::p_G_I>() +
                        0.01 * fl::Vec3d(n(rng), n(rng), n(rng));
    factors.emplace_back(z, fl::Mat3d::Identity() * 1e-4, lever);
  }
  fl::IteratedEskf<fl::NavState> filter(prior, P);
  fl::IeskfOptions opt;
  opt.max_iterations = 30;
  opt.convergence_threshold = 1e-12;
  const auto result = filter.update(opt, factors);
  ASSERT_TRUE(result.updated);
  EXPECT_TRUE(result.converged);
  EXPECT_GT(result.iterations, 2);
  EXPECT_LT(result.final_cost, result.initial_cost);

  const fl::NavState& x = filter.state();
  fl::InformationAccumulator<fl::NavState> acc;
  acc.add_all(factors, x);
  const fl::NavState::Tangent d = x.minus(prior);
  const fl::NavState::Covariance Amat = x.d_minus_d_x(prior);
  const fl::NavState::Tangent grad = acc.gradient() + Amat.transpose() * P.ldlt().solve(d);
  EXPECT_LT(grad.norm(), 1e-6 * (1.0 + acc.gradient().norm() + d.norm())) << grad.transpose();
  // And the estimate is near the truth (the measurements are accurate).
  EXPECT_LT(x.minus(truth).segment<6>(0).norm(), 0.05);
}

TEST(Ieskf, NonFiniteAndRejectedFactorsAreSkippedAndCounted) {
  LinearState x0;
  x0.get<B>() << 1.0, 2.0;
  fl::IteratedEskf<LinearState> filter(x0, LinearState::Covariance::Identity());
  std::vector<FlakyFactor> factors(6);
  factors[1].mode = FlakyFactor::kNaN;
  factors[2].mode = FlakyFactor::kInf;
  factors[3].mode = FlakyFactor::kRefuse;
  const auto result = filter.update(fl::IeskfOptions{}, factors);
  ASSERT_TRUE(result.updated);
  EXPECT_EQ(result.counts.factors_used, 3);
  EXPECT_EQ(result.counts.skipped_nonfinite, 2);
  EXPECT_EQ(result.counts.rejected, 1);
  EXPECT_TRUE(filter.state().all_finite());
  EXPECT_TRUE(filter.covariance().allFinite());
  // Three unit-information observations of b0 = 0 against a unit prior at 1: b0 → 1/4.
  EXPECT_NEAR(filter.state().get<B>()(0), 0.25, 1e-12);
}

TEST(Ieskf, NoUsableMeasurementLeavesTheFilterUntouched) {
  std::mt19937 rng(3);
  const LinearState x0 = fl::testing::random_state<LinearState>(rng);
  const LinearState::Covariance P0 = random_spd<9>(rng, 1.0);
  fl::IteratedEskf<LinearState> filter(x0, P0);
  std::vector<FlakyFactor> factors(3);
  for (auto& f : factors) f.mode = FlakyFactor::kNaN;
  const auto result = filter.update(fl::IeskfOptions{}, factors);
  EXPECT_FALSE(result.updated);
  EXPECT_EQ(result.counts.skipped_nonfinite, 3);
  EXPECT_EQ(filter.state().minus(x0).norm(), 0.0);
  EXPECT_EQ((filter.covariance() - P0).norm(), 0.0);
  const auto empty = filter.update(fl::IeskfOptions{}, std::vector<FlakyFactor>{});
  EXPECT_FALSE(empty.updated);
}

// Mixed measurement kinds in one update: a range, a single factor and a measurement model that
// re-associates at every iteration.
struct CountingModel {
  int calls = 0;
  void accumulate(const LinearState& x, int /*iteration*/, fl::InformationAccumulator<LinearState>& acc) {
    ++calls;
    FlakyFactor f;
    f.z = 0.5;
    acc.add(f, x);
  }
};

TEST(Ieskf, AcceptsRangesSingleFactorsAndMeasurementModels) {
  fl::IteratedEskf<LinearState> filter(LinearState{}, LinearState::Covariance::Identity());
  std::vector<FlakyFactor> range(2);
  FlakyFactor single;
  single.z = 1.0;
  CountingModel model;
  fl::IeskfOptions opt;
  opt.max_iterations = 3;
  opt.convergence_threshold = 1e-15;  // force all iterations
  const auto result = filter.update(opt, range, single, model);
  ASSERT_TRUE(result.updated);
  EXPECT_EQ(model.calls, result.iterations);
  EXPECT_EQ(result.counts.factors_used, 4);
  // Prior 0 (unit) + observations 0, 0, 1, 0.5 (unit): mean of {0, 0, 0, 1, 0.5} = 0.3.
  EXPECT_NEAR(filter.state().get<B>()(0), 0.3, 1e-12);
}

TEST(Ieskf, PredictRejectsBadTimeStepsAndInputs) {
  fl::IteratedEskf<fl::NavState> filter(fl::NavState{}, fl::NavState::Covariance::Identity() * 1e-3);
  const fl::ImuProcessModel model;
  const fl::ImuInput u = fl::ImuInput::held(fl::Vec3d::Zero(), fl::Vec3d(0, 0, 9.81));
  const fl::NavState before = filter.state();
  EXPECT_EQ(filter.predict(model, u, 0.0).status, fl::PredictStatus::kNonPositiveDt);
  EXPECT_EQ(filter.predict(model, u, -0.005).status, fl::PredictStatus::kNonPositiveDt);
  EXPECT_EQ(filter.predict(model, u, std::numeric_limits<double>::quiet_NaN()).status,
            fl::PredictStatus::kNonPositiveDt);
  fl::ImuInput bad = u;
  bad.gyro1(1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(filter.predict(model, bad, 0.005).status, fl::PredictStatus::kRejectedInput);
  EXPECT_EQ(filter.state().minus(before).norm(), 0.0);
  EXPECT_TRUE(filter.predict(model, u, 0.005).applied());
}

TEST(Ieskf, OptionsAndInitialStateAreValidated) {
  fl::IeskfOptions opt;
  opt.max_iterations = 0;
  try {
    opt.validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("0"), std::string::npos);
  }
  fl::NavState bad;
  bad.get<fl::nav::p_G_I>()(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fl::IteratedEskf<fl::NavState>(bad, fl::NavState::Covariance::Identity()),
               std::invalid_argument);
}

TEST(Covariance, RepairSymmetrisesAndClampsAndReports) {
  std::mt19937 rng(8);
  Eigen::Matrix<double, 6, 6> P = random_spd<6>(rng, 1.0);
  Eigen::Matrix<double, 6, 6> Q = P;
  EXPECT_FALSE(fl::repair_covariance(Q).repaired());
  EXPECT_LT((Q - P).norm(), 1e-15);

  Q(0, 1) += 1e-3;  // asymmetric
  const auto h1 = fl::repair_covariance(Q);
  EXPECT_TRUE(h1.asymmetric);
  EXPECT_LT((Q - Q.transpose()).norm(), 1e-15);

  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(P);
  Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();
  lambda(0) = -0.5;  // indefinite
  Eigen::Matrix<double, 6, 6> N = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  const auto h2 = fl::repair_covariance(N);
  EXPECT_TRUE(h2.not_positive_definite);
  EXPECT_NEAR(h2.min_eigenvalue, -0.5, 1e-9);
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  EXPECT_EQ(Eigen::LLT<Mat6>(N).info(), Eigen::Success);

  N(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(fl::repair_covariance(N).non_finite);
}
