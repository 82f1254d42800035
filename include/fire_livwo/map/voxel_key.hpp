#pragma once
/// @file Integer root-voxel coordinates and their hash.
///
/// A world point p (metres) lies in the root voxel floor(p / voxel_size) on every axis. floor, not
/// truncation: truncation maps -0.2 m and +0.2 m to the same voxel 0 (VoxelMap and FAST-LIVO2 patch
/// this by subtracting 1 from negative coordinates before truncating, which still puts exact
/// negative multiples of the voxel size, e.g. -0.5 m, one voxel too low).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fire_livwo {

/// Integer coordinates of a root voxel, in voxel units (not metres).
struct VoxelKey {
  std::int64_t x = 0;  ///< floor(p_x / voxel_size)
  std::int64_t y = 0;  ///< floor(p_y / voxel_size)
  std::int64_t z = 0;  ///< floor(p_z / voxel_size)

  /// Component-wise equality.
  friend bool operator==(const VoxelKey& a, const VoxelKey& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
  /// Component-wise inequality.
  friend bool operator!=(const VoxelKey& a, const VoxelKey& b) { return !(a == b); }
};

/// Hash of a VoxelKey for std::unordered_map: the sum of each coordinate times a distinct large
/// odd 64-bit constant (a sum, not a XOR: with negative coordinates XOR-ed products collide —
/// 5090 distinct values over a 20³ block of keys around the origin), then a 64-bit avalanche
/// (MurmurHash3 finaliser) so that neighbouring keys spread over the buckets.
struct VoxelKeyHash {
  /// Hash value of `k`.
  std::size_t operator()(const VoxelKey& k) const noexcept {
    std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ULL;
    h += static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4FULL;
    h += static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ULL;
    h ^= h >> 33U;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33U;
    h *= 0xc4ceb9fe1a85ec53ULL;
    h ^= h >> 33U;
    return static_cast<std::size_t>(h);
  }
};

/// Root-voxel key of the world point `p_G` (metres) for voxels of edge `voxel_size_m`.
/// The caller guarantees finite coordinates with |p / voxel_size| < 2^62 (VoxelMap::insert drops
/// points beyond VoxelMapConfig::max_abs_coordinate_m before calling this).
inline VoxelKey voxel_key_of(const Eigen::Vector3d& p_G, double voxel_size_m) {
  const double inv = 1.0 / voxel_size_m;
  return VoxelKey{static_cast<std::int64_t>(std::floor(p_G.x() * inv)),
                  static_cast<std::int64_t>(std::floor(p_G.y() * inv)),
                  static_cast<std::int64_t>(std::floor(p_G.z() * inv))};
}

/// World coordinates (metres) of the minimum corner of the root voxel `k`.
inline Eigen::Vector3d voxel_min_corner(const VoxelKey& k, double voxel_size_m) {
  return Eigen::Vector3d(static_cast<double>(k.x), static_cast<double>(k.y),
                         static_cast<double>(k.z)) *
         voxel_size_m;
}

/// World coordinates (metres) of the centre of the root voxel `k`.
inline Eigen::Vector3d voxel_center(const VoxelKey& k, double voxel_size_m) {
  return voxel_min_corner(k, voxel_size_m) + Eigen::Vector3d::Constant(0.5 * voxel_size_m);
}

}  // namespace fire_livwo
