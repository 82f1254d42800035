#pragma once
/// @file One point-to-plane association, shared by the odometry's geometric channels and the
/// registration: move a body-frame point into G at the given pose, gate it against the VoxelMap
/// planes with the point noise plus the prior pose uncertainty, and return what the
/// PointToPlaneFactor needs (VoxelMap `build_single_residual`).
///
/// Gate covariance Σ_gate = R Σ_I Rᵀ + J P_pose Jᵀ, J = [−R[ᴵp]×, I] (right perturbation, order
/// (δθ, δp)). Residual σ² = J_nq Σ_nq J_nqᵀ + nᵀ R Σ_I Rᵀ n + floor: without the pose term, which
/// the filter prior already carries.

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace fire_livwo {

/// Options of one point's association.
struct PointPlaneAssociationOptions {
  /// > 0: search every voxel within min(3σ of the gate's pose term, this) (find_plane_within);
  /// 0: find_plane (home voxel + neighbour fallback).
  double max_search_m = 0.0;
  double variance_floor_m2 = 0.0;  ///< added to the residual variance σ² (m²)
};

/// The association of one point: the factor inputs and the match.
struct PointPlaneAssociation {
  Vec3d normal_G = Vec3d::UnitZ();  ///< unit plane normal
  Vec3d center_G = Vec3d::Zero();   ///< plane centre (m)
  double sigma_m = 0.0;             ///< residual σ (m): plane + point noise (+ floor), no pose term
  double distance_m = 0.0;          ///< signed distance at the given pose (m)
  PlaneMatch match;                 ///< voxel, layer, covariance, ...
};

/// Associates the body-frame point p_I (covariance cov_I, sensor noise rotated into I) at pose
/// (R_G_I, p_G_I) with prior pose covariance P_pose (may be zero). Returns false when no plane
/// passes or the result is not usable (non-unit normal, non-positive variance).
inline bool associate_point_to_plane(const VoxelMap& map, const Vec3d& p_I, const Mat3d& cov_I,
                                     const Mat3d& R_G_I, const Vec3d& p_G_I,
                                     const Eigen::Matrix<double, 6, 6>& P_pose,
                                     const PointPlaneAssociationOptions& options,
                                     PointPlaneAssociation& out) {
  const Vec3d p_G = R_G_I * p_I + p_G_I;
  const Mat3d cov_meas = R_G_I * cov_I * R_G_I.transpose();
  const Mat3d A = -R_G_I * so3::hat(p_I);  // ∂p_G/∂δθ
  const Mat3d AP_rp = A * P_pose.topRightCorner<3, 3>();
  const Mat3d cov_pose = A * P_pose.topLeftCorner<3, 3>() * A.transpose() + AP_rp +
                         AP_rp.transpose() + P_pose.bottomRightCorner<3, 3>();
  const Mat3d cov_gate = cov_meas + cov_pose;
  bool found = false;
  if (options.max_search_m > 0.0) {
    const double r =
        std::min(3.0 * std::sqrt(std::max(cov_pose.diagonal().maxCoeff(), 0.0)), options.max_search_m);
    found = map.find_plane_within(p_G, cov_gate, r, out.match);
  } else {
    found = map.find_plane(p_G, cov_gate, out.match);
  }
  if (!found) return false;
  const double n_norm = out.match.normal.norm();
  if (!(std::abs(n_norm - 1.0) < 1e-3)) return false;
  out.normal_G = out.match.normal / n_norm;
  out.center_G = out.match.center;
  const double var = point_to_plane_variance(out.normal_G, out.center_G,
                                             out.match.plane_covariance, p_G, cov_meas) +
                     options.variance_floor_m2;
  if (!(var > 0.0) || !std::isfinite(var)) return false;
  out.sigma_m = std::sqrt(var);
  out.distance_m = out.normal_G.dot(p_G - out.center_G);
  return true;
}

}  // namespace fire_livwo
