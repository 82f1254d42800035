// Composite manifold states: layout, named access, ⊞/⊟ invariants on seeded random states,
// extension without editing the core, d_minus_d_x and the covariance transport against central
// differences, component names and convergence scales.
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace fl = fire_livwo;
using fl::NavState;

namespace {
struct p_I_W : fl::Component<fl::EuclideanManifold<3>> {};
struct wheel_scale : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "wheel_scale";
  static constexpr double kConvergenceScale = 0.01;
};
struct R_I_W : fl::Component<fl::SO3Manifold> {};
using WheelState = fl::ExtendState<NavState, p_I_W, wheel_scale, R_I_W>;
}  // namespace

TEST(ManifoldState, NavigationLayoutIsEq2) {
  static_assert(NavState::kDof == 18);
  static_assert(NavState::kNumComponents == 6);
  static_assert(NavState::offset<fl::nav::R_G_I>() == 0);
  static_assert(NavState::offset<fl::nav::p_G_I>() == 3);
  static_assert(NavState::offset<fl::nav::v_G>() == 6);
  static_assert(NavState::offset<fl::nav::b_g>() == 9);
  static_assert(NavState::offset<fl::nav::b_a>() == 12);
  static_assert(NavState::offset<fl::nav::g_G>() == 15);
  static_assert(NavState::has<fl::nav::g_G>() && !NavState::has<p_I_W>());
  static_assert(fl::PoseState::kDof == 6);
  SUCCEED();
}

TEST(ManifoldState, ExtensionAppendsComponents) {
  static_assert(WheelState::kDof == 18 + 3 + 1 + 3);
  static_assert(WheelState::offset<p_I_W>() == 18);
  static_assert(WheelState::offset<wheel_scale>() == 21);
  static_assert(WheelState::offset<R_I_W>() == 22);
  WheelState x;
  x.get<wheel_scale>()(0) = 1.02;
  x.get<p_I_W>() = fl::Vec3d(0.1, 0.0, -0.3);
  EXPECT_DOUBLE_EQ(x.get<wheel_scale>()(0), 1.02);
  EXPECT_TRUE(x.get<R_I_W>().isIdentity());
}

TEST(ManifoldState, IdentityByDefault) {
  const NavState x;
  EXPECT_TRUE(x.get<fl::nav::R_G_I>().isIdentity());
  EXPECT_TRUE(x.get<fl::nav::v_G>().isZero());
  EXPECT_TRUE(x.all_finite());
}

template <class State>
void check_plus_minus_invariants(unsigned seed) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const State x = fl::testing::random_state<State>(rng, 1.0);
    const State y = fl::testing::random_state<State>(rng, 1.0);
    // x ⊞ (y ⊟ x) = y
    const State y2 = x.plus(y.minus(x));
    EXPECT_LT(y2.minus(y).norm(), 1e-9) << "trial " << trial;
    // (x ⊞ δ) ⊟ x = δ for |δ_rot| < π
    const typename State::Tangent d = fl::testing::random_tangent<State>(rng, 0.5);
    EXPECT_LT((x.plus(d).minus(x) - d).norm(), 1e-9) << "trial " << trial;
    // x ⊟ x = 0
    EXPECT_LT(x.minus(x).norm(), 1e-12);
  }
}

TEST(ManifoldState, PlusMinusInvariantsNav) { check_plus_minus_invariants<NavState>(1); }
TEST(ManifoldState, PlusMinusInvariantsAugmented) { check_plus_minus_invariants<WheelState>(2); }

TEST(ManifoldState, PlusIsRightPerturbation) {
  std::mt19937 rng(5);
  const NavState x = fl::testing::random_state<NavState>(rng);
  NavState::Tangent d = NavState::Tangent::Zero();
  d.segment<3>(0) = fl::Vec3d(0.1, -0.2, 0.05);
  d.segment<3>(3) = fl::Vec3d(1.0, 2.0, 3.0);
  const NavState y = x.plus(d);
  EXPECT_LT(
      (y.get<fl::nav::R_G_I>() - x.get<fl::nav::R_G_I>() * fl::so3::Exp(fl::Vec3d(0.1, -0.2, 0.05)))
          .norm(),
      1e-14);
  EXPECT_LT((y.get<fl::nav::p_G_I>() - x.get<fl::nav::p_G_I>() - fl::Vec3d(1, 2, 3)).norm(), 1e-14);
}

TEST(ManifoldState, DMinusDxMatchesCentralDifferences) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const NavState x = fl::testing::random_state<NavState>(rng, 1.0);
    const NavState y = fl::testing::random_state<NavState>(rng, 1.0);
    if (x.minus(y).segment<3>(0).norm() > 3.0) continue;  // keep away from the cut at π
    const NavState::Covariance A = x.d_minus_d_x(y);
    NavState::Covariance An;
    const double h = 1e-6;
    for (int i = 0; i < NavState::kDof; ++i) {
      NavState::Tangent e = NavState::Tangent::Zero();
      e(i) = h;
      An.col(i) = (x.plus(e).minus(y) - x.plus(-e).minus(y)) / (2 * h);
    }
    EXPECT_LT((A - An).norm(), 1e-6 * (1 + A.norm())) << "trial " << trial;
  }
}

