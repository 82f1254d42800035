#pragma once
/// @file Per-voxel storage of the visual map points (paper §V-A-1, FAST-LIVO2 `vio.cpp`).
///
/// A visual map point lives in the root voxel of the geometric map that holds its position: one
/// VoxelKey, one floor() for insert and look-up (FAST-LIVO2's visual hash rounds negative
/// coordinates differently on insert and look-up). Each point carries its position in G, the
/// normal of the voxel plane it was taken on (the plane of the affine warp A_i^r, eq. (11)), its
/// source (a LiDAR- or a radar-derived candidate, P^map = P^map_L ∪ P^map_R) and its
/// observations: per view the camera pose, the inverse exposure τ of that image and a small
/// window of every pyramid level around the point's projection. One observation is the reference
/// (the best-agreeing, most frontal view); the others are kept in a bounded window (max
/// observations, the oldest non-reference one dropped) so the view closest to each new image can
/// be warped from and the reference re-chosen.
///
/// A window rather than a whole reference image (FAST-LIVO2 keeps a pointer to the frame): the
/// warped 8×8 patch reaches at most (3.5·√2)·√3 ≈ 8.6 level pixels from the centre (rotation, and
/// at most 3× the area: patch_warp.hpp's reference-level rule), so a 20×20 window per level holds
/// every sample with a bilinear neighbour — 4.8 KB per observation over 3 levels instead of a
/// 1.7 MB pyramid kept alive per frame. Eigen-only; the logic is vision/visual_map.hpp.

#include <fire_livwo/map/map_point.hpp>

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Side of the stored window of one pyramid level [level pixels].
inline constexpr int kVisualWindowSize = 20;
/// Most pyramid levels an observation stores.
inline constexpr int kVisualMaxLevels = 4;

/// One view of a visual map point.
struct VisualObservation {
  Eigen::Matrix3d R_G_C = Eigen::Matrix3d::Identity();  ///< camera attitude of that frame
  Eigen::Vector3d p_G_C = Eigen::Vector3d::Zero();      ///< camera position of that frame [m]
  double inv_exposure = 1.0;                            ///< τ of that image (eq. (11)'s τ_r)
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();         ///< level-0 pixel of the point there
  std::uint64_t frame = 0;                              ///< image counter of the channel
  int levels = 0;                                       ///< levels stored (≤ kVisualMaxLevels)
  /// Covariance of that frame's camera pose estimate as (δφ, δc): the attitude error in G [rad]
  /// and the camera centre's error [m], in the order (δφ, δc). What a later image aligned to this
  /// view inherits (the patch was cut where that pose put the point); zero when not known.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Level-l pixel (col, row) of window pixel (0, 0), per level.
  std::array<Eigen::Vector2i, kVisualMaxLevels> origin{};
  /// levels × kVisualWindowSize² grey levels, row-major per level.
  std::vector<float> pixels;

  /// Window pixel (row, col) of level l, no bounds check.
  [[nodiscard]] float at(int l, int row, int col) const {
    return pixels[static_cast<std::size_t>((l * kVisualWindowSize + row) * kVisualWindowSize +
                                           col)];
  }
};

/// One visual map point (see the file comment).
struct VisualPoint {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();   ///< position in G [m]
  Eigen::Vector3d n_G = Eigen::Vector3d::UnitZ();  ///< unit normal of its voxel plane in G
  PointSource source = PointSource::kLidar;        ///< candidate set it came from
  std::uint64_t id = 0;                            ///< unique over the map's life
  std::vector<VisualObservation> observations;     ///< ≥ 1; one after convergence
  int reference = 0;                               ///< index of the reference observation
  bool converged = false;                          ///< observations frozen to the reference
  std::uint64_t last_used = 0;                     ///< image counter it last gave a residual
  std::uint32_t times_used = 0;                    ///< images it gave a residual in
  std::uint32_t times_rejected = 0;                ///< images where it was an outlier

  /// The reference observation (observations is never empty for a stored point).
  [[nodiscard]] const VisualObservation& ref() const {
    return observations[static_cast<std::size_t>(reference)];
  }
};

/// The visual map points of one root voxel.
struct VisualPointSlot {
  std::vector<VisualPoint> points;  ///< in insertion order
};

}  // namespace fire_livwo
