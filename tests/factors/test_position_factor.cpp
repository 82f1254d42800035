// PositionFactor: Jacobians vs autodiff and central differences on the manifold; validation.
#include <fire_livwo/factors/position_factor.hpp>
#include <fire_livwo/testing/gtest_helpers.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <limits>

namespace fl = fire_livwo;

TEST(PositionFactor, JacobiansMatchAutodiffAndNumeric) {
  Eigen::Matrix3d cov;
  cov << 0.04, 0.01, 0.0, 0.01, 0.09, -0.02, 0.0, -0.02, 0.25;
  const fl::PositionFactor f(fl::Vec3d(1.0, -2.0, 0.5), cov, fl::Vec3d(0.3, -0.1, 0.8));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(f));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::PoseState>(f, 7));
}

TEST(PositionFactor, WhitensWithTheCovariance) {
  const fl::PositionFactor f(fl::Vec3d(1.0, 0.0, 0.0), Eigen::Matrix3d::Identity() * 0.25);
  fl::PoseState x;
  fl::FactorResidual<fl::PositionFactor> r;
  ASSERT_TRUE(f.linearize(x, r));
  EXPECT_NEAR(r(0), -2.0, 1e-12);  // (0 − 1)/0.5
}

TEST(PositionFactor, RejectsBadInput) {
  EXPECT_THROW(fl::PositionFactor(fl::Vec3d(std::numeric_limits<double>::quiet_NaN(), 0, 0),
                                  Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  Eigen::Matrix3d indefinite = Eigen::Matrix3d::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(fl::PositionFactor(fl::Vec3d::Zero(), indefinite), std::invalid_argument);
}

// The checker itself must catch a wrong Jacobian (a check that cannot fail is no check).
struct WrongJacobianFactor {
  static constexpr int kResidualDim = 3;
  using Components = fl::ComponentList<fl::nav::R_G_I, fl::nav::p_G_I>;
  fl::PositionFactor inner{fl::Vec3d(1, 2, 3), Eigen::Matrix3d::Identity(), fl::Vec3d(0.5, 0, 0)};
  template <class State>
  bool linearize(const State& x, fl::FactorResidual<WrongJacobianFactor>& r,
                 fl::FactorJacobian<WrongJacobianFactor>* J = nullptr) const {
    fl::FactorJacobian<fl::PositionFactor> Ji;
    const bool ok = inner.linearize(x, r, &Ji);
    if (J) {
      *J = Ji;
      J->leftCols<3>() *= -1.0;  // sign error of the rotation block
    }
    return ok;
  }
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 3, 1>& r) const {
    return inner.residual(x, r);
  }
};

TEST(JacobianCheck, DetectsAWrongJacobian) {
  std::mt19937 rng(5);
  const auto x = fl::testing::random_state<fl::NavState>(rng);
  const auto result = fl::testing::check_factor_jacobians(WrongJacobianFactor{}, x);
  EXPECT_TRUE(result.usable);
  EXPECT_FALSE(result.ok());
  EXPECT_GT(result.autodiff_error, 0.1);
  EXPECT_GT(result.numeric_error, 0.1);
}