TEST(ManifoldState, CastAndFiniteness) {
  std::mt19937 rng(9);
  const NavState x = fl::testing::random_state<NavState>(rng);
  const auto xf = x.cast<float>();
  EXPECT_NEAR(xf.get<fl::nav::p_G_I>()(1), static_cast<float>(x.get<fl::nav::p_G_I>()(1)), 1e-6);
  NavState bad = x;
  bad.get<fl::nav::v_G>()(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.all_finite());
}

// transport_jacobian(δ) = ∂((x ⊞ (δ + ε)) ⊟ (x ⊞ δ))/∂ε at ε = 0, for large δ (rotations up to
// ~1.5 rad, where J_r(δ) is far from I), on a state with two SO(3) components.
TEST(ManifoldState, TransportJacobianMatchesCentralDifferences) {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 20; ++trial) {
    const WheelState x = fl::testing::random_state<WheelState>(rng, 1.0);
    const WheelState::Tangent d = fl::testing::random_tangent<WheelState>(rng, 0.8);
    const WheelState xd = x.plus(d);
    const WheelState::Covariance J = x.transport_jacobian(d);
    WheelState::Covariance Jn;
    const double h = 1e-6;
    for (int i = 0; i < WheelState::kDof; ++i) {
      WheelState::Tangent e = WheelState::Tangent::Zero();
      e(i) = h;
      Jn.col(i) = (x.plus(d + e).minus(xd) - x.plus(d - e).minus(xd)) / (2 * h);
    }
    EXPECT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
    // Not the identity on the rotation blocks (the test would not notice a missing transport).
    EXPECT_GT((J.block<3, 3>(0, 0) - fl::Mat3d::Identity()).norm(), 1e-3);
    // The blockwise P ← J P Jᵀ equals the dense product.
    WheelState::Covariance M = WheelState::Covariance::Random();
    const WheelState::Covariance P0 = M * M.transpose();
    WheelState::Covariance P = P0;
    x.transport_covariance(d, P);
    EXPECT_LT((P - J * P0 * J.transpose()).cwiseAbs().maxCoeff(), 1e-12 * P0.norm());
  }
}

TEST(ManifoldState, NamesAndLayoutArrays) {
  EXPECT_EQ(NavState::name<fl::nav::b_a>(), "b_a");
  EXPECT_EQ(WheelState::name<p_I_W>(), "component6");  // no kName: its index
  EXPECT_EQ(WheelState::index_of_name("wheel_scale"), 7);
  EXPECT_EQ(WheelState::index_of_name("g_G"), 5);
  EXPECT_EQ(WheelState::index_of_name("nope"), -1);
  constexpr auto offsets = WheelState::offsets();
  constexpr auto dofs = WheelState::dofs();
  static_assert(offsets[6] == 18 && offsets[7] == 21 && offsets[8] == 22);
  static_assert(dofs[0] == 3 && dofs[7] == 1);
  constexpr auto in_nav = WheelState::in_list<NavState::Components>();
  static_assert(in_nav[5] && !in_nav[6] && !in_nav[8]);
  SUCCEED();
}

// NavState converges on the pose (rad, m); augmented components take part in their own unit
// (scale 1) unless their tag declares kConvergenceScale.
TEST(ManifoldState, ConvergenceScalesFollowTheComponents) {
  const WheelState::Tangent s = WheelState::convergence_scales();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s(i), 1.0) << i;
  for (int i = 6; i < 18; ++i) EXPECT_EQ(s(i), inf) << i;
  for (int i = 18; i < 21; ++i) EXPECT_EQ(s(i), 1.0) << i;  // p_I_W: metres
  EXPECT_EQ(s(21), 0.01);                                   // wheel_scale: declared
  for (int i = 22; i < 25; ++i) EXPECT_EQ(s(i), 1.0) << i;  // R_I_W: rad
}

// The blockwise prior-term products equal the dense ones with A = d_minus_d_x(y).
TEST(ManifoldState, BlockwiseDMinusProductsEqualDenseOnes) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    const WheelState x = fl::testing::random_state<WheelState>(rng, 1.0);
    const WheelState y = x.plus(fl::testing::random_tangent<WheelState>(rng, 0.7));
    const WheelState::Covariance A = x.d_minus_d_x(y);
    const WheelState::Covariance M0 = WheelState::Covariance::Random();
    WheelState::Covariance M = M0;
    x.d_minus_congruence(y, M);
    EXPECT_LT((M - A.transpose() * M0 * A).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    const WheelState::Tangent v0 = WheelState::Tangent::Random();
    WheelState::Tangent v = v0;
    x.d_minus_transpose_times(y, v);
    EXPECT_LT((v - A.transpose() * v0).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
  }
}
