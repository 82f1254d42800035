// Augmented states: per-component initial σ and random-walk process noise on the extra
// components (lever arm, inverse exposure, wheel scale), the NavState part untouched.
#include <fire_livwo/core/augmented_process_model.hpp>
#include <fire_livwo/core/component_sigmas.hpp>
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace fl = fire_livwo;
using fl::Mat3d;
using fl::NavState;
using fl::Vec3d;

namespace {

struct p_I_W : fl::Component<fl::EuclideanManifold<3>> {
  static constexpr const char* kName = "p_I_W";
};
struct inv_exposure : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "inv_exposure";
};
struct wheel_scale : fl::Component<fl::EuclideanManifold<1>> {
  static constexpr const char* kName = "wheel_scale";
};
struct R_I_R : fl::Component<fl::SO3Manifold> {
  static constexpr const char* kName = "R_I_R";
};
using Aug = fl::ExtendState<NavState, p_I_W, inv_exposure, wheel_scale, R_I_R>;  // 26 DoF

const Vec3d kGravity(0.0, 0.0, -9.81);

// Circular-ish motion: constant body rate, world acceleration varying in time.
fl::ImuSample sample_at(double t) {
  const Vec3d omega(0.05, -0.1, 0.4);
  const Mat3d R = fl::so3::Exp(Vec3d(omega * t));
  const Vec3d a_G(0.3 * std::cos(t), 0.2 * std::sin(0.7 * t), 0.0);
  fl::ImuSample s;
  s.t = t;
  s.gyro = omega + Vec3d(0.002, -0.001, 0.003);
  s.acc = R.transpose() * (a_G - kGravity) + Vec3d(0.02, 0.01, -0.03);
  return s;
}

fl::ImuNoise noise() {
  fl::ImuNoise n;
  n.gyro_noise_density = 2e-3;
  n.acc_noise_density = 2e-2;
  n.gyro_bias_random_walk = 1e-4;
  n.acc_bias_random_walk = 1e-3;
  return n;
}

fl::ComponentSigmas<Aug> initial_sigmas() {
  fl::ComponentSigmas<Aug> s0(0.05);
  s0.set<fl::nav::R_G_I>(0.02).set<fl::nav::b_g>(1e-3).set<fl::nav::g_G>(1e-3);
  s0.set<p_I_W>(Vec3d(0.02, 0.05, 0.01)).set("inv_exposure", 0.1).set<wheel_scale>(0.01);
  s0.set<R_I_R>(0.01);
  return s0;
}

fl::ComponentSigmas<Aug> random_walks() {
  fl::ComponentSigmas<Aug> rw;
  rw.set<p_I_W>(1e-3).set<inv_exposure>(0.02).set("wheel_scale", 5e-3).set<R_I_R>(2e-3);
  return rw;
}

Aug initial_state() {
  Aug x;
  x.get<fl::nav::g_G>() = kGravity;
  x.get<fl::nav::v_G>() = Vec3d(0.5, 0.0, 0.0);
  x.get<p_I_W>() = Vec3d(0.3, 0.0, -0.4);
  x.get<inv_exposure>()(0) = 1.0;
  x.get<wheel_scale>()(0) = 1.0;
  return x;
}

// Takes the NavState part (the first 18 DoF) of an augmented state.
NavState nav_part(const Aug& x) {
  NavState n;
  n.get<fl::nav::R_G_I>() = x.get<fl::nav::R_G_I>();
  n.get<fl::nav::p_G_I>() = x.get<fl::nav::p_G_I>();
  n.get<fl::nav::v_G>() = x.get<fl::nav::v_G>();
  n.get<fl::nav::b_g>() = x.get<fl::nav::b_g>();
  n.get<fl::nav::b_a>() = x.get<fl::nav::b_a>();
  n.get<fl::nav::g_G>() = x.get<fl::nav::g_G>();
  return n;
}

}  // namespace

TEST(ComponentSigmas, InitialCovarianceIsBlockDiagonalFromPerComponentSigma) {
  const Aug::Covariance P0 = fl::initial_covariance(initial_sigmas());
  EXPECT_EQ(P0(0, 0), 0.02 * 0.02);
  EXPECT_EQ(P0(3, 3), 0.05 * 0.05);  // the default of the constructor
  EXPECT_EQ(P0(9, 9), 1e-3 * 1e-3);
  const int o = Aug::offset<p_I_W>();
  EXPECT_EQ(P0(o + 1, o + 1), 0.05 * 0.05);
  EXPECT_EQ(P0(o + 2, o + 2), 0.01 * 0.01);
  EXPECT_EQ(P0(Aug::offset<inv_exposure>(), Aug::offset<inv_exposure>()), 0.1 * 0.1);
  EXPECT_EQ((P0 - Aug::Covariance(P0.diagonal().asDiagonal())).norm(), 0.0);
}

