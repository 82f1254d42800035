// The degeneracy-aware update: which directions are kept, what the projection does to the
// information and the gradient, and that the filter leaves dropped directions at their prior.
#include <gtest/gtest.h>

#include <random>

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/fusion/degeneracy_projection.hpp>

namespace fire_livwo {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// Point-to-plane rows of planes whose normals are given, points spread over ±5 m.
Matrix6 corridor_information(bool with_axial_wall, double sigma, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::normal_distribution<double> tilt(0.0, 0.0);  // exact normals: a textbook corridor
  Matrix6 H = Matrix6::Zero();
  const Vec3d normals[] = {Vec3d::UnitY(), -Vec3d::UnitY(), Vec3d::UnitZ(), -Vec3d::UnitZ()};
  for (int i = 0; i < n; ++i) {
    const Vec3d nrm = (with_axial_wall && i % 10 == 0) ? Vec3d::UnitX() : normals[i % 4];
    const Vec3d p(u(rng) * 4.0, nrm.y() != 0 ? 2.3 * nrm.y() : u(rng) * 0.4,
                  nrm.z() != 0 ? 1.5 * nrm.z() : u(rng) * 0.3);
    Vector6 J;
    J.head<3>() = p.cross(nrm) / sigma;
    J.tail<3>() = nrm / sigma;
    H += J * J.transpose();
  }
  return H;
}

TEST(DegeneracyProjection, CorridorDropsTheAxisOnly) {
  const Matrix6 H = corridor_information(false, 0.03, 2000, 1);
  const DegeneracyProjection p = DegeneracyProjection::from_information(H, {});
  EXPECT_EQ(p.dropped(), 1);
  // The weakest direction is the translation along the corridor axis x.
  const Vector6 w = p.weakest_direction();
  EXPECT_GT(std::abs(w(3)), 0.99);
  // The projected information has no component along x and keeps the lateral one.
  const Matrix6 Hp = p.project_information(H);
  EXPECT_NEAR(Hp(3, 3), 0.0, 1e-6 * H.norm());
  EXPECT_NEAR(Hp(4, 4), H(4, 4), 1e-6 * H(4, 4));
  EXPECT_NEAR(Hp(5, 5), H(5, 5), 1e-6 * H(5, 5));
  Vector6 g = Vector6::Ones();
  EXPECT_NEAR(p.project_gradient(g)(3), 0.0, 1e-9);
}

TEST(DegeneracyProjection, WellConstrainedKeepsEverythingAndIsTheIdentity) {
  const Matrix6 H = corridor_information(true, 0.03, 2000, 2);
  const DegeneracyProjection p = DegeneracyProjection::from_information(H, {});
  EXPECT_EQ(p.dropped(), 0);
  EXPECT_TRUE((p.project_information(H) - H).isZero(0.0));
}

TEST(DegeneracyProjection, DisabledKeepsEverythingButStillAnalyses) {
  DegeneracyAwareConfig c;
  c.enabled = false;
  const Matrix6 H = corridor_information(false, 0.03, 2000, 3);
  const DegeneracyProjection p = DegeneracyProjection::from_information(H, c);
  EXPECT_EQ(p.dropped(), 0);
  EXPECT_GT(p.condition(), 1e3);  // the analysis sees the degeneracy anyway
}

TEST(DegeneracyProjection, NoInformationDropsEverythingAndNaNIsIdentity) {
  EXPECT_EQ(DegeneracyProjection::from_information(Matrix6::Zero(), {}).kept(), 0);
  Matrix6 H = Matrix6::Identity();
  H(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(DegeneracyProjection::from_information(H, {}).kept(), 6);
}

TEST(DegeneracyProjection, ConfigErrorsNameTheKey) {
  DegeneracyAwareConfig c;
  c.max_eigenvalue_ratio = 0.5;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_eigenvalue_ratio = 0.5"), std::string::npos);
  }
}

/// A measurement model that adds a fixed, projected pose block (what the LiDAR channel does).
struct BlockModel {
  Matrix6 H;
  Vector6 g;
  void accumulate(const NavState&, int, InformationAccumulator<NavState>& acc) const {
    acc.add_information<ComponentList<nav::R_G_I, nav::p_G_I>>(H, g, 0.0, 1, 1);
  }
};

TEST(DegeneracyProjection, FilterKeepsThePriorAlongDroppedDirections) {
  NavState x;
  IteratedEskf<NavState>::Covariance P = IteratedEskf<NavState>::Covariance::Identity() * 0.01;
  IteratedEskf<NavState> filter(x, P);
  const Matrix6 H = corridor_information(false, 0.03, 2000, 4) +
                    Matrix6::Identity() * 1e-3;  // a little fake axial information
  const DegeneracyProjection p = DegeneracyProjection::from_information(H, {});
  ASSERT_EQ(p.dropped(), 1);
  BlockModel m{p.project_information(H), p.project_gradient(Vector6::Zero())};
  const auto u = filter.update(IeskfOptions{1, 1e-3}, m);
  ASSERT_TRUE(u.updated);
  const int px = NavState::offset<nav::p_G_I>();
  EXPECT_NEAR(filter.covariance()(px, px), 0.01, 1e-9);  // axis: prior kept
  EXPECT_LT(filter.covariance()(px + 1, px + 1), 1e-4);  // lateral: constrained
}

}  // namespace
}  // namespace fire_livwo
