// The iterated ESKF: equality with the closed-form Kalman filter on a linear model, MAP
// optimality on a nonlinear model, scatter of non-contiguous factors, bad-input handling.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/position_factor.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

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
    EXPECT_LT(
        (result.information - Hfull.transpose() * Rfull.inverse() * Hfull).cwiseAbs().maxCoeff(),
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
  void accumulate(const LinearState& x, int /*iteration*/,
                  fl::InformationAccumulator<LinearState>& acc) {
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
  fl::IteratedEskf<fl::NavState> filter(fl::NavState{},
                                        fl::NavState::Covariance::Identity() * 1e-3);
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
  Eigen::Matrix<double, 6, 6> N =
      eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  const auto h2 = fl::repair_covariance(N);
  EXPECT_TRUE(h2.not_positive_definite);
  EXPECT_NEAR(h2.min_eigenvalue, -0.5, 1e-9);
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  EXPECT_EQ(Eigen::LLT<Mat6>(N).info(), Eigen::Success);

  N(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(fl::repair_covariance(N).non_finite);
}

// ---------------------------------------------------------------------------------------------
// Convergence per component.

namespace {

struct Metres : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "metres";
};
// The same physical quantity in millimetres, declaring that 1000 of its units weigh like 1 m.
struct Millimetres : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "millimetres";
  static constexpr double kConvergenceScale = 1e3;
};
// The same in millimetres without a declared scale (judged as if 1 mm were 1 m).
struct MillimetresUndeclared : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "millimetres_undeclared";
};

// r = (a² − z)/σ on the metres component: nonlinear, so the update iterates.
struct SquareFactor {
  static constexpr int kResidualDim = 1;
  using Components = fl::ComponentList<Metres>;
  double z = 4.0;
  double sigma = 0.01;
  template <class State>
  bool linearize(const State& x, fl::FactorResidual<SquareFactor>& r,
                 fl::FactorJacobian<SquareFactor>* J = nullptr) const {
    const double a = x.template get<Metres>()(0);
    r(0) = (a * a - z) / sigma;
    if (J) (*J)(0, 0) = 2.0 * a / sigma;
    return true;
  }
};

// Prior: a ~ 1 ± 0.5 m and the second component = 1000·a mm, 99.9 % correlated, so its step
// is ~1000 times a's step in its own unit.
template <class Mm>
fl::UpdateResult<2> solve_with_millimetres(double* a_out, double* mm_out) {
  using S = fl::ManifoldState<double, Metres, Mm>;
  S x0;
  x0.template get<Metres>()(0) = 1.0;
  x0.template get<Mm>()(0) = 1000.0;
  Eigen::Matrix2d P;
  P << 0.25, 0.999 * 0.5 * 500.0, 0.999 * 0.5 * 500.0, 500.0 * 500.0;
  fl::IteratedEskf<S> filter(x0, P);
  fl::IeskfOptions opt{30, 1e-3};
  const auto r = filter.update(opt, SquareFactor{});
  *a_out = filter.state().template get<Metres>()(0);
  *mm_out = filter.state().template get<Mm>()(0);
  return r;
}

}  // namespace

TEST(IeskfConvergence, EachComponentIsJudgedInItsOwnUnit) {
  double a_scaled = 0.0, mm_scaled = 0.0, a_raw = 0.0, mm_raw = 0.0;
  const auto scaled = solve_with_millimetres<Millimetres>(&a_scaled, &mm_scaled);
  const auto raw = solve_with_millimetres<MillimetresUndeclared>(&a_raw, &mm_raw);
  ASSERT_TRUE(scaled.converged);
  ASSERT_TRUE(raw.converged);
  EXPECT_LT(scaled.last_step, 1e-3);
  // Judged in millimetres as if they were metres, the correlated component keeps the update
  // iterating after a has converged to 1e-3 m; with its declared scale it does not.
  EXPECT_LT(scaled.iterations, raw.iterations) << scaled.iterations << " vs " << raw.iterations;
  // Same answer (a → 2 m) to the threshold.
  EXPECT_NEAR(a_scaled, 2.0, 1e-3);
  EXPECT_NEAR(a_scaled, a_raw, 1e-3);
  EXPECT_NEAR(mm_scaled, mm_raw, 1.0);
}

