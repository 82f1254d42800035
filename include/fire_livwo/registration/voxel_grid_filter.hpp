#pragma once
/// @file Voxel-grid downsampling of a point cloud for registration: one point per occupied cell,
/// the one closest to the cell centre (a real measurement, so the sensor noise model still holds
/// for it; a centroid of two surfaces would lie on neither). Deterministic: cells come out in the
/// order of their first point.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Indices (into `points`) of the points kept by a voxel grid of edge `cell_m` (m); `cell_m` ≤ 0
/// keeps every finite point. Non-finite points, and points more than 2²⁰ cells from the origin
/// along an axis (cell keys pack into 21 bits per axis), are never kept.
inline std::vector<std::size_t> voxel_grid_indices(const std::vector<Eigen::Vector3d>& points,
                                                   double cell_m) {
  std::vector<std::size_t> keep;
  keep.reserve(points.size() / 4 + 16);
  if (!(cell_m > 0.0)) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].allFinite()) keep.push_back(i);
    }
    return keep;
  }
  // Open addressing on packed keys (16-byte slots, one probe sequence per point).
  struct Slot {
    std::uint64_t key;   // packed cell + 1 (0 = empty)
    std::uint32_t cell;  // index into keep / best_d2
  };
  std::size_t cap = 1024;
  while (cap < points.size() / 2) cap <<= 1;
  std::vector<Slot> slots(cap, Slot{0, 0});
  std::size_t mask = cap - 1;
  std::vector<double> best_d2;
  best_d2.reserve(keep.capacity());
  const double inv = 1.0 / cell_m;
  constexpr double kLimit = 1048575.0;  // 2^20 − 1
  constexpr std::int64_t kOffset = 1 << 20;
  const auto mix = [](std::uint64_t k) {  // splitmix64 finaliser
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return k;
  };
  const auto insert = [&](std::uint64_t key, std::uint32_t cell, std::vector<Slot>& table,
                          std::size_t m) {
    std::size_t h = static_cast<std::size_t>(mix(key)) & m;
    while (table[h].key != 0) h = (h + 1) & m;
    table[h] = Slot{key, cell};
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d c = points[i] * inv;
    const Eigen::Vector3d f(std::floor(c.x()), std::floor(c.y()), std::floor(c.z()));
    if (!f.allFinite() || f.cwiseAbs().maxCoeff() > kLimit) continue;
    const auto ax = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.x()) + kOffset);
    const auto ay = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.y()) + kOffset);
    const auto az = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.z()) + kOffset);
    const std::uint64_t key = ((ax << 42) | (ay << 21) | az) + 1;
    const double d2 = (c - f - Eigen::Vector3d::Constant(0.5)).squaredNorm();
    std::size_t h = static_cast<std::size_t>(mix(key)) & mask;
    while (slots[h].key != 0 && slots[h].key != key) h = (h + 1) & mask;
    if (slots[h].key == key) {
      const std::uint32_t cell = slots[h].cell;
      if (d2 < best_d2[cell]) {
        best_d2[cell] = d2;
        keep[cell] = i;
      }
      continue;
    }
    slots[h] = Slot{key, static_cast<std::uint32_t>(keep.size())};
    keep.push_back(i);
    best_d2.push_back(d2);
    if (2 * keep.size() > cap) {  // keep the load factor ≤ 1/2
      std::vector<Slot> bigger(2 * cap, Slot{0, 0});
      for (const Slot& s : slots) {
        if (s.key != 0) insert(s.key, s.cell, bigger, 2 * cap - 1);
      }
      slots.swap(bigger);
      cap *= 2;
      mask = cap - 1;
    }
  }
  return keep;
}

}  // namespace fire_livwo