// With the random walk, the extra components' variance grows exactly as σ0² + σ_rw²·t (F is the
// identity on their rows and does not couple them to the navigation part); without it they stay
// frozen at σ0².
TEST(AugmentedProcessModel, ExtraVarianceGrowsAsRandomWalk) {
  const fl::ComponentSigmas<Aug> s0 = initial_sigmas();
  const fl::ComponentSigmas<Aug> rw = random_walks();
  const fl::AugmentedProcessModel<Aug> model(fl::ImuProcessModel(noise()), rw);
  fl::IteratedEskf<Aug> filter(initial_state(), fl::initial_covariance(s0));
  fl::ImuPropagator prop;
  prop.reset(0.0, sample_at(0.0));
  const double rate = 200.0, T = 2.0;
  for (int k = 1; k <= static_cast<int>(rate * T); ++k) prop.add(sample_at(k / rate));
  fl::PoseTrack track;
  const fl::PropagationReport rep = prop.propagate_to(filter, model, T, &track);
  ASSERT_EQ(rep.failed_steps, 0);
  ASSERT_TRUE(rep.reached_target);
  ASSERT_EQ(rep.steps, 400);
  EXPECT_FALSE(track.empty());

  const Aug::Covariance& P = filter.covariance();
  constexpr int o = Aug::offset<p_I_W>();
  constexpr int n = Aug::kDof - o;  // 8 extra DoF
  Eigen::Matrix<double, n, 1> expected;
  for (int i = 0; i < n; ++i) {
    const double s = s0.values()(o + i), q = rw.values()(o + i);
    expected(i) = s * s + q * q * T;
  }
  const Eigen::Matrix<double, n, n> P_extra = P.block<n, n>(o, o);
  EXPECT_LT((P_extra.diagonal() - expected).cwiseQuotient(expected).cwiseAbs().maxCoeff(), 1e-12)
      << P_extra.diagonal().transpose() << "\n"
      << expected.transpose();
  EXPECT_EQ((P_extra - Eigen::Matrix<double, n, n>(P_extra.diagonal().asDiagonal())).norm(), 0.0);
  EXPECT_EQ((P.block<o, n>(0, o).norm()), 0.0);  // not coupled to the navigation part
  // The growth is real: the inverse exposure variance went from 0.01 to 0.01 + 0.0004·2.
  EXPECT_GT(P(Aug::offset<inv_exposure>(), Aug::offset<inv_exposure>()), 0.1 * 0.1 * 1.05);
  // The extra states themselves do not move in prediction.
  EXPECT_EQ(filter.state().get<p_I_W>(), initial_state().get<p_I_W>());

  // The plain IMU model on the same augmented state freezes them.
  fl::IteratedEskf<Aug> frozen(initial_state(), fl::initial_covariance(s0));
  fl::ImuPropagator prop2;
  prop2.reset(0.0, sample_at(0.0));
  for (int k = 1; k <= static_cast<int>(rate * T); ++k) prop2.add(sample_at(k / rate));
  prop2.propagate_to(frozen, T);
  for (int i = 0; i < n; ++i) {
    const double s = s0.values()(o + i);
    EXPECT_EQ(frozen.covariance()(o + i, o + i), s * s);
  }
}

