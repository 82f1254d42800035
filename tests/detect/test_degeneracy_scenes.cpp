// The detector on simulated LiDAR scans, through the whole chain the odometry uses: a ray-cast
// scan builds a VoxelMap, a second scan (other rays, other noise) is associated with find_plane(),
// and the matched (point, plane normal, σ) triples build H_G.
//  - a straight featureless corridor (two walls, floor, roof): nothing constrains the axis, so
//    O_G exceeds the threshold and v_p3 lies along the corridor;
//  - the same tunnel with support ribs every 3 m, and a furnished room: below the threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include "detect/scene_raycast.hpp"

namespace fire_livwo {
namespace {

using test::corridor;
using test::Rect;
using test::ribbed_tunnel;
using test::room;
using test::scan;

struct SceneResult {
  GeometricDegeneracyResult det;
  Eigen::Vector3d axis_G;  // the scene's x axis in G
  std::size_t matched = 0, points = 0;
};

SceneResult run_scene(const std::vector<Rect>& scene) {
  // The scene sits in G rotated (yaw 35°, pitch 4°) and shifted; the body is yawed 10° in it.
  const Eigen::Matrix3d R_G_C = so3::Exp(Eigen::Vector3d(0, 0, 35.0 * M_PI / 180)) *
                                so3::Exp(Eigen::Vector3d(0, 4.0 * M_PI / 180, 0));
  const Eigen::Matrix3d R_C_I = so3::Exp(Eigen::Vector3d(0, 0, 10.0 * M_PI / 180));
  ScanPose pose;
  pose.R_G_I = R_G_C * R_C_I;
  pose.p_G_I = Eigen::Vector3d(5.0, -3.0, 1.0);

  VoxelMap map;
  LidarNoiseModel lidar;
  lidar.range_sigma_m = 0.015;
  map.insert_scan(scan(scene, R_C_I, 0.0, 0.4, 1), lidar, pose);
  map.insert_scan(scan(scene, R_C_I, 0.2, 0.4, 2), lidar, pose);

  SceneResult out;
  out.axis_G = R_G_C.col(0);
  GeometricHessianAccumulator acc;
  const std::vector<Eigen::Vector3d> query = scan(scene, R_C_I, 0.1, 0.8, 3);
  out.points = query.size();
  for (const Eigen::Vector3d& p_I : query) {
    const MapPoint m = to_world(p_I, lidar.covariance(p_I), pose, PointSource::kLidar);
    PlaneMatch match;
    if (!map.find_plane(m, match)) continue;
    ++out.matched;
    acc.add_point(m.p_G, match.normal, std::sqrt(match.sigma_sq_m2), pose.R_G_I, pose.p_G_I);
  }
  out.det = GeometricDegeneracyDetector().evaluate(acc);
  return out;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

TEST(DegeneracyScenes, FeaturelessCorridorIsDegenerateAlongItsAxis) {
  const SceneResult s = run_scene(corridor());
  ASSERT_GT(s.matched, s.points / 2) << "matched " << s.matched << " of " << s.points;
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_TRUE(r.degenerate) << "O_G " << r.observability;
  EXPECT_GT(r.observability, r.threshold);
  EXPECT_GT(r.s_p(), 40.0) << "s_p " << r.s_p() << " s_r " << r.s_r();
  EXPECT_LT(angle_deg(r.v_p3(), s.axis_G), 10.0) << "v_p3 " << r.v_p3().transpose();
  RecordProperty("s_p", std::to_string(r.s_p()));
  RecordProperty("s_r", std::to_string(r.s_r()));
}

TEST(DegeneracyScenes, RibbedTunnelIsWellConstrained) {
  const SceneResult s = run_scene(ribbed_tunnel());
  ASSERT_GT(s.matched, s.points / 2);
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_FALSE(r.degenerate) << "O_G " << r.observability << " s_p " << r.s_p() << " s_r "
                             << r.s_r();
  EXPECT_LT(r.observability, 40.0);
}

TEST(DegeneracyScenes, FurnishedRoomIsWellConstrained) {
  const SceneResult s = run_scene(room());
  ASSERT_GT(s.matched, s.points / 2);
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_FALSE(r.degenerate) << "O_G " << r.observability << " s_p " << r.s_p() << " s_r "
                             << r.s_r();
  EXPECT_LT(r.observability, 40.0);
}

}  // namespace
}  // namespace fire_livwo
