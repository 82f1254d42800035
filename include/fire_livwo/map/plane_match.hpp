#pragma once
/// @file The association of a point with a map plane: what the point-to-plane factor consumes.
///
/// Gate (VoxelMap `build_single_residual`, FAST-LIVO2 `build_single_residual`): with v = p − q,
///   d = nᵀ v                                  (signed point-to-plane distance, paper eq. 5/6)
///   σ² = J Σ_{n,q} Jᵀ + nᵀ (Σ_p + Σ_pose,Π) n,  J = ∂d/∂(n, q) = [vᵀ, −nᵀ]
/// with Σ_pose,Π the plane's scan-pose term (Plane::pose_covariance; nᵀ Σ_pose,Π n is stored as
/// Plane::pose_variance_m2). The formula is the factor's,
/// point_to_plane_variance() (factors/point_to_plane_factor.hpp): one formula for gate and weight.
/// accept if the in-plane distance √(|v|² − d²) ≤ k_r·radius and |d| < k_σ·σ; among the accepted
/// planes the one of highest likelihood N(d; 0, σ²) ∝ exp(−d²/2σ²)/σ wins.

#include <Eigen/Core>
#include <cmath>

#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/plane.hpp>
#include <fire_livwo/map/voxel_key.hpp>

namespace fire_livwo {

/// A point matched to a map plane. Fixed-size, no heap memory: copy it freely.
struct PlaneMatch {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< plane normal n (unit)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   ///< plane centre q (m, frame G)
  /// Σ_{n,q}: 6×6 over (n, q) — rows/cols 0–2 the normal, 3–5 the centre (see plane.hpp).
  PlaneCovariance plane_covariance = PlaneCovariance::Zero();
  /// The plane's scan-pose term along its normal, nᵀ Σ_pose,Π n (m²; Plane::pose_variance_m2),
  /// zero when the map does not carry it. Part of sigma_sq_m2.
  double plane_pose_variance_m2 = 0.0;
  /// The plane's scan-pose term Σ_pose,Π (3×3, m², frame G; Plane::pose_covariance): the
  /// positional uncertainty of the map there, common to every point matched with the plane.
  Eigen::Matrix3d plane_pose_covariance = Eigen::Matrix3d::Zero();
  /// Rotation part Σ_φφ of the plane's scan-pose term (rad², Plane::pose_rotation_covariance).
  Eigen::Matrix3d plane_pose_rotation_covariance = Eigen::Matrix3d::Zero();
  /// Cov(δφ, δq) of the plane's scan-pose term (rad·m, Plane::pose_rotation_position_covariance).
  Eigen::Matrix3d plane_pose_rotation_position_covariance = Eigen::Matrix3d::Zero();
  double distance_m = 0.0;  ///< signed distance d = nᵀ(p − q) (m)
  double sigma_sq_m2 = 0.0;  ///< σ² = J Σ_{n,q} Jᵀ + nᵀ(Σ_p + Σ_pose,Π)n of d (m²), gate Σ_p
  double likelihood = 0.0;     ///< exp(−d²/2σ²)/σ, the score used to pick the best plane
  VoxelKey voxel;              ///< root voxel that holds the plane
  int layer = 0;               ///< octree layer of the plane (0 = root voxel)
  bool from_neighbor = false;  ///< found by the neighbour-voxel fallback
};

/// Parameters of the match gate.
struct MatchGate {
  double sigma_k = 3.0;   ///< accept |d| < sigma_k·σ
  double radius_k = 3.0;  ///< accept in-plane distance ≤ radius_k·√λ_max
};

/// Evaluates the gate of `plane` for the point `p_G` with covariance `cov_p_G` (frame G). On
/// success writes the signed distance d (m) and its variance σ² (m²) and returns true. A plane with
/// is_plane == false never passes.
inline bool gate_plane(const Plane& plane, const Eigen::Vector3d& p_G,
                       const Eigen::Matrix3d& cov_p_G, const MatchGate& gate, double& distance_m,
                       double& sigma_sq_m2) {
  if (!plane.is_plane) return false;
  const Eigen::Vector3d v = p_G - plane.center;
  const double d = plane.normal.dot(v);
  const double in_plane_sq = v.squaredNorm() - d * d;
  const double r_max = gate.radius_k * plane.radius_m;
  if (!(in_plane_sq <= r_max * r_max)) return false;  // also rejects NaN
  // nᵀ(Σ_p + Σ_pose,Π)n with the plane's part precomputed (a scalar per plane).
  const double sigma_sq =
      point_to_plane_variance(plane.normal, plane.center, plane.covariance, p_G, cov_p_G) +
      plane.pose_variance_m2;
  if (!(sigma_sq > 0.0) || !(d * d < gate.sigma_k * gate.sigma_k * sigma_sq)) return false;
  distance_m = d;
  sigma_sq_m2 = sigma_sq;
  return true;
}

/// Likelihood score exp(−d²/2σ²)/σ of a gated match (larger is better).
inline double match_likelihood(double distance_m, double sigma_sq_m2) {
  return std::exp(-0.5 * distance_m * distance_m / sigma_sq_m2) / std::sqrt(sigma_sq_m2);
}

/// Gate of one plane as in gate_plane(); on success fills normal, centre, covariance, distance,
/// σ² and likelihood of `match` (voxel, layer and from_neighbor are left untouched).
inline bool match_plane(const Plane& plane, const Eigen::Vector3d& p_G,
                        const Eigen::Matrix3d& cov_p_G, const MatchGate& gate, PlaneMatch& match) {
  double d = 0.0, sigma_sq = 0.0;
  if (!gate_plane(plane, p_G, cov_p_G, gate, d, sigma_sq)) return false;
  match.normal = plane.normal;
  match.center = plane.center;
  match.plane_covariance = plane.covariance;
  match.plane_pose_variance_m2 = plane.pose_variance_m2;
  match.plane_pose_covariance = plane.pose_covariance;
  match.plane_pose_rotation_covariance = plane.pose_rotation_covariance;
  match.plane_pose_rotation_position_covariance = plane.pose_rotation_position_covariance;
  match.distance_m = d;
  match.sigma_sq_m2 = sigma_sq;
  match.likelihood = match_likelihood(d, sigma_sq);
  return true;
}

}  // namespace fire_livwo
