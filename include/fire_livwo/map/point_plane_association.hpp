#pragma once
/// @file The one point-to-plane association of the library (LiDAR/radar odometry and
/// registration): move a body-frame point into G at the current iterate, gate it against the map
/// planes with the point noise and the prior pose uncertainty, and return what the
/// PointToPlaneFactor (paper eq. (5)/(6)) consumes.
///
/// Gate covariance (VoxelMap `build_single_residual`, FAST-LIVO2 `build_single_residual`):
///   Σ_gate = R Σ_I Rᵀ + J P_pose Jᵀ,  J = ∂p_G/∂(δθ, δp) = [−R[ᴵp]×, I]   (right perturbation)
/// Residual variance (the weight of the factor), one formula with the gate
/// (point_to_plane_variance(), VoxelMap eq. (9)):
///   σ² = J_nq Σ_nq J_nqᵀ + nᵀ (R Σ_I Rᵀ + Σ_pose,Π) n + floor
/// i.e. the plane's own uncertainty, the point's sensor noise and the plane's scan-pose term
/// (Plane::pose_covariance, counted once per plane) — but not the CURRENT pose term J P_pose Jᵀ,
/// which the filter's prior already carries (VoxelMap's weight 1 / (0.001 + σ²) likewise).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/plane_match.hpp>
#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {

/// Options of one point's association.
struct PointPlaneAssociationOptions {
  /// > 0 and P_pose ≠ 0: search every root voxel within min(3σ of the gate pose term, this) (m)
  /// (VoxelMap::find_plane_within); otherwise find_plane (home voxel + neighbour fallback).
  double max_search_m = 0.0;
  /// Added to the residual variance σ² (m²).
  double variance_floor_m2 = 0.0;
  /// Include the plane's scan-pose term nᵀΣ_pose,Π n in σ² (independent per point). False for a
  /// caller that models it as one error common to all its matches (the odometry's LiDAR channel,
  /// fusion/lidar_channel.hpp); the gate includes it either way.
  bool include_plane_pose_term = true;
};

/// The association of one point: the factor inputs and the match.
struct PointPlaneAssociation {
  Vec3d normal_G = Vec3d::UnitZ();  ///< unit plane normal
  Vec3d center_G = Vec3d::Zero();   ///< plane centre (m)
  /// Residual σ (m): plane Σ_nq + point sensor noise + the plane's scan-pose term (+ floor),
  /// WITHOUT the current pose term J P_pose Jᵀ.
  double sigma_m = 0.0;
  double distance_m = 0.0;  ///< signed distance nᵀ(p_G − q) at the given pose (m)
  PlaneMatch match;         ///< voxel, layer, covariance, gate σ², ...
};

/// Associates the body-frame point p_I (covariance cov_I, sensor noise rotated into I) at pose
/// (R_G_I, p_G_I) with prior pose covariance P_pose (order δθ, δp; right perturbation; may be
/// zero). Gate covariance = R cov_I Rᵀ + J P_pose Jᵀ, J = [−R[p_I]×, I]. Returns false (out
/// unspecified) when no plane passes the gate, or the plane normal is not unit (|‖n‖ − 1| ≥ 1e-3;
/// fit_plane's eigenvectors are unit, so this only rejects corrupted planes), or σ² is not
/// finite and positive. No heap allocation.
inline bool associate_point_to_plane(const VoxelMap& map, const Vec3d& p_I, const Mat3d& cov_I,
                                     const Mat3d& R_G_I, const Vec3d& p_G_I,
                                     const Eigen::Matrix<double, 6, 6>& P_pose,
                                     const PointPlaneAssociationOptions& options,
                                     PointPlaneAssociation& out) {
  const Vec3d p_G = R_G_I * p_I + p_G_I;
  const Mat3d cov_meas = R_G_I * cov_I * R_G_I.transpose();
  Mat3d cov_gate = cov_meas;
  double pose_var_max = 0.0;
  // A covariance with a zero diagonal is zero (PSD): 6 compares instead of 36 per point.
  if (!P_pose.diagonal().isZero(0.0)) {
    const Mat3d A = -R_G_I * so3::hat(p_I);  // ∂p_G/∂δθ
    const Mat3d AP_rp = A * P_pose.topRightCorner<3, 3>();
    const Mat3d pose_term = A * P_pose.topLeftCorner<3, 3>() * A.transpose() + AP_rp +
                            AP_rp.transpose() + P_pose.bottomRightCorner<3, 3>();
    cov_gate += pose_term;
    pose_var_max = pose_term.diagonal().maxCoeff();
  }
  bool found = false;
  if (options.max_search_m > 0.0 && pose_var_max > 0.0) {
    // As far as the pose uncertainty can move the point (3σ), at most max_search_m.
    const double r = std::min(3.0 * std::sqrt(pose_var_max), options.max_search_m);
    found = map.find_plane_within(p_G, cov_gate, r, out.match);
  } else {
    found = map.find_plane(p_G, cov_gate, out.match);
  }
  if (!found) return false;
  const double n_norm = out.match.normal.norm();
  if (!(std::abs(n_norm - 1.0) < 1e-3)) return false;
  out.normal_G = out.match.normal / n_norm;
  out.center_G = out.match.center;
  const double var = point_to_plane_variance(out.normal_G, out.center_G, out.match.plane_covariance,
                                             p_G, cov_meas) +
                     (options.include_plane_pose_term ? out.match.plane_pose_variance_m2 : 0.0) +
                     options.variance_floor_m2;
  if (!(var > 0.0) || !std::isfinite(var)) return false;
  out.sigma_m = std::sqrt(var);
  out.distance_m = out.match.distance_m;
  return true;
}

}  // namespace fire_livwo
