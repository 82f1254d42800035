// SO(3): identities, near-0 and near-π behaviour, Jacobians vs Ceres Jet autodiff and vs
// central differences.
#include <fire_livwo/core/so3.hpp>

#include <ceres/jet.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace fl = fire_livwo;
using fl::Mat3d;
using fl::Vec3d;
namespace so3 = fl::so3;

namespace {

constexpr double kPi = so3::kPi;

// Rotation vectors covering the hard cases: 0, tiny, the Taylor switch, generic, near π, π.
std::vector<Vec3d> test_vectors() {
  std::vector<Vec3d> v = {Vec3d::Zero(),
                          Vec3d(1e-12, -2e-12, 5e-13),
                          Vec3d(1e-8, 0.0, -1e-8),
                          Vec3d(6e-4, -6e-4, 4e-4),  // around the Taylor switch θ² = 1e-6
                          Vec3d(1e-3, 0.0, 0.0),
                          Vec3d(0.3, -0.2, 0.1),
                          Vec3d(1.0, 2.0, -0.5).normalized() * 2.5,
                          Vec3d(0.0, 0.0, 1.0) * (kPi - 1e-6),
                          Vec3d(1.0, -1.0, 1.0).normalized() * (kPi - 1e-9)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3);
  for (int i = 0; i < 30; ++i) {
    v.push_back(Vec3d(u(rng), u(rng), u(rng)).normalized() * angle(rng));
  }
  return v;
}

double rotation_distance(const Mat3d& A, const Mat3d& B) { return so3::Log<double>(A.transpose() * B).norm(); }

}  // namespace

