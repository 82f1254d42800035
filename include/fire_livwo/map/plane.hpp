#pragma once
/// @file A plane Π = (n, q, Σ_{n,q}) fitted to points with covariance (VoxelMap, Yuan et al. 2022,
/// §III-B; FAST-LIVO2 §V).
///
/// Fit: q = mean of the N points, A = (1/N) Σ (p_i − q)(p_i − q)ᵀ = U Λ Uᵀ with λ0 ≤ λ1 ≤ λ2;
/// n = u0. Uncertainty: first-order propagation of every point's covariance C_i,
///   Σ_{n,q} = Σ_i J_i C_i J_iᵀ,   J_i = [∂n/∂p_i ; ∂q/∂p_i] (6×3),   ∂q/∂p_i = I/N,
/// with the eigenvector derivative (VoxelMap eq. 9–11)
///   ∂n/∂p_i = Σ_{m=1,2} u_m (p_i − q)ᵀ (u_m u0ᵀ + u0 u_mᵀ) / (N (λ0 − λ_m)).
/// The normal error lies in the tangent plane of n, so Σ_{n,q} has rank 5.
///
/// The point covariances C_i fed to the fit are the SENSOR noise only: the error of the scan pose
/// is common to every point of a scan, so it neither averages down with N (Σ_i C_i / N² would
/// divide it by N) nor says anything about whether the points are planar. The map carries it once
/// per plane in Plane::pose_covariance (see voxel_map.hpp and docs/map.md).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <fire_livwo/map/detail/compact_covariance.hpp>

