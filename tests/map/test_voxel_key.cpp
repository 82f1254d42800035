#include <gtest/gtest.h>

#include <unordered_set>

#include <fire_livwo/map/voxel_key.hpp>

namespace fire_livwo {
namespace {

TEST(VoxelKey, FloorNotTruncationForNegativeCoordinates) {
  const double vs = 0.5;
  const VoxelKey a = voxel_key_of(Eigen::Vector3d(0.2, -0.2, -0.5), vs);
  EXPECT_EQ(a.x, 0);
  EXPECT_EQ(a.y, -1);
  EXPECT_EQ(a.z, -1);  // exact negative multiple: VoxelMap's "-1 then truncate" gives -2
  const VoxelKey b = voxel_key_of(Eigen::Vector3d(-0.5000001, 0.4999999, 0.5), vs);
  EXPECT_EQ(b.x, -2);
  EXPECT_EQ(b.y, 0);
  EXPECT_EQ(b.z, 1);
  const VoxelKey c = voxel_key_of(Eigen::Vector3d(-1234.26, 987.6, -0.0), vs);
  EXPECT_EQ(c.x, -2469);
  EXPECT_EQ(c.y, 1975);
  EXPECT_EQ(c.z, 0);
}

TEST(VoxelKey, PointLiesInsideItsVoxelBox) {
  const double vs = 0.37;
  for (int i = -500; i <= 500; ++i) {
    const Eigen::Vector3d p(0.0137 * i, -0.291 * i, 1e-3 * i * i - 100.0);
    const VoxelKey k = voxel_key_of(p, vs);
    const Eigen::Vector3d lo = voxel_min_corner(k, vs);
    for (int a = 0; a < 3; ++a) {
      EXPECT_LE(lo[a], p[a] + 1e-12);
      EXPECT_LT(p[a], lo[a] + vs + 1e-12);
    }
    EXPECT_LE((voxel_center(k, vs) - p).cwiseAbs().maxCoeff(), 0.5 * vs + 1e-12);
  }
}

TEST(VoxelKey, HashSpreadsNeighbouringKeys) {
  std::unordered_set<std::size_t> hashes;
  VoxelKeyHash h;
  for (int x = -20; x < 20; ++x)
    for (int y = -20; y < 20; ++y)
      for (int z = -20; z < 20; ++z) hashes.insert(h(VoxelKey{x, y, z}));
  EXPECT_EQ(hashes.size(), 64000u);  // no collision around the origin
  EXPECT_NE(VoxelKey({1, 2, 3}), VoxelKey({3, 2, 1}));
}

}  // namespace
}  // namespace fire_livwo
