// PointToPlaneFactor (paper eqs. (5)/(6)): Jacobians vs autodiff and central differences on the
// manifold, the residual's geometry, the variance model vs Monte Carlo, bad input.
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/testing/gtest_helpers.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <limits>
#include <random>

namespace fl = fire_livwo;

TEST(PointToPlaneFactor, JacobiansMatchAutodiffAndNumeric) {
  const fl::Vec3d n = fl::Vec3d(0.3, -0.5, 0.8).normalized();
  const fl::PointToPlaneFactor lidar(fl::Vec3d(4.0, -1.5, 0.7), n, fl::Vec3d(1.0, 2.0, -0.5), 0.03);
  const fl::PointToPlaneFactor radar(fl::Vec3d(12.0, 3.0, -1.0), n, fl::Vec3d(-2.0, 0.0, 1.0), 0.2,
                                     fl::PlaneResidualSource::kRadar);
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(lidar));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::PoseState>(lidar, 11));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(radar, 3));
}

TEST(PointToPlaneFactor, ResidualIsTheSignedDistanceOverSigma) {
  // Plane z = 1 (normal +z), body rotated 90° about z and shifted: the point (1, 0, 3) in I lands
  // at (0, 1, 3) + (5, 0, 0) in G, 2 m above the plane.
  fl::PoseState x;
  x.get<fl::nav::R_G_I>() =
      Eigen::AngleAxisd(fl::so3::kPi / 2, fl::Vec3d::UnitZ()).toRotationMatrix();
  x.get<fl::nav::p_G_I>() = fl::Vec3d(5.0, 0.0, 0.0);
  const fl::PointToPlaneFactor f(fl::Vec3d(1.0, 0.0, 3.0), fl::Vec3d::UnitZ(),
                                 fl::Vec3d(-7.0, 4.0, 1.0), 0.5);
  fl::FactorResidual<fl::PointToPlaneFactor> r;
  fl::FactorJacobian<fl::PointToPlaneFactor> J;
  ASSERT_TRUE(f.linearize(x, r, &J));
  EXPECT_NEAR(r(0), 4.0, 1e-12);     // 2 m / 0.5 m
  EXPECT_NEAR(J(0, 5), 2.0, 1e-12);  // ∂r/∂p_z = 1/σ
  EXPECT_NEAR(J.rightCols<3>().leftCols<2>().norm(), 0.0, 1e-12);
}

TEST(PointToPlaneFactor, VarianceModelMatchesMonteCarlo) {
  // A noisy point against a plane whose normal and centre are noisy: the empirical variance of
  // nᵀ(p − q) matches point_to_plane_variance() (first order; small angles).
  const fl::Vec3d n0 = fl::Vec3d(0.1, 0.2, 1.0).normalized();
  const fl::Vec3d q0(0.5, -0.3, 2.0);
  const fl::Vec3d p0 = q0 + fl::Vec3d(1.2, -0.8, 0.0);  // off-centre, near the plane
  // Normal noise in the tangent of n0 (so n stays unit to first order), centre noise isotropic.
  Eigen::Matrix3d tangent;
  tangent.col(0) = n0.unitOrthogonal();
  tangent.col(1) = n0.cross(tangent.col(0));
  tangent.col(2) = n0;
  const double sn = 0.01, sq = 0.02, sp = 0.03;
  Eigen::Matrix<double, 6, 6> cov_nq = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix3d in_plane = Eigen::Matrix3d::Zero();
  in_plane(0, 0) = in_plane(1, 1) = sn * sn;
  cov_nq.topLeftCorner<3, 3>() = tangent * in_plane * tangent.transpose();
  cov_nq.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * sq * sq;
  const Eigen::Matrix3d cov_p = Eigen::Matrix3d::Identity() * sp * sp;
  const double predicted = fl::point_to_plane_variance(n0, q0, cov_nq, p0, cov_p);

  std::mt19937 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  const int kSamples = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const fl::Vec3d n =
        (n0 + tangent.col(0) * sn * g(rng) + tangent.col(1) * sn * g(rng)).normalized();
    const fl::Vec3d q = q0 + fl::Vec3d(g(rng), g(rng), g(rng)) * sq;
    const fl::Vec3d p = p0 + fl::Vec3d(g(rng), g(rng), g(rng)) * sp;
    const double d = n.dot(p - q);
    sum += d;
    sum_sq += d * d;
  }
  const double mean = sum / kSamples;
  const double var = sum_sq / kSamples - mean * mean;
  EXPECT_NEAR(var / predicted, 1.0, 0.02) << "predicted " << predicted << " m², sampled " << var;
}

TEST(PointToPlaneFactor, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const fl::Vec3d z = fl::Vec3d::UnitZ();
  EXPECT_THROW(fl::PointToPlaneFactor(fl::Vec3d(nan, 0, 0), z, fl::Vec3d::Zero(), 0.1),
               std::invalid_argument);
  EXPECT_THROW(fl::PointToPlaneFactor(fl::Vec3d::Zero(), 2.0 * z, fl::Vec3d::Zero(), 0.1),
               std::invalid_argument);
  EXPECT_THROW(fl::PointToPlaneFactor(fl::Vec3d::Zero(), z, fl::Vec3d::Zero(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(fl::PointToPlaneFactor(fl::Vec3d::Zero(), z, fl::Vec3d::Zero(), nan),
               std::invalid_argument);
}
