#pragma once
/// @file Settings of VoxelMapRegistration, with units in the key names and a validation function.
/// Defaults were chosen on the real scan pair of the project (docs/registration.md).

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/map/point_noise.hpp>
#include <fire_livwo/map/voxel_map_config.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {

/// How a source cloud is aligned to a target cloud; see docs/registration.md.
struct RegistrationConfig {
  /// Root voxel edge (m) of the finest target map (`fire_livwo register --voxel`).
  double voxel_size_m = 0.5;
  /// Coarse-to-fine pyramid: level k (k = levels−1 … 0) uses root voxels of voxel_size_m·2^k;
  /// 1 means the fine map only.
  int pyramid_levels = 1;
  /// Voxel-grid cell (m) for the source cloud: one point per cell (the one closest to the cell
  /// centre, a real measurement). 0 keeps every point.
  double source_voxel_m = 0.2;
  /// Voxel-grid cell (m) applied to the target cloud before it builds the map. 0 keeps every point.
  double target_voxel_m = 0.1;
  /// Gauss–Newton iterations at most, per pyramid level.
  int max_iterations_per_level = 20;
  /// Uncertainty of the initial guess, translation (m, 1σ per axis): widens the association gate
  /// at the first iteration so that correct planes are accepted while the guess is still off.
  double initial_sigma_m = 0.5;
  /// Uncertainty of the initial guess, rotation (deg, 1σ per axis).
  double initial_sigma_deg = 2.0;
  /// Factor applied to the gate widening after every iteration (annealing towards the sensor
  /// noise alone), in (0, 1). The widening is dropped once it falls below 1e-3 of the initial one.
  double gate_decay = 0.5;
  /// In the coarse phase each point searches every root voxel within 3σ of the pose uncertainty
  /// (VoxelMap::find_plane_within), at most this far (m). 0 disables the wide search.
  double max_search_m = 1.0;
  /// While the gate is wider than a tenth of the initial uncertainty (the coarse phase) only this
  /// many source points (an even subsample) are used, with the wide search: the coarse steps need
  /// few points, the wide search is the costly part. 0 uses every point.
  int coarse_max_points = 1500;
  /// Converged when a step moves the pose by less than this (m) ...
  double convergence_translation_m = 1e-3;
  /// ... and rotates it by less than this (deg), with the gate widening annealed away.
  double convergence_rotation_deg = 1e-2;
  /// Fewer matched points than this: no step (the result says why).
  int min_matches = 30;
  /// Noise of the sensor that took both clouds (range and beam-direction σ).
  LidarNoiseModel noise = LidarNoiseModel{0.02, 0.05};
  /// Settings of the target maps (voxel_size_m and neighbor_margin_m are set per pyramid level;
  /// the match gate is 2σ instead of the map's 3σ: on the real scan pair it halves the outliers
  /// that bias the fit, docs/registration.md).
  VoxelMapConfig map = default_map();

  /// Throws std::invalid_argument naming the key and its value when a setting is impossible.
  void validate() const {
    constexpr const char* kOwner = "RegistrationConfig";
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    detail::require(positive(voxel_size_m), kOwner, "voxel_size_m", voxel_size_m,
                    "must be finite and > 0");
    detail::require(pyramid_levels >= 1 && pyramid_levels <= 6, kOwner, "pyramid_levels",
                    pyramid_levels, "must be in [1, 6]");
    detail::require(std::isfinite(source_voxel_m) && source_voxel_m >= 0.0, kOwner,
                    "source_voxel_m", source_voxel_m, "must be finite and >= 0");
    detail::require(std::isfinite(target_voxel_m) && target_voxel_m >= 0.0, kOwner,
                    "target_voxel_m", target_voxel_m, "must be finite and >= 0");
    detail::require(max_iterations_per_level >= 1, kOwner, "max_iterations_per_level",
                    max_iterations_per_level, "must be >= 1");
    detail::require(std::isfinite(initial_sigma_m) && initial_sigma_m >= 0.0, kOwner,
                    "initial_sigma_m", initial_sigma_m, "must be finite and >= 0");
    detail::require(std::isfinite(initial_sigma_deg) && initial_sigma_deg >= 0.0, kOwner,
                    "initial_sigma_deg", initial_sigma_deg, "must be finite and >= 0");
    detail::require(gate_decay > 0.0 && gate_decay < 1.0, kOwner, "gate_decay", gate_decay,
                    "must be in (0, 1)");
    detail::require(std::isfinite(max_search_m) && max_search_m >= 0.0, kOwner, "max_search_m",
                    max_search_m, "must be finite and >= 0");
    detail::require(coarse_max_points >= 0, kOwner, "coarse_max_points", coarse_max_points,
                    "must be >= 0");
    detail::require(positive(convergence_translation_m), kOwner, "convergence_translation_m",
                    convergence_translation_m, "must be finite and > 0");
    detail::require(positive(convergence_rotation_deg), kOwner, "convergence_rotation_deg",
                    convergence_rotation_deg, "must be finite and > 0");
    detail::require(min_matches >= 6, kOwner, "min_matches", min_matches,
                    "must be >= 6 (six pose DoF)");
    noise.validate();
    for (int level = 0; level < pyramid_levels; ++level) fire_livwo::validate(map_for_level(level));
  }

  /// The map settings registration starts from: VoxelMapConfig defaults with gate_sigma_k = 2.
  static VoxelMapConfig default_map() {
    VoxelMapConfig m;
    m.gate_sigma_k = 2.0;
    return m;
  }

  /// Map settings of pyramid level `level` (0 = finest): `map` with root voxels of
  /// voxel_size_m·2^level and the neighbour margin a quarter of that voxel.
  VoxelMapConfig map_for_level(int level) const {
    VoxelMapConfig m = map;
    m.voxel_size_m = voxel_size_m * std::ldexp(1.0, level);
    m.neighbor_margin_m = 0.25 * m.voxel_size_m;
    return m;
  }
};

}  // namespace fire_livwo
