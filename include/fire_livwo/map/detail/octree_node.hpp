#pragma once
/// @file One node of a root voxel's octree (internal to VoxelMap).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include <fire_livwo/map/detail/compact_covariance.hpp>
#include <fire_livwo/map/map_point.hpp>
#include <fire_livwo/map/plane.hpp>

namespace fire_livwo {
namespace detail {

/// A map point as a node stores it: double position, float sensor-noise covariance, source
/// (56 bytes).
struct StoredPoint {
  Eigen::Vector3d p_G;      ///< position in G (m)
  CompactCovariance cov_G;  ///< sensor-noise covariance in G (m²), MapPoint::cov_G
  PointSource source;       ///< sensor that measured it
};

/// Index of a node in VoxelMap's node pool; kNoNode marks an absent child.
using NodeIndex = std::int32_t;
/// Absent child / free-list end.
inline constexpr NodeIndex kNoNode = -1;

/// Octree node. Life cycle (VoxelMap `OctoTree::UpdateOctoTree`):
///  collecting (points ≤ min_points_to_fit, no fit yet) → fitted: planar leaf (refit every
///  refit_every_points), or split into 8 children when not planar and layer < max_layer, or a
///  non-planar leaf at max_layer → frozen once it holds max_points_per_node points.
struct OctreeNode {
  // Traversal state first (one cache line with the children), the bulky plane last.
  bool fitted = false;     ///< a fit has been done
  bool split = false;      ///< children hold the points
  bool frozen = false;     ///< mature: accepts no more points
  bool queued = false;     ///< waiting in VoxelMap's settle queue
  std::int32_t layer = 0;  ///< 0 = root voxel
  std::array<NodeIndex, 8> children{kNoNode, kNoNode, kNoNode, kNoNode,
                                    kNoNode, kNoNode, kNoNode, kNoNode};  ///< octants
  std::int32_t new_points = 0;                       ///< points since the last fit
  NodeIndex next_free = kNoNode;                     ///< free-list link while the slot is unused
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< node centre (m)
  double half_size_m = 0.0;                          ///< half the node edge (m)
  std::vector<StoredPoint> points;                   ///< points of a leaf (empty once split)
  Plane plane;                                       ///< latest fit (is_plane tells if usable)
  /// Σ over the leaf's points of their scan-pose covariance J Σ_pose Jᵀ (m²); its mean becomes
  /// Plane::pose_covariance. One sum per node instead of a second covariance per point; last,
  /// away from what a query reads.
  Eigen::Matrix3d pose_cov_sum = Eigen::Matrix3d::Zero();
  /// Σ over the leaf's points of MapPoint::cov_rot_G and MapPoint::cov_rot_pos_G: their means
  /// become Plane::pose_rotation_covariance and Plane::pose_rotation_position_covariance.
  Eigen::Matrix3d rot_cov_sum = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d rot_pos_cov_sum = Eigen::Matrix3d::Zero();

  /// Octant (0..7) of `p` relative to the node centre: bit 2 = x, bit 1 = y, bit 0 = z above.
  int octant_of(const Eigen::Vector3d& p) const {
    return (p.x() > center.x() ? 4 : 0) | (p.y() > center.y() ? 2 : 0) |
           (p.z() > center.z() ? 1 : 0);
  }
  /// Centre of the child in `octant`.
  Eigen::Vector3d child_center(int octant) const {
    const double h = 0.5 * half_size_m;
    return center +
           Eigen::Vector3d((octant & 4) ? h : -h, (octant & 2) ? h : -h, (octant & 1) ? h : -h);
  }
};

}  // namespace detail
}  // namespace fire_livwo
