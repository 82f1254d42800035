#pragma once
/// @file Voxel-grid downsampling (LIO scans, registration clouds) with a reusable open-addressing
/// hash grid: one point per cell, the one closest to the cell centre (a real measurement, so its
/// noise model still holds; a centroid of points from two surfaces would lie on neither).
/// Deterministic: cells come out in the order of their first point. No allocation once the buffers
/// have grown.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fire_livwo {

/// Downsamples point sets onto a grid of cubic cells.
class VoxelDownsampler {
 public:
  /// @param leaf_m cell edge (m), finite and > 0
  explicit VoxelDownsampler(double leaf_m) { set_leaf(leaf_m); }

  /// Changes the cell edge (m). Throws std::invalid_argument naming the value.
  void set_leaf(double leaf_m) {
    if (!(leaf_m > 0.0) || !std::isfinite(leaf_m)) {
      throw std::invalid_argument("VoxelDownsampler: leaf_m must be finite and > 0, got " +
                                  std::to_string(leaf_m));
    }
    leaf_ = leaf_m;
    inv_leaf_ = 1.0 / leaf_m;
  }
  /// The cell edge (m).
  double leaf() const { return leaf_; }

  /// Writes into `keep` the indices (into `points`) of the kept points, one per occupied cell.
  /// Points must be finite and within ±2²⁰ cells of the origin (callers filter them first);
  /// others are skipped.
  void apply(const std::vector<Eigen::Vector3d>& points, std::vector<std::size_t>& keep) {
    keep.clear();
    // The table grows with the occupied cells, not with the input: a 70 000-point scan on a
    // 0.1 m grid fills ~30 000 cells, so sizing it for 2·N points (4 MB) cost cache and page
    // misses that doubled the registration's downsampling time (docs/benchmarks.md).
    std::size_t cap = 1024;
    while (cap < points.size() / 4) cap <<= 1;
    reset_table(cap);
    best_d2_.clear();
    cell_keys_.clear();
    constexpr double kLimit = 1048575.0;  // 2^20 − 1 cells: keys pack into 21 bits per axis
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d c = points[i] * inv_leaf_;
      const Eigen::Vector3d f(std::floor(c.x()), std::floor(c.y()), std::floor(c.z()));
      if (!f.allFinite() || f.cwiseAbs().maxCoeff() > kLimit) continue;
      const std::uint64_t key = pack(f);
      const double d2 = (c - f - Eigen::Vector3d::Constant(0.5)).squaredNorm();
      std::size_t h = static_cast<std::size_t>(mix(key)) & mask_;
      while (true) {
        Slot& s = slots_[h];
        if (s.cell < 0) {  // empty: a new cell
          s.key = key;
          s.cell = static_cast<std::int64_t>(keep.size());
          keep.push_back(i);
          best_d2_.push_back(d2);
          cell_keys_.push_back(key);
          if (2 * keep.size() > cap_) grow();  // load factor ≤ 1/2
          break;
        }
        if (s.key == key) {
          const auto cell = static_cast<std::size_t>(s.cell);
          if (d2 < best_d2_[cell]) {
            best_d2_[cell] = d2;
            keep[cell] = i;
          }
          break;
        }
        h = (h + 1) & mask_;
      }
    }
  }

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::int64_t cell = -1;
  };
  void reset_table(std::size_t cap) {
    if (slots_.size() < cap) slots_.resize(cap);
    std::fill(slots_.begin(), slots_.begin() + static_cast<std::ptrdiff_t>(cap), Slot{});
    cap_ = cap;
    mask_ = cap - 1;
  }
  /// Doubles the table and re-inserts every cell (keys in cell_keys_).
  void grow() {
    reset_table(2 * cap_);
    for (std::size_t cell = 0; cell < cell_keys_.size(); ++cell) {
      std::size_t h = static_cast<std::size_t>(mix(cell_keys_[cell])) & mask_;
      while (slots_[h].cell >= 0) h = (h + 1) & mask_;
      slots_[h] = Slot{cell_keys_[cell], static_cast<std::int64_t>(cell)};
    }
  }
  static std::uint64_t pack(const Eigen::Vector3d& f) {
    constexpr std::int64_t kOffset = 1 << 20;
    const auto ax = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.x()) + kOffset);
    const auto ay = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.y()) + kOffset);
    const auto az = static_cast<std::uint64_t>(static_cast<std::int64_t>(f.z()) + kOffset);
    return (ax << 42) | (ay << 21) | az;
  }
  static std::uint64_t mix(std::uint64_t k) {  // splitmix64 finaliser
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return k;
  }

  double leaf_ = 1.0;
  double inv_leaf_ = 1.0;
  std::vector<Slot> slots_;
  std::size_t cap_ = 0;   // slots in use (a power of two ≤ slots_.size())
  std::size_t mask_ = 0;  // cap_ − 1
  std::vector<double> best_d2_;
  std::vector<std::uint64_t> cell_keys_;  // key of every cell, for grow()
};

}  // namespace fire_livwo