// The NavState part of state and covariance is what the plain ImuProcessModel gives on a
// NavState filter.
TEST(AugmentedProcessModel, NavigationPartIdenticalToThePlainModel) {
  const fl::ComponentSigmas<Aug> s0 = initial_sigmas();
  const fl::AugmentedProcessModel<Aug> model(fl::ImuProcessModel(noise()), random_walks());
  const Aug::Covariance P0 = fl::initial_covariance(s0);
  fl::IteratedEskf<Aug> aug(initial_state(), P0);
  fl::IteratedEskf<NavState> plain(nav_part(initial_state()), P0.topLeftCorner<18, 18>());
  fl::ImuPropagator prop_aug;
  fl::ImuPropagator prop_plain{fl::ImuProcessModel(noise())};
  prop_aug.reset(0.0, sample_at(0.0));
  prop_plain.reset(0.0, sample_at(0.0));
  for (int k = 1; k <= 300; ++k) {
    prop_aug.add(sample_at(k / 200.0));
    prop_plain.add(sample_at(k / 200.0));
  }
  prop_aug.propagate_to(aug, model, 1.4);
  prop_plain.propagate_to(plain, 1.4);
  EXPECT_EQ(nav_part(aug.state()).minus(plain.state()).norm(), 0.0);
  const NavState::Covariance Pn = aug.covariance().topLeftCorner<18, 18>();
  EXPECT_LT((Pn - plain.covariance()).norm(), 1e-12 * plain.covariance().norm());
  // The comparison is not of two untouched matrices: propagation changed the covariance.
  EXPECT_GT((plain.covariance() - P0.topLeftCorner<18, 18>()).norm(), 1e-4);
}

// Direct predict(): F and Q of the wrapper are the base model's plus σ_rw²Δt on the extras.
TEST(AugmentedProcessModel, TransitionAndNoiseOfOneStep) {
  const fl::ImuProcessModel base(noise());
  const fl::ComponentSigmas<Aug> rw = random_walks();
  const fl::AugmentedProcessModel<Aug> model(base, rw);
  std::mt19937 rng(5);
  const Aug x = fl::testing::random_state<Aug>(rng, 0.5);
  const fl::ImuInput u = fl::ImuInput::between(sample_at(0.0), sample_at(0.01));
  Aug xa = x, xb = x;
  Aug::Covariance Fa, Qa, Fb, Qb;
  ASSERT_TRUE(model.propagate(xa, u, 0.01, Fa, Qa));
  ASSERT_TRUE(base.propagate(xb, u, 0.01, Fb, Qb));
  EXPECT_EQ(xa.minus(xb).norm(), 0.0);
  EXPECT_EQ((Fa - Fb).norm(), 0.0);
  const Aug::Covariance dQ = Qa - Qb;
  const Aug::Tangent q = rw.values().cwiseAbs2() * 0.01;
  EXPECT_LT((dQ - Aug::Covariance(q.asDiagonal())).norm(), 1e-18);
  EXPECT_GT(q(Aug::offset<inv_exposure>()), 0.0);

  fl::ImuInput bad = u;
  bad.acc0(0) = std::numeric_limits<double>::quiet_NaN();
  Aug xc = x;
  EXPECT_FALSE(model.propagate(xc, bad, 0.01, Fa, Qa));
  fl::IteratedEskf<Aug> filter(x, Aug::Covariance::Identity() * 1e-2);
  EXPECT_TRUE(filter.predict(model, u, 0.01).applied());
  EXPECT_EQ(filter.predict(model, bad, 0.01).status, fl::PredictStatus::kRejectedInput);
}

namespace {
void expect_invalid(const std::function<void()>& f, const std::string& a, const std::string& b) {
  try {
    f();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(a), std::string::npos) << what;
    EXPECT_NE(what.find(b), std::string::npos) << what;
  }
}
}  // namespace

TEST(AugmentedProcessModel, ConfigurationIsValidatedNamingComponentAndValue) {
  expect_invalid([] { fl::ComponentSigmas<Aug>().set<p_I_W>(-0.5); }, "p_I_W", "-0.5");
  expect_invalid([] { fl::ComponentSigmas<Aug>().set<inv_exposure>(std::nan("")); }, "inv_exposure",
                 "nan");
  expect_invalid([] { fl::ComponentSigmas<Aug>().set("wheel_scal", 0.1); }, "wheel_scal", "name");
  expect_invalid([] { fl::ComponentSigmas<Aug>().set("wheel_scale", -2.0); }, "wheel_scale", "-2");
  expect_invalid(
      [] {
        fl::ComponentSigmas<Aug> s0 = initial_sigmas();
        s0.set<wheel_scale>(0.0);
        fl::initial_covariance(s0);
      },
      "wheel_scale", "0");
  expect_invalid(
      [] {
        fl::ComponentSigmas<Aug> rw = random_walks();
        rw.set<fl::nav::b_g>(1e-4);  // already the IMU model's bias random walk
        const fl::AugmentedProcessModel<Aug> model(fl::ImuProcessModel(noise()), rw);
      },
      "b_g", "0.0001");
}