TEST(So3, HatVeeAndCrossProduct) {
  const Vec3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((so3::hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_LT((so3::vee(so3::hat(a)) - a).norm(), 1e-15);
  EXPECT_LT((so3::hat(a) + so3::hat(a).transpose()).norm(), 1e-15);
}

TEST(So3, ExpIsARotation) {
  for (const Vec3d& phi : test_vectors()) {
    const Mat3d R = so3::Exp(phi);
    EXPECT_LT((R.transpose() * R - Mat3d::Identity()).norm(), 1e-14) << phi.transpose();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
}

TEST(So3, LogInvertsExp) {
  for (const Vec3d& phi : test_vectors()) {
    const Vec3d back = so3::Log<double>(so3::Exp(phi));
    EXPECT_LT((back - phi).norm(), 1e-10 * std::max(1.0, phi.norm())) << phi.transpose();
  }
}

TEST(So3, ExpInvertsLog) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Mat3d R = so3::Exp(Vec3d(u(rng), u(rng), u(rng)) * 3.0);
    EXPECT_LT((so3::Exp(so3::Log<double>(R)) - R).norm(), 1e-12);
  }
}

TEST(So3, LogAtExactlyPiAndBeyond) {
  // A rotation of π about z: Log must return ±π·z (both are valid), never NaN.
  const Mat3d R = so3::Exp(Vec3d(0.0, 0.0, kPi));
  const Vec3d phi = so3::Log<double>(R);
  EXPECT_TRUE(phi.allFinite());
  EXPECT_NEAR(phi.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(phi.z()), kPi, 1e-12);
  // θ slightly beyond π wraps to the short way round.
  const Vec3d beyond = Vec3d(1.0, 0.0, 0.0) * (kPi + 0.1);
  const Vec3d wrapped = so3::Log<double>(so3::Exp(beyond));
  EXPECT_NEAR(wrapped.norm(), kPi - 0.1, 1e-12);
  EXPECT_LT(rotation_distance(so3::Exp(wrapped), so3::Exp(beyond)), 1e-12);
}

TEST(So3, JacobianIdentities) {
  for (const Vec3d& phi : test_vectors()) {
    const Mat3d Jr = so3::right_jacobian(phi);
    const Mat3d Jl = so3::left_jacobian(phi);
    EXPECT_LT((Jr * so3::right_jacobian_inverse(phi) - Mat3d::Identity()).norm(), 1e-9 * (1 + phi.norm()))
        << phi.transpose();
    EXPECT_LT((Jl * so3::left_jacobian_inverse(phi) - Mat3d::Identity()).norm(), 1e-9 * (1 + phi.norm()));
    // J_l(φ) = Exp(φ)·J_r(φ) and J_r(φ) = J_l(−φ).
    EXPECT_LT((Jl - so3::Exp(phi) * Jr).norm(), 1e-12);
    EXPECT_LT((Jr - so3::left_jacobian(Vec3d(-phi))).norm(), 1e-15);
    // J_r(φ)·φ = φ.
    EXPECT_LT((Jr * phi - phi).norm(), 1e-12);
  }
}

TEST(So3, RightJacobianInverseIsFiniteAtPi) {
  const Vec3d phi = Vec3d(0.0, 1.0, 0.0) * kPi;
  const Mat3d Jinv = so3::right_jacobian_inverse(phi);
  EXPECT_TRUE(Jinv.allFinite());
  EXPECT_LT((so3::right_jacobian(phi) * Jinv - Mat3d::Identity()).norm(), 1e-12);
}

// d/dδ Log(Exp(φ)ᵀ Exp(φ + δ)) at δ = 0 equals J_r(φ): Ceres Jet autodiff through Exp and Log.
TEST(So3, RightJacobianMatchesAutodiff) {
  using Jet = ceres::Jet<double, 3>;
  for (const Vec3d& phi : test_vectors()) {
    fl::Vec3<Jet> phi_jet;
    for (int i = 0; i < 3; ++i) phi_jet(i) = Jet(phi(i), i);
    const fl::Mat3<Jet> R0 = so3::Exp(phi).cast<Jet>();
    const fl::Vec3<Jet> local = so3::Log<Jet>(R0.transpose() * so3::Exp(phi_jet));
    Mat3d J;
    for (int i = 0; i < 3; ++i) J.row(i) = local(i).v.transpose();
    EXPECT_LT((J - so3::right_jacobian(phi)).norm(), 1e-9) << phi.transpose() << "\n" << J;
  }
}

// d/dδ Log(R·Exp(δ)) at δ = 0 equals J_r⁻¹(Log R), through Log with Jets — including near π.
TEST(So3, LogDerivativeMatchesAutodiffNearPi) {
  using Jet = ceres::Jet<double, 3>;
  for (const Vec3d& phi : test_vectors()) {
    if (phi.norm() > kPi - 1e-7) continue;  // the derivative of Log is unbounded at π itself
    const fl::Mat3<Jet> R = so3::Exp(phi).cast<Jet>();
    fl::Vec3<Jet> delta;
    for (int i = 0; i < 3; ++i) delta(i) = Jet(0.0, i);
    const fl::Vec3<Jet> out = so3::Log<Jet>(fl::Mat3<Jet>(R * so3::Exp(delta)));
    Mat3d J;
    for (int i = 0; i < 3; ++i) J.row(i) = out(i).v.transpose();
    const double tol = phi.norm() > 3.0 ? 1e-6 : 1e-9;
    EXPECT_LT((J - so3::right_jacobian_inverse(phi)).norm() / J.norm(), tol) << phi.transpose();
    EXPECT_TRUE(J.allFinite());
  }
}

// Central differences of φ ↦ Log(Exp(φ)ᵀ Exp(φ + h eᵢ)) against J_r, and of Exp(φ)·Exp(δ)
// against Exp(φ + J_r⁻¹ δ).
TEST(So3, JacobiansMatchNumericDifferences) {
  const double h = 1e-6;
  for (const Vec3d& phi : test_vectors()) {
    if (phi.norm() > kPi - 1e-3) continue;
    Mat3d Jn;
    for (int i = 0; i < 3; ++i) {
      const Vec3d e = Vec3d::Unit(i) * h;
      const Mat3d R0 = so3::Exp(phi);
      Jn.col(i) = (so3::Log<double>(R0.transpose() * so3::Exp(Vec3d(phi + e))) -
                   so3::Log<double>(R0.transpose() * so3::Exp(Vec3d(phi - e)))) /
                  (2 * h);
    }
    EXPECT_LT((Jn - so3::right_jacobian(phi)).norm(), 1e-8) << phi.transpose();
    Mat3d Jinv_n;
    for (int i = 0; i < 3; ++i) {
      const Vec3d e = Vec3d::Unit(i) * h;
      const Mat3d R = so3::Exp(phi);
      Jinv_n.col(i) = (so3::Log<double>(R * so3::Exp(e)) - so3::Log<double>(R * so3::Exp(Vec3d(-e)))) / (2 * h);
    }
    EXPECT_LT((Jinv_n - so3::right_jacobian_inverse(phi)).norm(), 1e-7 * (1 + Jinv_n.norm()))
        << phi.transpose();
  }
}

TEST(So3, JetDerivativesAreFiniteAtZero) {
  using Jet = ceres::Jet<double, 3>;
  fl::Vec3<Jet> zero;
  for (int i = 0; i < 3; ++i) zero(i) = Jet(0.0, i);
  const fl::Mat3<Jet> R = so3::Exp(zero);
  const fl::Vec3<Jet> back = so3::Log<Jet>(R);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(ceres::isfinite(back(i)));
    EXPECT_NEAR(back(i).v(i), 1.0, 1e-15);  // d Log(Exp(φ))/dφ = I at 0
  }
  const fl::Mat3<Jet> Jr = so3::right_jacobian(zero);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(ceres::isfinite(Jr(r, c)));
}

TEST(So3, OrthonormalizeRemovesDrift) {
  Mat3d R = so3::Exp(Vec3d(0.4, -0.3, 1.2));
  const Mat3d clean = R;
  R(0, 1) += 1e-7;
  R(2, 2) -= 2e-7;
  const Mat3d fixed = so3::orthonormalize<double>(R);
  EXPECT_LT((fixed.transpose() * fixed - Mat3d::Identity()).norm(), 1e-14);
  EXPECT_LT((fixed - clean).norm(), 1e-6);
}
