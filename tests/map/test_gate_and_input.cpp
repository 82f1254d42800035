// The probabilistic gate, LiDAR vs radar point uncertainty, and bad input.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "map_test_utils.hpp"

#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

using test::iso_point;
using test::plane_patch;

class GateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(5);
    // Floor z = 0.2 over most of voxel (0, 0, 0).
    map_.insert(plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.2), Eigen::Vector3d::UnitX(),
                            Eigen::Vector3d::UnitY(), 0.2, 0.2, 40, 0.002));
    const auto planes = map_.export_planes();
    ASSERT_EQ(planes.size(), 1u);
    plane_ = planes[0].plane;
  }
  // σ² the gate must use for the point p with covariance C (computed here from the definition).
  double sigma_sq(const Eigen::Vector3d& p, const Eigen::Matrix3d& C) const {
    Eigen::Matrix<double, 6, 1> J;
    J << p - plane_.center, -plane_.normal;
    return J.dot(plane_.covariance * J) + plane_.normal.dot(C * plane_.normal);
  }
  VoxelMap map_;
  Plane plane_;
};

TEST_F(GateTest, AcceptsWithinKSigmaRejectsBeyond) {
  const Eigen::Matrix3d C = Eigen::Matrix3d::Identity() * 0.01 * 0.01;
  const Eigen::Vector3d on = plane_.center;
  const double s = std::sqrt(sigma_sq(on, C));
  PlaneMatch m;
  // 2σ from the plane: accepted, with the documented distance and σ².
  const Eigen::Vector3d p2 = on + 2.0 * s * plane_.normal;
  ASSERT_TRUE(map_.find_plane(p2, C, m));
  EXPECT_NEAR(m.distance_m, 2.0 * s, 1e-9);
  EXPECT_NEAR(m.sigma_sq_m2, sigma_sq(p2, C), 1e-15);
  EXPECT_EQ(m.plane_covariance, plane_.covariance);
  EXPECT_EQ(m.normal, plane_.normal);
  EXPECT_EQ(m.center, plane_.center);
  EXPECT_EQ(m.layer, 0);
  EXPECT_FALSE(m.from_neighbor);
  // Opposite side: negative signed distance.
  ASSERT_TRUE(map_.find_plane(on - 2.0 * s * plane_.normal, C, m));
  EXPECT_NEAR(m.distance_m, -2.0 * s, 1e-9);
  // 3.5σ: rejected with the default k = 3, accepted with k = 4.
  const Eigen::Vector3d p35 =
      on + 3.5 * std::sqrt(sigma_sq(on + 3.5 * s * plane_.normal, C)) * plane_.normal;
  EXPECT_FALSE(map_.find_plane(p35, C, m));
  MatchGate wide;
  wide.sigma_k = 4.0;
  EXPECT_TRUE(match_plane(plane_, p35, C, wide, m));
}

TEST_F(GateTest, InPlaneDistanceGate) {
  // A small patch in voxel (1, 0, 0): the point above the patch matches, one 0.3 m beside it
  // (still in the voxel, on the plane) is beyond 3·radius and does not.
  VoxelMap map;
  std::mt19937 rng(6);
  map.insert(plane_patch(rng, Eigen::Vector3d(0.58, 0.08, 0.2), Eigen::Vector3d::UnitX(),
                         Eigen::Vector3d::UnitY(), 0.04, 0.04, 30, 0.001));
  const auto planes = map.export_planes();
  ASSERT_EQ(planes.size(), 1u);
  ASSERT_LT(3.0 * planes[0].plane.radius_m, 0.3);
  const Eigen::Matrix3d C = Eigen::Matrix3d::Identity() * 1e-4;
  PlaneMatch m;
  EXPECT_TRUE(map.find_plane(Eigen::Vector3d(0.59, 0.09, 0.2), C, m));
  EXPECT_FALSE(map.find_plane(Eigen::Vector3d(0.88, 0.38, 0.2), C, m));
}

