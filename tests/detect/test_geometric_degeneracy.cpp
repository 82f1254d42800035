// The detector's arithmetic (eqs. (21)–(23)) on Hessians whose eigen-structure is known, its input
// paths (rows, triples, factors, the filter's information) and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>

namespace fire_livwo {
namespace {

PoseHessian block_diag(const Eigen::Matrix3d& H_rr, const Eigen::Matrix3d& H_pp) {
  PoseHessian H = PoseHessian::Zero();
  H.topLeftCorner<3, 3>() = H_rr;
  H.bottomRightCorner<3, 3>() = H_pp;
  return H;
}

TEST(GeometricDegeneracy, ScoresAreEigenvalueRatiosOfTheBlocks) {
  // H_pp = V diag(900, 50, 10) Vᵀ, H_rr = U diag(8, 4, 2) Uᵀ with random rotations V, U.
  const Eigen::Matrix3d V = so3::Exp(Eigen::Vector3d(0.3, -1.1, 0.7));
  const Eigen::Matrix3d U = so3::Exp(Eigen::Vector3d(-0.4, 0.2, 2.0));
  const Eigen::Matrix3d H_pp = V * Eigen::Vector3d(50, 900, 10).asDiagonal() * V.transpose();
  const Eigen::Matrix3d H_rr = U * Eigen::Vector3d(2, 8, 4).asDiagonal() * U.transpose();
  PoseHessian H = block_diag(H_rr, H_pp);
  H.topRightCorner<3, 3>() = Eigen::Matrix3d::Constant(0.5);  // cross terms do not enter
  H.bottomLeftCorner<3, 3>() = H.topRightCorner<3, 3>().transpose();

  GeometricDegeneracyConfig cfg;
  cfg.epsilon = 1e-12;
  cfg.s_p_threshold = 40.0;  // the paper's thresholds
  cfg.s_r_threshold = 40.0;
  const GeometricDegeneracyDetector det(cfg);
  const GeometricDegeneracyResult r = det.evaluate(H);
  ASSERT_TRUE(r.finite);
  EXPECT_NEAR(r.translation.eigenvalues(0), 900.0, 1e-9);
  EXPECT_NEAR(r.translation.eigenvalues(1), 50.0, 1e-9);
  EXPECT_NEAR(r.translation.eigenvalues(2), 10.0, 1e-9);
  EXPECT_NEAR(r.s_p(), 90.0, 1e-9);
  EXPECT_NEAR(r.s_r(), 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.observability, r.s_p());
  EXPECT_TRUE(r.degenerate);  // 90 ≥ 40
  EXPECT_TRUE(r.translation.degenerate);
  EXPECT_FALSE(r.rotation.degenerate);
  // v_p3 is V's third column (λ = 10), v_r3 is U's first column (λ = 2), up to sign.
  EXPECT_NEAR(std::abs(r.v_p3().dot(V.col(2))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(r.v_r3().dot(U.col(0))), 1.0, 1e-9);
  // V_p Λ_p V_pᵀ reproduces H_pp.
  const Eigen::Matrix3d back = r.translation.eigenvectors * r.translation.eigenvalues.asDiagonal() *
                               r.translation.eigenvectors.transpose();
  EXPECT_LT((back - H_pp).norm(), 1e-9);

  // Raising the threshold above 90 clears D_G; the threshold is max(s_p^th, s_r^th) (eq. 23).
  cfg.s_p_threshold = 95.0;
  EXPECT_FALSE(GeometricDegeneracyDetector(cfg).evaluate(H).degenerate);
  cfg.s_p_threshold = 10.0;
  cfg.s_r_threshold = 100.0;
  const GeometricDegeneracyResult r2 = GeometricDegeneracyDetector(cfg).evaluate(H);
  EXPECT_DOUBLE_EQ(r2.threshold, 100.0);
  EXPECT_FALSE(r2.degenerate);
  EXPECT_TRUE(r2.translation.degenerate);  // the per-block flag still says translation is weak
}

TEST(GeometricDegeneracy, EpsilonAndEmptyBlocks) {
  GeometricDegeneracyConfig cfg;
  cfg.epsilon = 1.0;
  const GeometricDegeneracyDetector det(cfg);
  // s = λ1 / (λ3 + ε) = 100 / (0 + 1).
  const PoseHessian H =
      block_diag(Eigen::Vector3d(3, 3, 3).asDiagonal(), Eigen::Vector3d(100, 5, 0).asDiagonal());
  const GeometricDegeneracyResult r = det.evaluate(H);
  EXPECT_NEAR(r.s_p(), 100.0, 1e-12);
  EXPECT_NEAR(r.s_r(), 3.0 / 4.0, 1e-12);
  EXPECT_NEAR(std::abs(r.v_p3().z()), 1.0, 1e-12);
  // No information at all: unconstrained, not "perfectly conditioned".
  const GeometricDegeneracyResult z = GeometricDegeneracyDetector().evaluate(PoseHessian::Zero());
  EXPECT_TRUE(std::isinf(z.s_p()));
  EXPECT_TRUE(std::isinf(z.s_r()));
  EXPECT_TRUE(z.degenerate);
  // A tiny negative λ3 (round-off) is clamped: s = λ1/ε, not a negative or exploding ratio.
  const GeometricDegeneracyResult n = GeometricDegeneracyDetector().evaluate(
      block_diag(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, -1e-12).asDiagonal()));
  EXPECT_NEAR(n.s_p(), 1.0 / 1e-9, 1.0);
  // A NaN Hessian is flagged, never scored as well conditioned.
  PoseHessian bad = PoseHessian::Identity();
  bad(4, 4) = std::numeric_limits<double>::quiet_NaN();
  const GeometricDegeneracyResult b = GeometricDegeneracyDetector().evaluate(bad);
  EXPECT_FALSE(b.finite);
  EXPECT_TRUE(b.degenerate);
}

TEST(GeometricDegeneracy, NanRowsAreSkippedAndCounted) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 200;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J(n, 6);
  Eigen::VectorXd w(n);
  PoseHessian expected = PoseHessian::Zero();
  int bad = 0;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 6; ++c) J(i, c) = g(rng);
    w(i) = 1.0 + std::abs(g(rng));
    if (i % 17 == 0) {
      J(i, i % 6) = std::numeric_limits<double>::quiet_NaN();
      ++bad;
    } else if (i % 23 == 0) {
      w(i) = std::numeric_limits<double>::infinity();
      ++bad;
    } else if (i % 29 == 0) {
      w(i) = -1.0;
      ++bad;
    } else {
      expected += w(i) * J.row(i).transpose() * J.row(i);
    }
  }
  const GeometricDegeneracyResult r = GeometricDegeneracyDetector().evaluate_jacobians(J, w);
  EXPECT_EQ(r.rows_skipped, static_cast<std::size_t>(bad));
  EXPECT_EQ(r.rows_used, static_cast<std::size_t>(n - bad));
  ASSERT_TRUE(r.finite);
  EXPECT_LT((r.hessian - expected).norm(), 1e-9 * expected.norm());
  EXPECT_TRUE(std::isfinite(r.observability));

  GeometricHessianAccumulator acc;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(acc.add_point(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::UnitX(), 0.01));
  EXPECT_FALSE(acc.add_point(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0), 0.01));
  EXPECT_FALSE(acc.add_point(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::UnitX(), 0.0));
  EXPECT_EQ(acc.rows_skipped(), 3u);
  EXPECT_EQ(acc.rows_used(), 0u);
  EXPECT_TRUE(acc.hessian().isZero());

  EXPECT_THROW(GeometricDegeneracyDetector().evaluate_jacobians(J, Eigen::VectorXd(3)),
               std::invalid_argument);
}

