#pragma once
/// @file The 8×8 photometric patch (paper §V-A-1: visual map points carry 8×8 patches).
///
/// Patch pixel k (row-major, k = 8·row + col) sits at the offset Δu_k = (col − 3.5, row − 3.5)
/// from the patch centre, in pixels of the patch's pyramid level: the centre is the map point's
/// projection itself, not a pixel corner (FAST-LIVO2 uses col − 4, off by half a pixel).

#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Core>

namespace fire_livwo {

/// Side of a patch [level pixels].
inline constexpr int kPatchSize = 8;
/// Pixels in a patch.
inline constexpr int kPatchArea = kPatchSize * kPatchSize;
/// Largest |offset| of a patch sample along u or v [level pixels].
inline constexpr double kPatchHalfExtent = 0.5 * (kPatchSize - 1);

/// Grey levels of one patch, row-major.
using PatchVector = Eigen::Matrix<double, kPatchArea, 1>;

/// Δu_k of patch pixel k (see the file comment).
inline Vec2d patch_offset(int k) {
  return {static_cast<double>(k % kPatchSize) - kPatchHalfExtent,
          static_cast<double>(k / kPatchSize) - kPatchHalfExtent};
}

}  // namespace fire_livwo
