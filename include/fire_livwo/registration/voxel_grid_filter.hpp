#pragma once
/// @file Voxel-grid downsampling of a point cloud for registration: one point per occupied cell,
/// the one closest to the cell centre (a real measurement, so the sensor noise model still holds
/// for it; a centroid of two surfaces would lie on neither). Deterministic: cells come out in the
/// order of their first point.

#include <fire_livwo/map/detail/voxel_table.hpp>
#include <fire_livwo/map/voxel_key.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace fire_livwo {

/// Indices (into `points`) of the points kept by a voxel grid of edge `cell_m` (m); `cell_m` ≤ 0
/// keeps every finite point. Non-finite points are never kept.
inline std::vector<std::size_t> voxel_grid_indices(const std::vector<Eigen::Vector3d>& points,
                                                   double cell_m) {
  std::vector<std::size_t> keep;
  keep.reserve(points.size());
  if (!(cell_m > 0.0)) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].allFinite()) keep.push_back(i);
    }
    return keep;
  }
  detail::VoxelTable<std::size_t> cell_of;  // key → slot in `keep`
  cell_of.reserve(points.size() / 4 + 16);
  std::vector<double> best_d2;
  const double inv = 1.0 / cell_m;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() * inv > 1e15) continue;
    const VoxelKey k = voxel_key_of(p, cell_m);
    const double d2 = (p - voxel_center(k, cell_m)).squaredNorm();
    const auto [slot, added] = cell_of.try_emplace(k, keep.size());
    if (added) {
      keep.push_back(i);
      best_d2.push_back(d2);
    } else if (d2 < best_d2[*slot]) {
      best_d2[*slot] = d2;
      keep[*slot] = i;
    }
  }
  return keep;
}

}  // namespace fire_livwo