// Triples, factors and the filter's information give the same Hessian and the same verdict.
TEST(GeometricDegeneracy, TriplesFactorsAndFilterInformationAgree) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.005, 0.05);
  PoseState x;
  x.get<nav::R_G_I>() = so3::Exp(Eigen::Vector3d(0.2, -0.5, 1.3));
  x.get<nav::p_G_I>() = Eigen::Vector3d(4.0, -2.0, 0.7);
  const Mat3d& R = x.get<nav::R_G_I>();
  const Vec3d& t = x.get<nav::p_G_I>();

  GeometricHessianAccumulator by_points, by_factors;
  std::vector<PointToPlaneFactor> factors;
  for (int i = 0; i < 300; ++i) {
    const Vec3d p_I = 5.0 * Vec3d(g(rng), g(rng), g(rng));
    const Vec3d n = Vec3d(g(rng), g(rng), 0.2 * g(rng)).normalized();  // weak along z
    const double s = u(rng);
    const Vec3d p_G = R * p_I + t;
    by_points.add_point(p_G, n, s, R, t);
    factors.emplace_back(p_I, n, p_G, s);
    by_factors.add_factor(factors.back(), x);
  }
  EXPECT_LT((by_points.hessian() - by_factors.hessian()).norm(),
            1e-9 * by_factors.hessian().norm());

  IteratedEskf<PoseState> filter(x, Eigen::Matrix<double, 6, 6>::Identity());
  IeskfOptions opt;
  opt.max_iterations = 1;
  const auto upd = filter.update(opt, factors);
  ASSERT_TRUE(upd.updated);
  const GeometricDegeneracyDetector det;
  const GeometricDegeneracyResult a = det.evaluate(by_factors);
  const GeometricDegeneracyResult b = det.evaluate_information<PoseState>(upd.information);
  EXPECT_LT((a.hessian - b.hessian).norm(), 1e-9 * a.hessian.norm());
  EXPECT_NEAR(a.s_p(), b.s_p(), 1e-6 * a.s_p());
  EXPECT_NEAR(a.s_r(), b.s_r(), 1e-6 * a.s_r());
  EXPECT_EQ(a.rows_used, 300u);
  // Normals with a small z spread leave z weakest.
  EXPECT_GT(std::abs(a.v_p3().z()), 0.9);

  // The 18-DoF navigation state: the pose blocks are picked from their offsets.
  Eigen::Matrix<double, 18, 18> info = Eigen::Matrix<double, 18, 18>::Identity() * 1e6;
  info.block<3, 3>(0, 0) = a.hessian.topLeftCorner<3, 3>();
  info.block<3, 3>(3, 3) = a.hessian.bottomRightCorner<3, 3>();
  info.block<3, 3>(0, 3) = a.hessian.topRightCorner<3, 3>();
  info.block<3, 3>(3, 0) = a.hessian.bottomLeftCorner<3, 3>();
  const GeometricDegeneracyResult c = det.evaluate_information<NavState>(info);
  EXPECT_LT((c.hessian - a.hessian).norm(), 1e-12 * a.hessian.norm());
}

TEST(GeometricDegeneracy, BadConfigurationNamesTheKey) {
  GeometricDegeneracyConfig cfg;
  cfg.s_p_threshold = std::numeric_limits<double>::quiet_NaN();
  try {
    GeometricDegeneracyDetector d(cfg);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("s_p_threshold"), std::string::npos) << e.what();
  }
  cfg = GeometricDegeneracyConfig{};
  cfg.epsilon = -1.0;
  try {
    GeometricDegeneracyDetector d(cfg);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("epsilon = -1"), std::string::npos) << e.what();
  }
  // Calibrated on the simulated mine (docs/detect.md); the paper's 40 flags every tunnel frame.
  EXPECT_DOUBLE_EQ(GeometricDegeneracyConfig{}.s_p_threshold, 130.0);
  EXPECT_DOUBLE_EQ(GeometricDegeneracyConfig{}.s_r_threshold, 130.0);
}

}  // namespace
}  // namespace fire_livwo
