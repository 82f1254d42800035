// VoxelMapRegistration on ray-cast scans with a known relative pose, its fitness and information
// figures, and its answers to bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/registration/voxel_map_registration.hpp>

#include "detect/scene_raycast.hpp"

namespace fire_livwo {
namespace {

struct Pair {
  std::vector<Eigen::Vector3d> target, source;
  Eigen::Isometry3d T_target_source;
};

// Target scan from the scene origin; source scan from `origin` with yaw `yaw_deg`.
Pair make_pair(const std::vector<test::Rect>& scene, const Eigen::Vector3d& origin,
               double yaw_deg) {
  const Eigen::Matrix3d R_t = so3::Exp(Eigen::Vector3d(0, 0, 0.1));
  const Eigen::Matrix3d R_s = so3::Exp(Eigen::Vector3d(0.02, -0.01, 0.1 + yaw_deg * M_PI / 180));
  Pair p;
  p.target = test::scan(scene, R_t, 0.0, 0.4, 21);
  p.source = test::scan(scene, R_s, 0.13, 0.4, 22, origin);
  p.T_target_source.setIdentity();
  p.T_target_source.linear() = R_t.transpose() * R_s;
  p.T_target_source.translation() = R_t.transpose() * origin;
  return p;
}

double t_err(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.inverse() * b).translation().norm();
}
double r_err_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd((a.inverse() * b).rotation()).angle() * 180.0 / M_PI;
}

TEST(RegistrationSynthetic, RecoversAKnownPoseInARoom) {
  const Pair p = make_pair(test::room(), Eigen::Vector3d(0.4, -0.3, 0.1), 4.0);
  VoxelMapRegistration reg;
  const InsertResult ins = reg.set_target(p.target);
  EXPECT_GT(ins.inserted, 1000u);
  ASSERT_TRUE(reg.has_target());
  const RegistrationResult r = reg.align(p.source);  // from identity: 0.5 m and 4° off
  ASSERT_TRUE(r.converged) << to_string(r.status);
  EXPECT_LT(t_err(p.T_target_source, r.T_target_source), 0.01);
  EXPECT_LT(r_err_deg(p.T_target_source, r.T_target_source), 0.1);
  EXPECT_GT(r.inlier_ratio, 0.7);
  EXPECT_LT(r.rms_distance_m, 0.03);  // 1.5 cm range noise
  EXPECT_GT(r.rms_distance_m, 0.002);
  EXPECT_EQ(r.dropped_non_finite, 0u);
  // The information is the whitened JᵀJ at the result: symmetric, positive definite, and the
  // room constrains every direction.
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-9 * r.information.norm());
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  const double min_eig = Eigen::SelfAdjointEigenSolver<Mat6>(r.information).eigenvalues()(0);
  EXPECT_GT(min_eig, 0.0);
  EXPECT_FALSE(GeometricDegeneracyDetector().evaluate(r.information).degenerate);
}

TEST(RegistrationSynthetic, CorridorResultIsFlaggedDegenerateAlongTheAxis) {
  const Pair p = make_pair(test::corridor(), Eigen::Vector3d(0.3, 0.1, 0.05), 2.0);
  VoxelMapRegistration reg;
  reg.set_target(p.target);
  const RegistrationResult r = reg.align(p.source);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  // Across the corridor the pose is determined; along it (scene x) it is not.
  const Eigen::Matrix3d R_t = so3::Exp(Eigen::Vector3d(0, 0, 0.1));
  const Eigen::Vector3d axis_T = R_t.transpose() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e = r.T_target_source.translation() - p.T_target_source.translation();
  EXPECT_LT((e - e.dot(axis_T) * axis_T).norm(), 0.02);
  const GeometricDegeneracyResult d = GeometricDegeneracyDetector().evaluate(r.information);
  EXPECT_TRUE(d.degenerate) << "s_p " << d.s_p();
  EXPECT_GT(std::abs(d.v_p3().dot(axis_T)), std::cos(10.0 * M_PI / 180.0));
}

TEST(RegistrationSynthetic, BadInputGivesAStatusNotACrash) {
  const Pair p = make_pair(test::room(), Eigen::Vector3d(0.2, 0.1, 0.0), 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  VoxelMapRegistration none;
  EXPECT_EQ(none.align(p.source).status, RegistrationStatus::kEmptyTarget);
  none.set_target({});
  EXPECT_FALSE(none.has_target());
  EXPECT_EQ(none.align(p.source).status, RegistrationStatus::kEmptyTarget);
  const InsertResult bad_target = none.set_target({Eigen::Vector3d(nan, 0, 0)});
  EXPECT_EQ(bad_target.dropped_non_finite, 1u);
  EXPECT_EQ(none.align(p.source).status, RegistrationStatus::kEmptyTarget);

  VoxelMapRegistration reg;
  reg.set_target(p.target);
  EXPECT_EQ(reg.align({}).status, RegistrationStatus::kEmptySource);
  const RegistrationResult all_nan =
      reg.align({Eigen::Vector3d(nan, 1, 1), Eigen::Vector3d(1, nan, 1), Eigen::Vector3d::Zero()});
  EXPECT_EQ(all_nan.status, RegistrationStatus::kEmptySource);
  EXPECT_EQ(all_nan.dropped_non_finite, 3u);  // two NaN, one zero range

  Eigen::Isometry3d nan_guess = Eigen::Isometry3d::Identity();
  nan_guess.translation().x() = nan;
  EXPECT_EQ(reg.align(p.source, nan_guess).status, RegistrationStatus::kNonFiniteInitial);

  // A guess 1 km away finds no plane: the pose stays the guess and says so.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1000.0, 0.0, 0.0);
  const RegistrationResult lost = reg.align(p.source, far);
  EXPECT_EQ(lost.status, RegistrationStatus::kTooFewMatches);
  EXPECT_FALSE(lost.ok());
  EXPECT_TRUE(lost.T_target_source.isApprox(far));
  EXPECT_EQ(lost.inliers, 0u);

  // NaN points among good ones are dropped and counted; the result is unaffected.
  std::vector<Eigen::Vector3d> noisy = p.source;
  for (std::size_t i = 0; i < noisy.size(); i += 50) noisy[i] = Eigen::Vector3d(nan, nan, nan);
  const RegistrationResult r = reg.align(noisy);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.dropped_non_finite, (noisy.size() + 49) / 50);
  EXPECT_LT(t_err(p.T_target_source, r.T_target_source), 0.01);
}

TEST(RegistrationSynthetic, BadConfigurationNamesTheKey) {
  RegistrationConfig c;
  c.gate_decay = 1.5;
  try {
    VoxelMapRegistration reg(c);
    FAIL() << "accepted gate_decay 1.5";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gate_decay = 1.5"), std::string::npos) << e.what();
  }
  c = RegistrationConfig{};
  c.voxel_size_m = -1.0;
  EXPECT_THROW(VoxelMapRegistration{c}, std::invalid_argument);
  c = RegistrationConfig{};
  c.noise.range_sigma_m = -0.1;
  EXPECT_THROW(VoxelMapRegistration{c}, std::invalid_argument);
}

}  // namespace
}  // namespace fire_livwo
