// The two map-error models of fusion/map_error_model.hpp against their closed forms.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/map_error_model.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>

namespace fire_livwo {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// A seeded symmetric positive definite matrix with eigenvalues in [lo, hi].
Mat3 random_spd(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(lo, hi);
  const Mat3 Q =
      Eigen::HouseholderQR<Mat3>(Mat3::NullaryExpr([&] { return u(rng); })).householderQ();
  return Q * Vec3(e(rng), e(rng), e(rng)).asDiagonal() * Q.transpose();
}

// The pose's posterior covariance is P_m + (P_δ⁻¹ + Λ)⁻¹ with P_δ = P − P_m: what the rows measure
// is the error grown since the map was built, never the map's own.
TEST(InheritedMapError, PosteriorIsTheMapsErrorPlusTheRelativePosterior) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 P_m = random_spd(rng, 0.5, 1.0);
    const Mat3 P = P_m + random_spd(rng, 0.5, 3.0);
    const Mat3 Lambda = random_spd(rng, 0.1, 50.0);
    InheritedMapError<3> model;
    ASSERT_TRUE(model.prepare(P, P_m));
    Mat3 H = Lambda;
    Vec3 g = Vec3::Zero();
    model.apply(Vec3::Zero(), H, g);
    const Mat3 posterior = (P.inverse() + H).inverse();
    const Mat3 expected = P_m + ((P - P_m).inverse() + Lambda).inverse();
    EXPECT_LT((posterior - expected).norm(), 1e-9 * expected.norm()) << "trial " << trial;
  }
}

// However much information the rows carry, the posterior stays at least the map's error; and
// the step they ask for at the prior is δ's, −(P_δ⁻¹ + Λ)⁻¹ g.
TEST(InheritedMapError, NeverBelowTheMapAndStepsByTheRelativeSolution) {
  const Mat3 P_m = Mat3::Identity() * 0.01;
  const Mat3 P = Mat3::Identity() * 0.04;
  InheritedMapError<3> model;
  ASSERT_TRUE(model.prepare(P, P_m));
  Mat3 H = Mat3::Identity() * 1e8;
  const Vec3 g0(1e6, -2e6, 3e5);
  Vec3 g = g0;
  model.apply(Vec3::Zero(), H, g);
  const Mat3 posterior = (P.inverse() + H).inverse();
  EXPECT_GT(posterior(0, 0), 0.01 * (1.0 - 1e-6));
  EXPECT_LT(posterior(0, 0), 0.01 * (1.0 + 1e-3));
  const Vec3 step = -posterior * g;
  const Vec3 delta_step = -((P - P_m).inverse() + Mat3::Identity() * 1e8).inverse() * g0;
  EXPECT_LT((step - delta_step).norm(), 1e-6 * delta_step.norm());
  // The map's error as large as the prior: nothing left to measure.
  ASSERT_TRUE(model.prepare(P, P));
  H = Mat3::Identity() * 1e8;
  g = g0;
  model.apply(Vec3::Zero(), H, g);
  EXPECT_LT(H.norm(), 1e-6);
  EXPECT_LT(g.norm(), 1e-6 * g0.norm());
  // A prior that is not positive definite is refused.
  EXPECT_FALSE(model.prepare(Mat3::Zero(), P_m));
  EXPECT_FALSE(model.ready());
}

// The linear model across iterations: at an iterate d away from the prior with g(x) = g(x̂) + Λ d,
// the gradient is the prior's carried by the effective information.
TEST(InheritedMapError, IteratesFollowTheLinearModel) {
  std::mt19937 rng(11);
  const Mat3 P_m = random_spd(rng, 0.2, 0.5);
  const Mat3 P = P_m + random_spd(rng, 0.5, 1.0);
  const Mat3 Lambda = random_spd(rng, 1.0, 10.0);
  const Vec3 g_prior(0.3, -0.2, 0.5), d(0.05, 0.01, -0.02);
  InheritedMapError<3> model;
  ASSERT_TRUE(model.prepare(P, P_m));
  Mat3 H0 = Lambda, H1 = Lambda;
  Vec3 g0 = g_prior, g1 = g_prior + Lambda * d;
  model.apply(Vec3::Zero(), H0, g0);
  model.apply(d, H1, g1);
  EXPECT_LT((H1 - H0).norm(), 1e-12);
  EXPECT_LT((g1 - (g0 + H0 * d)).norm(), 1e-12);
}

// The independent model is R → R + J P_e Jᵀ: for rows J = I with noise R, the information
// becomes (R + P_e)⁻¹.
TEST(IndependentMapError, AddsTheMapsErrorToTheRowsNoise) {
  std::mt19937 rng(3);
  const Mat3 R = random_spd(rng, 0.01, 0.1), P_e = random_spd(rng, 0.01, 0.1);
  Mat3 H = R.inverse();
  const Vec3 r(0.1, 0.2, -0.1);
  Vec3 g = R.inverse() * r;
  marginalise_independent_map_error<3>(P_e, H, g);
  EXPECT_LT((H - (R + P_e).inverse()).norm(), 1e-9 * H.norm());
  EXPECT_LT((g - (R + P_e).inverse() * r).norm(), 1e-9 * g.norm());
}

}  // namespace
}  // namespace fire_livwo
