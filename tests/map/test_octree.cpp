// Octree life cycle: first fit, split of non-planar nodes, incremental refit, freezing.
#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include "map_test_utils.hpp"

#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

using test::iso_point;
using test::plane_patch;

TEST(Octree, PlanarVoxelStaysARootPlane) {
  VoxelMap map;
  std::mt19937 rng(1);
  const auto pts = plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.3), Eigen::Vector3d::UnitX(),
                               Eigen::Vector3d::UnitY(), 0.24, 0.24, 30, 0.005);
  const InsertResult r = map.insert(pts);
  EXPECT_EQ(r.inserted, 30u);
  const auto planes = map.export_planes();
  ASSERT_EQ(planes.size(), 1u);
  EXPECT_EQ(planes[0].layer, 0);
  EXPECT_EQ(planes[0].voxel, (VoxelKey{0, 0, 0}));
  EXPECT_GT(std::abs(planes[0].plane.normal.z()), 0.999);
  EXPECT_NEAR(planes[0].plane.center.z(), 0.3, 0.005);
  // One batch: all 30 points are placed, then the node is fitted once with all of them.
  EXPECT_EQ(planes[0].plane.num_points, 30);
  EXPECT_EQ(map.stats().points, 30u);
}

TEST(Octree, BatchFillsAndSplitsWithoutLosingPoints) {
  // 200 points in one batch on two perpendicular surfaces of one root voxel: the root fills at
  // max_points_per_node mid-batch, splits, and the remaining points go to the children.
  VoxelMap map;
  std::mt19937 rng(4);
  auto pts = plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.1), Eigen::Vector3d::UnitX(),
                         Eigen::Vector3d::UnitY(), 0.24, 0.24, 100, 0.002);
  const auto wall = plane_patch(rng, Eigen::Vector3d(0.1, 0.25, 0.25), Eigen::Vector3d::UnitY(),
                                Eigen::Vector3d::UnitZ(), 0.24, 0.24, 100, 0.002);
  pts.insert(pts.end(), wall.begin(), wall.end());
  std::shuffle(pts.begin(), pts.end(), rng);
  const InsertResult r = map.insert(pts);
  EXPECT_EQ(r.dropped(), 0u);
  EXPECT_GT(r.inserted, 150u);  // only points landing in frozen (full, planar) leaves are refused
  EXPECT_EQ(r.inserted + r.skipped_frozen, 200u);
  EXPECT_GE(map.export_planes().size(), 4u);
  EXPECT_EQ(map.stats().points, r.inserted);
}

TEST(Octree, FewPointsGiveNoPlane) {
  VoxelMapConfig cfg;
  VoxelMap map(cfg);
  std::mt19937 rng(2);
  const auto pts = plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.3), Eigen::Vector3d::UnitX(),
                               Eigen::Vector3d::UnitY(), 0.2, 0.2, cfg.min_points_to_fit, 0.001);
  map.insert(pts);
  EXPECT_TRUE(map.export_planes().empty());
  map.insert(iso_point(Eigen::Vector3d(0.1, 0.4, 0.3), 0.001));  // one more: first fit
  EXPECT_EQ(map.export_planes().size(), 1u);
}

TEST(Octree, CornerSplitsIntoPlanarChildren) {
  // Two perpendicular walls meeting inside one root voxel: not planar at layer 0, so the root
  // splits; the octants away from the edge hold single planes.
  VoxelMap map;
  std::mt19937 rng(3);
  std::vector<MapPoint> pts =
      plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.1), Eigen::Vector3d::UnitX(),
                  Eigen::Vector3d::UnitY(), 0.249, 0.249, 200, 0.002);  // floor z = 0.1
  const auto wall = plane_patch(rng, Eigen::Vector3d(0.1, 0.25, 0.25), Eigen::Vector3d::UnitY(),
                                Eigen::Vector3d::UnitZ(), 0.249, 0.249, 200, 0.002);  // x = 0.1
  pts.insert(pts.end(), wall.begin(), wall.end());
  std::shuffle(pts.begin(), pts.end(), rng);
  map.insert(pts);
  const auto planes = map.export_planes();
  ASSERT_GE(planes.size(), 4u);
  int floor_planes = 0, wall_planes = 0;
  for (const auto& p : planes) {
    EXPECT_GE(p.layer, 1);
    EXPECT_LE(p.layer, 2);
    // Layer-2 nodes (0.125 m) at the edge hold an L of both walls, which an absolute planarity
    // threshold of 0.0025 m² (FAST-LIVO2) may accept; the layer-1 octants are unambiguous.
    if (p.layer != 1) continue;
    if (std::abs(p.plane.normal.z()) > 0.99) {
      ++floor_planes;
      EXPECT_NEAR(p.plane.center.z(), 0.1, 0.01);
    } else if (std::abs(p.plane.normal.x()) > 0.99) {
      ++wall_planes;
      EXPECT_NEAR(p.plane.center.x(), 0.1, 0.01);
    } else {
      ADD_FAILURE() << "a plane mixes floor and wall: n = " << p.plane.normal.transpose();
    }
  }
  EXPECT_GE(floor_planes, 2);
  EXPECT_GE(wall_planes, 2);

  // max_layer = 0: no split, the corner stays a non-planar root.
  VoxelMapConfig flat;
  flat.max_layer = 0;
  VoxelMap map0(flat);
  map0.insert(pts);
  EXPECT_TRUE(map0.export_planes().empty());
}

TEST(Octree, IncrementalRefitEveryNPointsThenFreeze) {
  VoxelMapConfig cfg;
  cfg.min_points_to_fit = 5;
  cfg.refit_every_points = 5;
  cfg.max_points_per_node = 30;
  VoxelMap map(cfg);
  std::mt19937 rng(4);
  const auto pts = plane_patch(rng, Eigen::Vector3d(0.25, 0.25, 0.25), Eigen::Vector3d::UnitX(),
                               Eigen::Vector3d::UnitY(), 0.24, 0.24, 60, 0.003);
  std::vector<int> fitted_counts;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const InsertResult r = map.insert(pts[i]);
    const auto planes = map.export_planes();
    const int n = planes.empty() ? 0 : planes[0].plane.num_points;
    if (fitted_counts.empty() || fitted_counts.back() != n) fitted_counts.push_back(n);
    if (i < 30) {
      EXPECT_EQ(r.inserted, 1u) << i;
    } else {
      EXPECT_EQ(r.skipped_frozen, 1u) << i;  // frozen at 30 points
    }
  }
  // First fit at 6 points (> 5), then every 5 new points, last refit at the freeze (30).
  EXPECT_EQ(fitted_counts, (std::vector<int>{0, 6, 11, 16, 21, 26, 30}));
  EXPECT_EQ(map.stats().points, 30u);
}

}  // namespace
}  // namespace fire_livwo
