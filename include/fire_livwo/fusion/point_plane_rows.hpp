#pragma once
/// @file The point-to-plane rows of a geometric channel (LiDAR eq. (5), radar eq. (6)) at an
/// iterate, Cauchy-weighted and reduced to the 6×6 pose block over (δθ, δp):
///   r = nᵀ(R_G_I·ᴵp + p_G_I − q)/σ,  ∂r/∂δθ = (ᴵp × R_G_Iᵀn)ᵀ/σ,  ∂r/∂δp = nᵀ/σ
/// — the PointToPlaneFactor's linearisation (factors/point_to_plane_factor.hpp, Jacobian-tested).
/// The LiDAR and radar point channels both call it; what each does with the block (noise scale,
/// projection, map error) stays in the channel.

#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace fire_livwo {

/// The weighted pose block of a set of point-to-plane associations.
struct PointPlaneBlock {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();  ///< Σ w JᵀJ
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();  ///< Σ w r J
  double sum_w = 0.0;                                                   ///< Σ w
  double cost = 0.0;                                                    ///< Σ w r²
  int rows = 0;                                                         ///< finite rows
};

/// The block at (R, t) of `assoc` (each with p_I, n, q, inv_sigma); Cauchy weight
/// w = 1/(1 + (r/c)²) on the whitened residual (c ≤ 0: w = 1); non-finite rows are skipped.
template <class Association>
PointPlaneBlock point_plane_block(const std::vector<Association>& assoc, const Mat3d& R,
                                  const Vec3d& t, double cauchy_scale) {
  PointPlaneBlock b;
  const double c = cauchy_scale;
  Eigen::Matrix<double, 6, 1> J;
  for (const Association& a : assoc) {
    const double r = a.inv_sigma * a.n.dot(R * a.p_I + t - a.q);
    if (!std::isfinite(r)) continue;
    const double w = c > 0.0 ? 1.0 / (1.0 + (r / c) * (r / c)) : 1.0;
    J.template head<3>() = a.inv_sigma * a.p_I.cross(R.transpose() * a.n);
    J.template tail<3>() = a.inv_sigma * a.n;
    b.H.noalias() += w * J * J.transpose();
    b.g.noalias() += (w * r) * J;
    b.sum_w += w;
    b.cost += w * r * r;
    ++b.rows;
  }
  return b;
}

}  // namespace fire_livwo