TEST_F(GateTest, RadarPointsGetAWiderGateThanLidarPoints) {
  // The same geometric offset from the plane, measured from a sensor 10 m away (perpendicular to
  // the plane's normal): LiDAR's small covariance rejects it, radar's large one accepts it.
  ScanPose pose;
  pose.p_G_I = Eigen::Vector3d(10.25, 0.25, 0.25);
  const Eigen::Vector3d p_G = plane_.center + 0.08 * plane_.normal;
  const Eigen::Vector3d p_S = p_G - pose.p_G_I;
  const MapPoint lidar =
      to_world(p_S, LidarNoiseModel{}.covariance(p_S), pose, PointSource::kLidar);
  const MapPoint radar =
      to_world(p_S, RadarNoiseModel{}.covariance(p_S), pose, PointSource::kRadar);
  PlaneMatch m;
  EXPECT_FALSE(map_.find_plane(lidar, m));
  ASSERT_TRUE(map_.find_plane(radar, m));
  EXPECT_GT(m.sigma_sq_m2, 0.08 * 0.08 / 9.0);
}

TEST(BadInput, NonFiniteAndZeroRangePointsAreDroppedAndCounted) {
  VoxelMap map;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> scan;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < 100; ++i) scan.emplace_back(3.1, u(rng), u(rng));  // a wall ahead
  scan.emplace_back(nan, 0.0, 1.0);
  scan.emplace_back(1.0, inf, 1.0);
  scan.emplace_back(1.0, 0.0, -inf);
  scan.emplace_back(0.0, 0.0, 0.0);
  scan.emplace_back(1e-4, 0.0, 0.0);  // inside min_range_m = 0.01
  scan.emplace_back(1e30, 0.0, 0.0);  // would overflow the voxel key
  const InsertResult r = map.insert_scan(scan, LidarNoiseModel{}, ScanPose{});
  EXPECT_EQ(r.inserted + r.skipped_frozen, 100u);
  EXPECT_EQ(r.dropped_non_finite, 3u);
  EXPECT_EQ(r.dropped_zero_range, 2u);
  EXPECT_EQ(r.dropped_out_of_range, 1u);
  EXPECT_EQ(r.dropped(), 6u);
  EXPECT_EQ(map.stats().points, r.inserted);
  for (const auto& p : map.export_points()) {
    EXPECT_TRUE(p.p_G.allFinite());
    EXPECT_EQ(p.source, PointSource::kLidar);
  }

  // A NaN covariance or a NaN pose: dropped as non-finite, map unchanged.
  MapPoint bad = iso_point(Eigen::Vector3d(1.0, 1.0, 1.0), 0.01);
  bad.cov_G(1, 2) = nan;
  EXPECT_EQ(map.insert(bad).dropped_non_finite, 1u);
  ScanPose nan_pose;
  nan_pose.cov_pose(0, 0) = nan;
  const InsertResult rp = map.insert_scan(scan, RadarNoiseModel{}, nan_pose);
  EXPECT_EQ(rp.inserted, 0u);
  EXPECT_EQ(rp.dropped_non_finite, 104u);  // 100 good + 3 bad + the far one
  EXPECT_EQ(map.stats().points, r.inserted);

  // Queries with bad input return "no match" and leave the output untouched.
  PlaneMatch m;
  m.distance_m = 42.0;
  EXPECT_FALSE(map.find_plane(Eigen::Vector3d(nan, 0.0, 0.0), Eigen::Matrix3d::Identity(), m));
  EXPECT_FALSE(map.find_plane(Eigen::Vector3d(3.0, 0.0, 0.0), Eigen::Matrix3d::Constant(inf), m));
  EXPECT_FALSE(map.find_plane(Eigen::Vector3d(1e300, 0.0, 0.0), Eigen::Matrix3d::Identity(), m));
  EXPECT_EQ(m.distance_m, 42.0);
  // ... while the good part of the scan is usable.
  EXPECT_TRUE(
      map.find_plane(Eigen::Vector3d(3.1, 0.05, 0.05), Eigen::Matrix3d::Identity() * 1e-4, m));
  // The sliding window ignores a non-finite robot position.
  EXPECT_FALSE(map.update_local_map(Eigen::Vector3d(nan, 0.0, 0.0)).moved);
  EXPECT_GT(map.num_voxels(), 0u);
}

TEST(BadInput, EmptyMapAndEmptyScan) {
  VoxelMap map;
  PlaneMatch m;
  EXPECT_FALSE(map.find_plane(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), m));
  const InsertResult r =
      map.insert_scan(std::vector<Eigen::Vector3d>{}, LidarNoiseModel{}, ScanPose{});
  EXPECT_EQ(r.inserted + r.dropped() + r.skipped_frozen, 0u);
  EXPECT_TRUE(map.export_points().empty());
  EXPECT_TRUE(map.export_planes().empty());
}

}  // namespace
}  // namespace fire_livwo
