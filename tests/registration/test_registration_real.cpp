// Registration of the real outdoor scan pair (../shared/data/real/lidar_scan_pair, from
// koide3/fast_gicp) against the published relative pose, forward and inverse, from identity.
// Downsampling: the defaults of RegistrationConfig — source 0.2 m voxel grid (closest point to
// each cell centre), target 0.1 m grid before it builds the 0.5 m VoxelMap.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fire_livwo/map/pcd_io.hpp>
#include <fire_livwo/registration/voxel_map_registration.hpp>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

const std::string kDir = std::string(FIRE_LIVWO_SHARED_DIR) + "/data/real/lidar_scan_pair/";

std::vector<Eigen::Vector3d> load(const std::string& path) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : read_points_pcd(path)) out.push_back(p.p_G);
  return out;
}

Eigen::Isometry3d load_relative() {
  std::ifstream f(kDir + "relative.txt");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) f >> M(i / 4, i % 4);
  EXPECT_TRUE(static_cast<bool>(f)) << "cannot read " << kDir << "relative.txt";
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(M.topLeftCorner<3, 3>()).normalized().toRotationMatrix();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

struct Error {
  double t_m, r_deg;
};
Error error(const Eigen::Isometry3d& ref, const Eigen::Isometry3d& est) {
  const Eigen::Isometry3d e = ref.inverse() * est;
  return {e.translation().norm(), Eigen::AngleAxisd(e.rotation()).angle() * 180.0 / M_PI};
}

class RealScanPair : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kDir + "251371071.pcd")) GTEST_SKIP() << "no " << kDir;
    source_ = load(kDir + "251371071.pcd");
    target_ = load(kDir + "251370668.pcd");
    relative_ = load_relative();
  }
  std::vector<Eigen::Vector3d> source_, target_;
  Eigen::Isometry3d relative_;
};

TEST_F(RealScanPair, ForwardMeetsTheBar) {
  VoxelMapRegistration reg;
  reg.set_target(target_);
  const RegistrationResult r = reg.align(source_);
  ASSERT_TRUE(r.converged) << to_string(r.status);
  const Error e = error(relative_, r.T_target_source);
  EXPECT_LT(e.t_m, 0.02);
  EXPECT_LT(e.r_deg, 0.2);
  // Identity is 0.5 m / 0.65° off: the estimate moved there, it did not stay put.
  EXPECT_GT(error(relative_, Eigen::Isometry3d::Identity()).t_m, 0.45);
  EXPECT_GT(r.inlier_ratio, 0.3);
  EXPECT_LT(r.rms_distance_m, 0.04);
  EXPECT_GT(r.source_points, 5000u);
  EXPECT_LT(r.source_points, 12000u);
  RecordProperty("error_m", std::to_string(e.t_m));
  RecordProperty("error_deg", std::to_string(e.r_deg));
  std::printf("forward: %.4f m %.4f deg, %d iterations, inliers %.3f, rms %.4f m\n", e.t_m, e.r_deg,
              r.iterations, r.inlier_ratio, r.rms_distance_m);
}

TEST_F(RealScanPair, InverseMeetsTheBar) {
  VoxelMapRegistration reg;
  reg.set_target(source_);
  const RegistrationResult r = reg.align(target_);
  ASSERT_TRUE(r.converged) << to_string(r.status);
  const Error e = error(relative_.inverse(), r.T_target_source);
  EXPECT_LT(e.t_m, 0.02);
  EXPECT_LT(e.r_deg, 0.2);
  EXPECT_GT(r.inlier_ratio, 0.3);
  std::printf("inverse: %.4f m %.4f deg, %d iterations, inliers %.3f, rms %.4f m\n", e.t_m, e.r_deg,
              r.iterations, r.inlier_ratio, r.rms_distance_m);
}

TEST_F(RealScanPair, FromAPerturbedGuess) {
  // 0.3 m and 2° off the published pose in another direction: same answer.
  VoxelMapRegistration reg;
  reg.set_target(target_);
  Eigen::Isometry3d guess = relative_;
  guess.translation() += Eigen::Vector3d(-0.2, 0.2, 0.1);
  guess.linear() = guess.linear() * Eigen::AngleAxisd(2.0 * M_PI / 180.0,
                                                      Eigen::Vector3d(0.3, -0.2, 1.0).normalized())
                                        .toRotationMatrix();
  const RegistrationResult r = reg.align(source_, guess);
  ASSERT_TRUE(r.ok()) << to_string(r.status);
  const Error e = error(relative_, r.T_target_source);
  EXPECT_LT(e.t_m, 0.02);
  EXPECT_LT(e.r_deg, 0.2);
}

}  // namespace
}  // namespace fire_livwo
