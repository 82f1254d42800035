// The pose error inherited from the matched planes' fitting errors (fusion/plane_fit_error.hpp).
#include <gtest/gtest.h>

#include <random>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/fusion/plane_fit_error.hpp>

namespace fl = fire_livwo;
using Matrix6 = fl::PlaneFitError::Matrix6;
using Vector6 = fl::PlaneFitError::Vector6;

namespace {

// Identity pose: p_G = p_I, the row over (δθ, δp) is (p × n, n) (right perturbation at R = I).
struct Scene {
  fl::PlaneFitError error;
  Matrix6 information = Matrix6::Zero();
  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& q,
           const Matrix6& cov_nq, double sigma = 0.02) {
    Vector6 J;
    J.head<3>() = p.cross(n);
    J.tail<3>() = n;
    const double w = 1.0 / (sigma * sigma);
    information += w * J * J.transpose();
    error.add(J, w, p, n, q, cov_nq);
  }
  // k points spread on the plane (n, q) within ±half of its centre.
  void add_plane(const Eigen::Vector3d& n, const Eigen::Vector3d& q, const Matrix6& cov_nq, int k,
                 std::mt19937& rng, double half = 0.2) {
    std::uniform_real_distribution<double> u(-half, half);
    const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
    for (int i = 0; i < k; ++i) add(q + u(rng) * a + u(rng) * b, n, q, cov_nq);
  }
};

Matrix6 offset_covariance(double var) {
  Matrix6 C = Matrix6::Zero();
  C.bottomRightCorner<3, 3>() = var * Eigen::Matrix3d::Identity();
  return C;
}

}  // namespace

TEST(PlaneFitError, AFloorOffsetMovesTheHeightByTheSameAmount) {
  std::mt19937 rng(3);
  Scene s;
  s.add_plane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(2.0, 0.5, -0.6), offset_covariance(1e-4),
              40, rng, 1.5);
  const Matrix6 C = s.error.covariance(s.information);
  EXPECT_EQ(s.error.planes(), 1u);
  EXPECT_NEAR(C(5, 5), 1e-4, 1e-6);  // δz = δq_z: one plane's offset, whatever the point count
  EXPECT_NEAR(C(2, 2), 0.0, 1e-12);  // yaw: not seen by a floor
  EXPECT_NEAR(C(3, 3), 0.0, 1e-12);  // x, y: not seen
  EXPECT_NEAR(C(4, 4), 0.0, 1e-12);
}

TEST(PlaneFitError, MorePointsOnTheSamePlanesDoNotAverageTheirErrorDown) {
  const Matrix6 cov = offset_covariance(4e-4);
  Matrix6 C[2];
  double info_zz[2];
  for (int pass = 0; pass < 2; ++pass) {
    std::mt19937 rng(11);
    Scene s;
    const int k = pass == 0 ? 10 : 80;
    s.add_plane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(3, 0, -0.6), cov, k, rng);
    s.add_plane(Eigen::Vector3d::UnitY(), Eigen::Vector3d(3, 2, 0.5), cov, k, rng);
    s.add_plane(-Eigen::Vector3d::UnitY(), Eigen::Vector3d(4, -2, 0.5), cov, k, rng);
    s.add_plane(-Eigen::Vector3d::UnitX(), Eigen::Vector3d(8, 0, 0.5), cov, k, rng);
    s.add_plane(Eigen::Vector3d(0, 0.6, -0.8), Eigen::Vector3d(5, 1, 1.5), cov, k, rng);
    s.add_plane(Eigen::Vector3d(0.3, -0.6, -0.74).normalized(), Eigen::Vector3d(6, -1, 1.6), cov, k,
                rng);
    C[pass] = s.error.covariance(s.information);
    info_zz[pass] = s.information(5, 5);
  }
  EXPECT_GT(info_zz[1], 6.0 * info_zz[0]);  // the per-point information grows with k ...
  for (int i = 0; i < 6; ++i) {             // ... the plane-induced pose error does not
    EXPECT_NEAR(C[1](i, i), C[0](i, i), 0.35 * C[0](i, i)) << "diagonal " << i;
    EXPECT_GT(C[0](i, i), 0.0) << "diagonal " << i;
  }
  // Position: a handful of planes with 2 cm offsets each leave a centimetre-level error.
  EXPECT_GT(std::sqrt(C[0](3, 3)), 0.005);
  EXPECT_LT(std::sqrt(C[0](3, 3)), 0.03);
}

TEST(PlaneFitError, IndependentParallelPlanesAverage) {
  std::mt19937 rng(5);
  Scene s;
  s.add_plane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(2, 0, -0.6), offset_covariance(1e-4), 30,
              rng, 0.25);
  s.add_plane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-2, 0, -0.6), offset_covariance(1e-4), 30,
              rng, 0.25);
  const Matrix6 C = s.error.covariance(s.information);
  EXPECT_EQ(s.error.planes(), 2u);
  // Two equally weighted, independent offsets: the height error is their mean (σ²/2); their
  // difference tilts the pose about y by (δq₁ − δq₂)/4 m: σ² · 2 / 16.
  EXPECT_NEAR(C(5, 5), 0.5e-4, 0.05e-4);
  EXPECT_NEAR(C(1, 1), 2.0 * 1e-4 / 16.0, 0.2 * 2.0 * 1e-4 / 16.0);
}

TEST(PlaneFitError, ANormalTiltErrorBecomesAnAttitudeError) {
  std::mt19937 rng(7);
  Scene s;
  Matrix6 cov = Matrix6::Zero();
  cov(0, 0) = 1e-6;  // the floor's normal tilts about y by 1 mrad (n_x error)
  s.add_plane(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(), cov, 50, rng, 3.0);
  const Matrix6 C = s.error.covariance(s.information);
  EXPECT_NEAR(std::sqrt(C(1, 1)), 1e-3, 0.05e-3);  // pitch
  EXPECT_NEAR(C(0, 0), 0.0, 1e-12);
}

TEST(PlaneFitError, NoMatchesNoError) {
  fl::PlaneFitError e;
  EXPECT_TRUE(e.covariance(Matrix6::Zero()).isZero(0.0));
  EXPECT_EQ(e.planes(), 0u);
}
