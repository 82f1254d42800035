#pragma once
/// @file Robust rejection of photometric patches (issue 10: occluded or saturated patches are not
/// used). Every test returns a PatchRejection, kNone when the patch may be used, so the caller
/// logs why a point gave no residual instead of feeding the filter a residual that only
/// measures the clipping, the occluder or a flat wall:
///   - clipped: more than max_clipped_fraction of the pixels at or above saturation_level
///     (lamps, reflections) or at or below black_level;
///   - low texture: the patch's standard deviation below min_stddev (no gradient, eq. (11) is
///     flat in the pose);
///   - occluded: a nearer point of the current scan projects within occlusion_radius_px of the
///     map point by more than occlusion_margin_m (a sparse depth image, FAST-LIVO2's depth map);
///   - photometric outlier: after the update the patch's mean squared whitened residual stays
///     above max_mean_sq_residual (what an occluder or a moved object looks like when no depth
///     saw it).

#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Why a patch gives no photometric residual.
enum class PatchRejection : std::uint8_t {
  kNone = 0,            ///< usable
  kBehindCamera,        ///< the map point is not in front of the camera
  kOutsideImage,        ///< a patch sample leaves the image at its pyramid level
  kDegenerateWarp,      ///< plane seen edge-on or through the camera centre: no affine warp
  kBadLevel,            ///< the pyramid has no such level
  kSaturated,           ///< too many pixels at or above the saturation level
  kUnderexposed,        ///< too many pixels at or below the black level
  kLowTexture,          ///< too little contrast to constrain the pose
  kOccluded,            ///< a nearer scan point covers the map point
  kPhotometricOutlier,  ///< the residual stays too large (occluder, moved object)
};

/// A short text for logs.
inline const char* to_string(PatchRejection r) {
  switch (r) {
    case PatchRejection::kNone:
      return "usable";
    case PatchRejection::kBehindCamera:
      return "behind the camera";
    case PatchRejection::kOutsideImage:
      return "patch leaves the image";
    case PatchRejection::kDegenerateWarp:
      return "degenerate affine warp (plane edge-on)";
    case PatchRejection::kBadLevel:
      return "no such pyramid level";
    case PatchRejection::kSaturated:
      return "saturated";
    case PatchRejection::kUnderexposed:
      return "underexposed";
    case PatchRejection::kLowTexture:
      return "low texture";
    case PatchRejection::kOccluded:
      return "occluded";
    case PatchRejection::kPhotometricOutlier:
      return "photometric outlier";
  }
  return "unknown";
}

/// Thresholds of the patch tests (grey levels of 8-bit images).
struct PatchScreenOptions {
  double saturation_level = 250.0;    ///< a pixel at or above is clipped white
  double black_level = 3.0;           ///< a pixel at or below is clipped black
  double max_clipped_fraction = 0.1;  ///< more clipped pixels than this fraction: rejected
  double min_stddev = 2.0;            ///< flatter patches are rejected (low texture)
  double occlusion_margin_m = 0.3;    ///< a scan point nearer by more than this occludes
  int occlusion_radius_px = 2;        ///< window half size of the occlusion test [level-0 px]
  double max_mean_sq_residual = 9.0;  ///< outlier above this mean r_k² (whitened, 3σ per pixel)
};

/// Clipping and texture of one patch's grey levels.
inline PatchRejection screen_patch_intensities(const PatchVector& patch,
                                               const PatchScreenOptions& o = {}) {
  int white = 0, black = 0;
  for (int k = 0; k < kPatchArea; ++k) {
    if (!std::isfinite(patch(k))) return PatchRejection::kSaturated;
    white += patch(k) >= o.saturation_level ? 1 : 0;
    black += patch(k) <= o.black_level ? 1 : 0;
  }
  const double limit = o.max_clipped_fraction * kPatchArea;
  if (white > limit) return PatchRejection::kSaturated;
  if (black > limit) return PatchRejection::kUnderexposed;
  const double mean = patch.mean();
  const double var = (patch.array() - mean).square().sum() / kPatchArea;
  if (var < o.min_stddev * o.min_stddev) return PatchRejection::kLowTexture;
  return PatchRejection::kNone;
}

/// Sparse depth image of points in C: each pixel holds the nearest depth z_C projecting into it
/// [m], 0 where none does (FAST-LIVO2's depth map of the current scan).
inline void render_sparse_depth(const std::vector<Vec3d>& points_C, const PinholeCamera& camera,
                                GreyImage& depth) {
  // Refilled in place: a fresh image a frame costs page faults on every call.
  depth.width = camera.width();
  depth.height = camera.height();
  depth.pixels.assign(static_cast<std::size_t>(std::max(depth.width, 0)) *
                          static_cast<std::size_t>(std::max(depth.height, 0)),
                      0.0f);
  for (const Vec3d& p : points_C) {
    if (!PinholeCamera::is_in_front(p)) continue;
    const Vec2d uv = camera.project(p, nullptr);
    if (!camera.in_image(uv, 0.0)) continue;
    const int col = static_cast<int>(std::lround(uv.x()));
    const int row = static_cast<int>(std::lround(uv.y()));
    float& d = depth.at(row, col);
    if (d == 0.0f || p.z() < d) d = static_cast<float>(p.z());
  }
}

/// The sparse depth image of `points_C` (see the overload that refills an image).
inline GreyImage render_sparse_depth(const std::vector<Vec3d>& points_C,
                                     const PinholeCamera& camera) {
  GreyImage depth;
  render_sparse_depth(points_C, camera, depth);
  return depth;
}

/// Occlusion test of a map point at level-0 pixel uv and depth z_C = depth_m against a sparse
/// depth image (render_sparse_depth()).
inline PatchRejection screen_occlusion(const GreyImageView& depth, const Vec2d& uv, double depth_m,
                                       const PatchScreenOptions& o = {}) {
  if (depth.data == nullptr || !uv.allFinite()) return PatchRejection::kOutsideImage;
  const int c0 = static_cast<int>(std::lround(uv.x()));
  const int r0 = static_cast<int>(std::lround(uv.y()));
  const int rad = std::max(o.occlusion_radius_px, 0);
  for (int r = std::max(r0 - rad, 0); r <= std::min(r0 + rad, depth.height - 1); ++r) {
    for (int c = std::max(c0 - rad, 0); c <= std::min(c0 + rad, depth.width - 1); ++c) {
      const double d = depth.at(r, c);
      if (d > 0.0 && d < depth_m - o.occlusion_margin_m) return PatchRejection::kOccluded;
    }
  }
  return PatchRejection::kNone;
}

/// Outlier test on a patch's whitened residual (after the update).
inline PatchRejection screen_residual(const PatchVector& r, const PatchScreenOptions& o = {}) {
  if (!r.allFinite()) return PatchRejection::kPhotometricOutlier;
  return r.squaredNorm() / kPatchArea > o.max_mean_sq_residual ? PatchRejection::kPhotometricOutlier
                                                               : PatchRejection::kNone;
}

}  // namespace fire_livwo
