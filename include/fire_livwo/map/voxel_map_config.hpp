#pragma once
/// @file Configuration of the VoxelMap, with units in the key names and a validation function.
///
/// Defaults follow the paper (§V-A: root voxel 0.5 m) and FAST-LIVO2's avia.yaml / VoxelMap
/// (refit every 5 points, freeze at 50, λ0 < 0.0025 m², 3σ gate, local map of ±100 voxels moved
/// every 8 m, 5 points to fit a root node), with a planarity test relative to the sensor noise,
/// more points at the finer layer (12 instead of 5) and one split layer instead of two (ours: the
/// rates are measured in tests/map/test_planarity_rates.cpp); see docs/map.md.

#include <algorithm>
#include <cmath>

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/map/plane_match.hpp>

namespace fire_livwo {

/// VoxelMap parameters. Every key names its unit (`_m`, `_m2`) or is a count / factor.
struct VoxelMapConfig {
  /// Edge of a root voxel (m). Octree layer l has nodes of edge voxel_size_m / 2^l.
  double voxel_size_m = 0.5;
  /// Deepest octree layer (0 = root only). 1 gives 0.5 / 0.25 m nodes (VoxelMap / FAST-LIVO2: 2,
  /// down to 0.125 m). Under 2 cm range noise a 0.125 m node cannot tell a plane from a random
  /// cloud at any point count (a plane facing the sensor is a 2 cm slab in a 12.5 cm node; at
  /// 21 points 1 % of clouds but only 63 % of planes pass, tests/map/test_planarity_rates.cpp).
  int max_layer = 1;
  /// A root node (layer 0) is first fitted (plane test, split) when it holds more than this many
  /// points; a node of layer l needs more than min_points_to_fit · fit_points_growth_per_layer^l
  /// (rounded down): see min_points_to_fit_at(). 5 as VoxelMap: one scan downsampled on a 0.2 m
  /// grid gives a 0.5 m wall voxel ≈ 6 points, and 7 points left the LIO's first map without
  /// planes (tests/fusion/test_lio_synthetic: 0 of 29 frames matched). At 6 points 3.8 % of smoke
  /// clouds pass (7 points: 1.2 %); a refit at 11 points drops them.
  int min_points_to_fit = 5;
  /// Growth of the fit threshold per octree layer (≥ 1; 1 = the same count at every layer, as
  /// VoxelMap). Default 2.5 gives 5 / 12 at 0.5 / 0.25 m, i.e. fits from 6 / 13 points: 3.8 % /
  /// 0.8 % of smoke clouds against 98.6 % / 98.8 % of planes; 0.25 m nodes fitted from 11 points
  /// keep only 97.4 % of planes, from 6 points they pass 20 % of the clouds
  /// (tests/map/test_planarity_rates.cpp).
  double fit_points_growth_per_layer = 2.5;
  /// A fitted node is refitted after this many new points (incremental refit).
  int refit_every_points = 5;
  /// A node freezes (stops accepting points, plane fixed) when it holds this many points.
  int max_points_per_node = 50;
  /// Planarity: λ0 (variance along the normal) below this (m²). An upper bound only: the
  /// noise-relative test below is the one that separates planes from clouds.
  double planarity_max_min_eigenvalue_m2 = 0.0025;
  /// Planarity: λ0 below this factor times the points' mean sensor variance along the normal,
  /// mean_i(u0ᵀ C_i u0) (unit-free; ≈ χ²(N−3)/N for a true plane, so 3 keeps ≥ 98 % of resolvable
  /// planes). 0 disables (absolute test only).
  double planarity_noise_k = 3.0;
  /// Planarity: the in-plane spread λ1 must exceed this times the mean point variance along the
  /// same axis (the plane's second axis is geometry, not range noise; see fit_plane()). 0 disables.
  double planarity_min_mid_to_noise_ratio = 4.0;
  /// Match gate: |d| < gate_sigma_k · σ.
  double gate_sigma_k = 3.0;
  /// Match gate: in-plane distance ≤ gate_radius_k · √λ_max.
  double gate_radius_k = 3.0;
  /// Neighbour-voxel fallback: a point within this distance (m) of a face of its root voxel also
  /// searches the voxel(s) across that face (and the edge/corner voxels between such faces).
  /// Must lie in [0, voxel_size_m / 2]. Default: a quarter voxel.
  double neighbor_margin_m = 0.125;
  /// Sliding local map: root voxels whose centre is farther than this (m, per axis) from the
  /// local-map centre are dropped (FAST-LIVO2: 100 voxels).
  double local_map_half_size_m = 50.0;
  /// Sliding local map: the centre moves to the robot when it is this far (m) from it.
  double slide_threshold_m = 8.0;
  /// Points closer than this to their sensor are dropped as zero-range returns (m).
  double min_range_m = 0.01;
  /// Points with any |coordinate| beyond this (m) are dropped as out of range (also keeps voxel
  /// keys far from integer overflow).
  double max_abs_coordinate_m = 1.0e6;