// NavState: the test waits for rotation [rad] and position [m] only. A prior with the p–v
// correlation of a propagated state makes the velocity step ~δp/Δt; waiting for it as well
// (the old test over all components, or set_convergence_scale<v_G>(1)) costs iterations.
TEST(IeskfConvergence, NavStateWaitsForThePoseAndVelocityOnRequest) {
  std::mt19937 rng(91);
  std::normal_distribution<double> n(0.0, 1.0);
  const fl::NavState truth = fl::testing::random_state<fl::NavState>(rng, 1.0);
  fl::NavState::Tangent err = fl::NavState::Tangent::Zero();
  err.segment<3>(0) = fl::Vec3d(0.3, -0.2, 0.25);
  err.segment<3>(3) = fl::Vec3d(0.3, 0.1, -0.2);
  const fl::NavState prior = truth.plus(err);
  // P with p–v correlation: position = velocity·0.1 s plus a little.
  Eigen::Matrix<double, 18, 18> G = Eigen::Matrix<double, 18, 18>::Identity();
  G.block<3, 3>(3, 6) = fl::Mat3d::Identity() * 0.1;
  Eigen::Matrix<double, 18, 1> sd = Eigen::Matrix<double, 18, 1>::Constant(0.1);
  sd.segment<3>(0).setConstant(0.4);
  sd.segment<3>(3).setConstant(0.05);
  sd.segment<3>(6).setConstant(4.0);
  const fl::NavState::Covariance P = G * sd.cwiseAbs2().asDiagonal() * G.transpose();
  std::vector<fl::PositionFactor> factors;
  for (int k = 0; k < 5; ++k) {
    const fl::Vec3d lever(2.0 * n(rng), 2.0 * n(rng), 2.0 * n(rng));
    factors.emplace_back(truth.get<fl::nav::R_G_I>() * lever + truth.get<fl::nav::p_G_I>(),
                         fl::Mat3d::Identity() * 1e-4, lever);
  }
  const fl::IeskfOptions opt{20, 1e-3};
  fl::IteratedEskf<fl::NavState> pose_only(prior, P);
  const auto r_pose = pose_only.update(opt, factors);
  fl::IteratedEskf<fl::NavState> with_v(prior, P);
  with_v.set_convergence_scale<fl::nav::v_G>(1.0);
  EXPECT_EQ(with_v.convergence_scales()(6), 1.0);
  const auto r_v = with_v.update(opt, factors);
  ASSERT_TRUE(r_pose.converged);
  ASSERT_TRUE(r_v.converged);
  EXPECT_LT(r_pose.iterations, r_v.iterations) << r_pose.iterations << " vs " << r_v.iterations;
  // The pose agrees to the threshold.
  EXPECT_LT(pose_only.state().minus(with_v.state()).segment<6>(0).cwiseAbs().maxCoeff(), 1e-3);

  try {
    with_v.set_convergence_scale<fl::nav::v_G>(0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v_G"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Posterior covariance transport.

// One iteration (max_iterations = 1) with a large rotation correction: the normal matrix N is
// built at the prior x̂, the estimate is x̂ ⊞ δ with |δθ| ≈ 0.7 rad. Reference: the linearized
// posterior e ~ N(δ, N⁻¹) in the tangent at x̂, mapped to the tangent at the estimate,
// (x̂ ⊞ e) ⊟ x⁺, by Monte Carlo and by central differences. The untransported N⁻¹ is off.
TEST(IeskfTransport, PosteriorCovarianceLivesInTheTangentOfTheEstimate) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  fl::PoseState truth;
  truth.get<fl::nav::R_G_I>() = fl::so3::Exp(fl::Vec3d(0.2, -0.1, 0.4));
  truth.get<fl::nav::p_G_I>() = fl::Vec3d(1.0, -2.0, 0.5);
  fl::PoseState::Tangent err;
  err << 0.1, 0.6, -0.3, 0.2, -0.1, 0.1;
  const fl::PoseState prior = truth.plus(err);
  const fl::PoseState::Covariance P0 = fl::PoseState::Covariance::Identity() * 0.5;
  // Prisms nearly along one body axis: rotation about that axis is weakly observed, so the
  // posterior rotation covariance is very anisotropic and a rotated frame changes it visibly.
  std::vector<fl::PositionFactor> factors;
  for (int k = 0; k < 6; ++k) {
    const fl::Vec3d lever(3.0 * n(rng), 0.05 * n(rng), 0.05 * n(rng));
    factors.emplace_back(truth.get<fl::nav::R_G_I>() * lever + truth.get<fl::nav::p_G_I>(),
                         fl::Mat3d::Identity() * 1e-6, lever);
  }
  fl::IteratedEskf<fl::PoseState> filter(prior, P0);
  const auto result = filter.update(fl::IeskfOptions{1, 1e-3}, factors);
  ASSERT_TRUE(result.updated);
  ASSERT_EQ(result.iterations, 1);
  const fl::PoseState& x_post = filter.state();
  const fl::PoseState::Tangent delta = x_post.minus(prior);
  ASSERT_GT(delta.head<3>().norm(), 0.5);

  // N at the prior (A = I there) and the untransported posterior N⁻¹.
  fl::InformationAccumulator<fl::PoseState> acc;
  acc.add_all(factors, prior);
  const fl::PoseState::Covariance N = acc.information() + P0.inverse();
  const fl::PoseState::Covariance Ninv = N.inverse();

  // Central differences of e ↦ (x̂ ⊞ e) ⊟ x⁺ at e = δ.
  fl::PoseState::Covariance Jn;
  const double h = 1e-6;
  for (int i = 0; i < 6; ++i) {
    fl::PoseState::Tangent e = fl::PoseState::Tangent::Zero();
    e(i) = h;
    Jn.col(i) =
        (prior.plus(delta + e).minus(x_post) - prior.plus(delta - e).minus(x_post)) / (2 * h);
  }
  const fl::PoseState::Covariance P_num = Jn * Ninv * Jn.transpose();

  // Monte Carlo.
  const Eigen::Matrix<double, 6, 6> L = Ninv.llt().matrixL();
  const int samples = 20000;
  fl::PoseState::Covariance P_mc = fl::PoseState::Covariance::Zero();
  for (int s = 0; s < samples; ++s) {
    fl::PoseState::Tangent z;
    for (int i = 0; i < 6; ++i) z(i) = n(rng);
    const fl::PoseState::Tangent y = prior.plus(delta + L * z).minus(x_post);
    P_mc += y * y.transpose();
  }
  P_mc /= samples;

  const fl::PoseState::Covariance& P = filter.covariance();
  auto rel = [](const fl::PoseState::Covariance& a, const fl::PoseState::Covariance& b) {
    return (a - b).norm() / b.norm();
  };
  EXPECT_LT(rel(P, P_num), 1e-6) << "\n" << P << "\n\n" << P_num;
  EXPECT_LT(rel(P, P_mc), 0.03) << rel(P, P_mc);
  EXPECT_GT(rel(Ninv, P_mc), 0.2) << rel(Ninv, P_mc);  // the transport matters here
}
