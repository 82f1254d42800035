#pragma once
/// @file Voxel-grid downsampling of a point cloud for registration: the map module's
/// VoxelDownsampler (one point per occupied cell, the one closest to the cell centre, cells in the
/// order of their first point), plus "no grid" for a cell edge ≤ 0.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include <fire_livwo/map/voxel_downsample.hpp>

namespace fire_livwo {

/// Indices (into `points`) of the points kept by a voxel grid of edge `cell_m` (m); `cell_m` ≤ 0
/// keeps every finite point. Non-finite points, and points more than 2²⁰ cells from the origin
/// along an axis (cell keys pack into 21 bits per axis), are never kept.
inline std::vector<std::size_t> voxel_grid_indices(const std::vector<Eigen::Vector3d>& points,
                                                   double cell_m) {
  std::vector<std::size_t> keep;
  if (!(cell_m > 0.0)) {
    keep.reserve(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].allFinite()) keep.push_back(i);
    }
    return keep;
  }
  VoxelDownsampler(cell_m).apply(points, keep);
  return keep;
}

}  // namespace fire_livwo