  /// Carry the scan-pose covariance of a plane's points once per plane (Plane::pose_covariance,
  /// added to the distance variance σ²). false drops it: planes then carry the sensor noise only.
  bool carry_pose_covariance = true;

  /// The match gate these settings describe.
  MatchGate gate() const { return MatchGate{gate_sigma_k, gate_radius_k}; }

  /// The planarity test these settings describe.
  PlanarityTest planarity() const {
    PlanarityTest t;
    t.max_min_eigenvalue_m2 = planarity_max_min_eigenvalue_m2;
    t.min_eigenvalue_noise_k = planarity_noise_k;
    t.min_mid_to_noise_ratio = planarity_min_mid_to_noise_ratio;
    return t;
  }

  /// Fit threshold of an octree layer: a node of `layer` is fitted when it holds more points than
  /// this, min_points_to_fit · fit_points_growth_per_layer^layer (rounded down), at most
  /// max_points_per_node − 1 so that every layer can fit before it freezes.
  int min_points_to_fit_at(int layer) const {
    const double n = std::floor(static_cast<double>(min_points_to_fit) *
                                std::pow(fit_points_growth_per_layer, layer));
    return static_cast<int>(std::min(n, static_cast<double>(max_points_per_node - 1)));
  }
};

/// Throws std::invalid_argument naming the offending key and its value
/// (e.g. "VoxelMapConfig.voxel_size_m = -1: must be finite and > 0").
inline void validate(const VoxelMapConfig& c) {
  constexpr const char* kOwner = "VoxelMapConfig";
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  detail::require(positive(c.voxel_size_m), kOwner, "voxel_size_m", c.voxel_size_m,
                  "must be finite and > 0");
  detail::require(c.max_layer >= 0 && c.max_layer <= 8, kOwner, "max_layer", c.max_layer,
                  "must be in [0, 8]");
  detail::require(c.min_points_to_fit >= 3, kOwner, "min_points_to_fit", c.min_points_to_fit,
                  "must be >= 3");
  detail::require(std::isfinite(c.fit_points_growth_per_layer) &&
                      c.fit_points_growth_per_layer >= 1.0 && c.fit_points_growth_per_layer <= 16.0,
                  kOwner, "fit_points_growth_per_layer", c.fit_points_growth_per_layer,
                  "must be in [1, 16]");
  detail::require(c.refit_every_points >= 1, kOwner, "refit_every_points", c.refit_every_points,
                  "must be >= 1");
  detail::require(c.max_points_per_node > c.min_points_to_fit, kOwner, "max_points_per_node",
                  c.max_points_per_node, "must be > min_points_to_fit");
  detail::require(positive(c.planarity_max_min_eigenvalue_m2), kOwner,
                  "planarity_max_min_eigenvalue_m2", c.planarity_max_min_eigenvalue_m2,
                  "must be finite and > 0");
  detail::require(std::isfinite(c.planarity_noise_k) && c.planarity_noise_k >= 0.0, kOwner,
                  "planarity_noise_k", c.planarity_noise_k, "must be finite and >= 0");
  detail::require(std::isfinite(c.planarity_min_mid_to_noise_ratio) &&
                      c.planarity_min_mid_to_noise_ratio >= 0.0,
                  kOwner, "planarity_min_mid_to_noise_ratio", c.planarity_min_mid_to_noise_ratio,
                  "must be finite and >= 0");
  detail::require(positive(c.gate_sigma_k), kOwner, "gate_sigma_k", c.gate_sigma_k,
                  "must be finite and > 0");
  detail::require(positive(c.gate_radius_k), kOwner, "gate_radius_k", c.gate_radius_k,
                  "must be finite and > 0");
  detail::require(std::isfinite(c.neighbor_margin_m) && c.neighbor_margin_m >= 0.0 &&
                      c.neighbor_margin_m <= 0.5 * c.voxel_size_m,
                  kOwner, "neighbor_margin_m", c.neighbor_margin_m,
                  "must be in [0, voxel_size_m / 2]");
  detail::require(positive(c.local_map_half_size_m) && c.local_map_half_size_m >= c.voxel_size_m,
                  kOwner, "local_map_half_size_m", c.local_map_half_size_m,
                  "must be finite and >= voxel_size_m");
  detail::require(std::isfinite(c.slide_threshold_m) && c.slide_threshold_m >= 0.0, kOwner,
                  "slide_threshold_m", c.slide_threshold_m, "must be finite and >= 0");
  detail::require(std::isfinite(c.min_range_m) && c.min_range_m >= 0.0, kOwner, "min_range_m",
                  c.min_range_m, "must be finite and >= 0");
  detail::require(
      positive(c.max_abs_coordinate_m) && c.max_abs_coordinate_m / c.voxel_size_m < 1.0e15, kOwner,
      "max_abs_coordinate_m", c.max_abs_coordinate_m, "must be finite, > 0 and < 1e15 voxels");
}

}  // namespace fire_livwo
