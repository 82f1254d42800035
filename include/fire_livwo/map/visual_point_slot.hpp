#pragma once
/// @file Reserved per-voxel storage for visual map points (paper §V-A-1, FAST-LIVO2 `vio.cpp`).
///
/// Empty for now, on purpose: the visual-map issue fills it. It exists so that the voxel layout
/// and VoxelMap's API (VoxelMap::visual_slot) do not change when it arrives. Planned content, one
/// entry per visual map point living in the voxel: position in G and its covariance, the normal
/// of the plane it lies on, its source (LiDAR- or radar-derived candidate, P^map_L / P^map_R), the
/// reference 8×8 patch (per pyramid level) with its frame id, inverse exposure and view direction,
/// and — until it converges — the other visible patches (≤ 30 observations).
///
/// Unlike FAST-LIVO2's visual hash (whose keys round negative coordinates differently on insert
/// and look-up) it shares the root-voxel key of the geometric map: one VoxelKey, one floor().

namespace fire_livwo {

/// Placeholder for the visual map points of one root voxel (no members yet, see the file comment).
struct VisualPointSlot {};

}  // namespace fire_livwo