namespace fire_livwo {

/// Covariance of a plane: 6×6 over the stacked vector (n, q): rows/cols 0–2 the unit normal n,
/// rows/cols 3–5 the centre q (m²; the normal block is dimensionless, the cross block in m).
using PlaneCovariance = Eigen::Matrix<double, 6, 6>;

/// A fitted plane with its uncertainty and its extent.
struct Plane {
  // What the match gate reads first sits in the first cache line (normal, centre, radius, flag).
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit normal n (eigenvector of λ0)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   ///< centre q = mean of the points (m)
  double radius_m = 0.0;  ///< √λ2, the in-plane extent used by the match gate (m)
  int num_points = 0;     ///< points in the fit
  bool is_plane = false;  ///< planarity test passed; covariance is only computed if true
  PlaneCovariance covariance = PlaneCovariance::Zero();  ///< Σ_{n,q}, order (n, q), sensor noise
  /// nᵀ Σ_pose,Π n (m²): the scan-pose term along the normal, what the distance variance adds
  /// (read by the gate next to `covariance`; see pose_covariance).
  double pose_variance_m2 = 0.0;
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  ///< λ0 ≤ λ1 ≤ λ2 of A (m²)
  Eigen::Vector3d axis_mid = Eigen::Vector3d::UnitY();    ///< in-plane axis of λ1
  Eigen::Vector3d axis_max = Eigen::Vector3d::UnitX();    ///< in-plane axis of λ2
  /// Scan-pose part Σ_pose,Π of the plane's position covariance (m², frame G): the mean over the
  /// plane's points of J Σ_pose Jᵀ (point_noise.hpp). Counted once, not divided by the point
  /// count: the points of one scan share their pose error. Set by the map; zero from fit_plane().
  Eigen::Matrix3d pose_covariance = Eigen::Matrix3d::Zero();
  /// Rotation part of the scan-pose term (rad², frame G): the mean of the points' Σ_φφ
  /// (MapPoint::cov_rot_G) — how far the plane may be tilted or turned with its scans' attitude.
  Eigen::Matrix3d pose_rotation_covariance = Eigen::Matrix3d::Zero();
  /// Cross term Cov(δφ, δq) of that rotation with pose_covariance's offset (rad·m, frame G).
  Eigen::Matrix3d pose_rotation_position_covariance = Eigen::Matrix3d::Zero();
};

/// Planarity test of a fit: the points are not (near) collinear, λ1 > `kMinMidToMinRatio`·λ0.
/// Without it two eigenvalues near zero make ∂n/∂p (∝ 1/(λ0 − λ1)) blow up and the normal is
/// arbitrary.
inline constexpr double kMinMidToMinRatio = 3.0;

/// The planarity conditions of fit_plane(); a condition whose factor is 0 is off.
struct PlanarityTest {
  /// Absolute bound λ0 < this (m²): VoxelMap's `planer_threshold`. Kept as an upper bound only:
  /// at 0.125–0.25 m nodes any cloud has λ0 below 0.0025 m² (a uniform cube of edge L has
  /// λ ≈ L²/12), so on its own it accepts smoke as planes.
  double max_min_eigenvalue_m2 = 0.0025;
  /// Noise-relative bound λ0 < k · mean_i(u0ᵀ C_i u0): the spread along the normal is explained by
  /// the points' own sensor noise along it. For a true plane N·λ0 / mean σ² is ≈ χ²(N−3), so
  /// k = 3 keeps ≥ 98 % of planes from 6 points on, while a random cloud's λ0 stays a fixed
  /// fraction of L² (docs/map.md has the measured rates). 0 disables.
  double min_eigenvalue_noise_k = 0.0;
  /// λ1 > ratio · mean_i(u1ᵀ C_i u1) (0 disables): the in-plane spread along u1 must be resolved
  /// above the points' own noise along u1. Without it a single LiDAR ring crossing a node at
  /// grazing incidence passes: its points span the ring tangent and, through the range noise, the
  /// ray direction, so the "plane" contains the ray and its normal is tilted by the elevation
  /// angle (seen in the corridor test of tests/detect/: 10–15° tilted floor normals that invent
  /// constraints along a featureless corridor).
  double min_mid_to_noise_ratio = 0.0;
};

/// Fits a plane to `points[0..count)` (any type with members `p_G`, an Eigen::Vector3d, and
/// `cov_G`, an Eigen::Matrix3d or detail::CompactCovariance — MapPoint and the map's stored points;
/// cov_G is the sensor noise, see the file comment) and, when `test` passes, propagates the point
/// covariances into Σ_{n,q}. Needs count ≥ 3; with fewer points the result has is_plane = false.
/// pose_covariance and pose_variance_m2 are left zero (the map fills them).
template <typename Point>
inline Plane fit_plane(const Point* points, std::size_t count, const PlanarityTest& test) {
  Plane plane;
  plane.num_points = static_cast<int>(count);
  if (count < 3) return plane;
  const double inv_n = 1.0 / static_cast<double>(count);

  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < count; ++i) q += points[i].p_G;
  q *= inv_n;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d v = points[i].p_G - q;
    A.noalias() += v * v.transpose();
  }
  A *= inv_n;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const Eigen::Vector3d lambda = es.eigenvalues();  // ascending
  const Eigen::Matrix3d U = es.eigenvectors();
  plane.center = q;
  plane.normal = U.col(0);
  plane.axis_mid = U.col(1);
  plane.axis_max = U.col(2);
  plane.eigenvalues = lambda;
  plane.radius_m = std::sqrt(std::max(lambda(2), 0.0));
  plane.is_plane = es.info() == Eigen::Success && lambda(0) < test.max_min_eigenvalue_m2 &&
                   lambda(1) > kMinMidToMinRatio * std::max(lambda(0), 0.0) &&
                   lambda(1) - lambda(0) > 1e-14;
  if (plane.is_plane && (test.min_eigenvalue_noise_k > 0.0 || test.min_mid_to_noise_ratio > 0.0)) {
    // Mean sensor variance of the points along the normal and along the second axis.
    const Eigen::Vector3d u0 = U.col(0), u1 = U.col(1);
    double noise_u0 = 0.0, noise_u1 = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Matrix3d C = detail::as_matrix(points[i].cov_G);
      noise_u0 += u0.dot(C * u0);
      noise_u1 += u1.dot(C * u1);
    }
    if (test.min_eigenvalue_noise_k > 0.0) {
      plane.is_plane = lambda(0) < test.min_eigenvalue_noise_k * noise_u0 * inv_n;
    }
    if (plane.is_plane && test.min_mid_to_noise_ratio > 0.0) {
      plane.is_plane = lambda(1) > test.min_mid_to_noise_ratio * noise_u1 * inv_n;
    }
  }
  if (!plane.is_plane) return plane;

  const Eigen::Vector3d u0 = U.col(0), u1 = U.col(1), u2 = U.col(2);
  const double k1 = inv_n / (lambda(0) - lambda(1));
  const double k2 = inv_n / (lambda(0) - lambda(2));
  Eigen::Matrix3d S_nn = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d S_nq = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d S_qq = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d v = points[i].p_G - q;
    const Eigen::Matrix3d C = detail::as_matrix(points[i].cov_G);
    const double a0 = v.dot(u0), a1 = v.dot(u1), a2 = v.dot(u2);
    // ∂n/∂p_i = Σ_m k_m u_m (a_m u0ᵀ + a0 u_mᵀ)
    const Eigen::Matrix3d Jn =
        k1 * u1 * (a1 * u0 + a0 * u1).transpose() + k2 * u2 * (a2 * u0 + a0 * u2).transpose();
    const Eigen::Matrix3d JnC = Jn * C;
    S_nn.noalias() += JnC * Jn.transpose();
    S_nq.noalias() += JnC;  // × ∂q/∂p_iᵀ = I/N, applied below
    S_qq += C;
  }
  plane.covariance.topLeftCorner<3, 3>() = S_nn;
  plane.covariance.topRightCorner<3, 3>() = S_nq * inv_n;
  plane.covariance.bottomLeftCorner<3, 3>() = (S_nq * inv_n).transpose();
  plane.covariance.bottomRightCorner<3, 3>() = S_qq * (inv_n * inv_n);
  return plane;
}

/// fit_plane() with the absolute λ0 bound and the λ1-to-noise ratio only (no noise-relative λ0
/// test), the conditions before PlanarityTest::min_eigenvalue_noise_k existed.
template <typename Point>
inline Plane fit_plane(const Point* points, std::size_t count, double max_min_eigenvalue_m2,
                       double min_mid_to_noise_ratio = 0.0) {
  PlanarityTest test;
  test.max_min_eigenvalue_m2 = max_min_eigenvalue_m2;
  test.min_mid_to_noise_ratio = min_mid_to_noise_ratio;
  return fit_plane(points, count, test);
}

}  // namespace fire_livwo
