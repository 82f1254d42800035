// Memory stays bounded while a robot drives 1 km down a tunnel with the sliding local map.
#include <gtest/gtest.h>

#include <random>

#include "map_test_utils.hpp"

#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

using test::iso_point;

TEST(SlidingWindow, MemoryBoundedOverOneKilometre) {
  VoxelMapConfig cfg;
  cfg.local_map_half_size_m = 30.0;
  cfg.slide_threshold_m = 8.0;
  VoxelMap map(cfg);
  std::mt19937 rng(10);
  // Floor z = 0.1, ceiling z = 4.1, walls y = ±2.6: no surface on a voxel face.
  const double half_width = 2.6, floor_z = 0.1, height = 4.0, scan_range = 20.0;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.01);

  // Surface root voxels of this tunnel per metre: 2 walls (height/vs) + floor and ceiling
  // (2·half_width/vs), each per vs of length; everything inside the window's x extent.
  const double vs = cfg.voxel_size_m;
  const double per_metre =
      (2.0 * std::ceil(height / vs + 1) + 2.0 * std::ceil(2 * half_width / vs + 1)) / vs;
  const double bound = per_metre * (2.0 * cfg.local_map_half_size_m + 2.0 * vs);
  std::size_t max_voxels = 0, capacity_at_200m = 0, max_points = 0;
  std::vector<MapPoint> scan;
  for (int step = 0; step <= 1000; ++step) {
    const double x_robot = static_cast<double>(step);  // 1 m per scan
    scan.clear();
    for (int i = 0; i < 2000; ++i) {
      const double x = x_robot + scan_range * (2.0 * u01(rng) - 1.0);
      const double s = u01(rng);
      Eigen::Vector3d p;
      switch (i % 4) {
        case 0:
          p = Eigen::Vector3d(x, -half_width + g(rng), floor_z + height * s);
          break;
        case 1:
          p = Eigen::Vector3d(x, half_width + g(rng), floor_z + height * s);
          break;
        case 2:
          p = Eigen::Vector3d(x, half_width * (2 * s - 1), floor_z + g(rng));
          break;
        default:
          p = Eigen::Vector3d(x, half_width * (2 * s - 1), floor_z + height + g(rng));
          break;
      }
      scan.push_back(iso_point(p, 0.01));
    }
    map.insert(scan);
    const SlideResult sr = map.update_local_map(Eigen::Vector3d(x_robot, 0.0, 1.5));
    if (sr.moved) {
      // Nothing survives outside the window.
      for (const auto& e : map.export_planes()) {
        EXPECT_LE((voxel_center(e.voxel, vs) - sr.center).cwiseAbs().maxCoeff(),
                  cfg.local_map_half_size_m);
      }
    }
    const VoxelMapStats st = map.stats();
    max_voxels = std::max(max_voxels, st.root_voxels);
    max_points = std::max(max_points, st.points);
    if (step == 200) capacity_at_200m = st.node_pool_capacity;
  }
  const VoxelMapStats st = map.stats();
  EXPECT_LT(static_cast<double>(max_voxels), bound) << "per metre " << per_metre;
  // Without the window the map would hold every voxel ever created (~1 km of tunnel).
  EXPECT_GT(st.voxels_created, 10 * max_voxels);
  EXPECT_EQ(st.voxels_created - st.voxels_removed, st.root_voxels);
  // The node pool reuses freed slots: no growth after the first 200 m.
  EXPECT_LE(st.node_pool_capacity, capacity_at_200m + capacity_at_200m / 10);
  EXPECT_LT(max_points, static_cast<std::size_t>(bound) * cfg.max_points_per_node);
}

TEST(SlidingWindow, CentreMovesOnlyBeyondThreshold) {
  VoxelMapConfig cfg;
  cfg.local_map_half_size_m = 10.0;
  cfg.slide_threshold_m = 8.0;
  VoxelMap map(cfg);
  map.insert(iso_point(Eigen::Vector3d(0.1, 0.1, 0.1), 0.01));
  map.insert(iso_point(Eigen::Vector3d(-9.7, 0.1, 0.1), 0.01));
  EXPECT_TRUE(map.update_local_map(Eigen::Vector3d::Zero()).moved);  // first call
  EXPECT_EQ(map.num_voxels(), 2u);
  const SlideResult a = map.update_local_map(Eigen::Vector3d(7.9, 0.0, 0.0));
  EXPECT_FALSE(a.moved);
  EXPECT_EQ(map.num_voxels(), 2u);
  const SlideResult b = map.update_local_map(Eigen::Vector3d(8.1, 0.0, 0.0));
  EXPECT_TRUE(b.moved);
  EXPECT_EQ(b.voxels_removed, 1u);  // the voxel at x = -9.75 is 17.85 m from the new centre
  EXPECT_TRUE(map.contains(VoxelKey{0, 0, 0}));
  EXPECT_FALSE(map.contains(VoxelKey{-20, 0, 0}));
}

}  // namespace
}  // namespace fire_livwo
