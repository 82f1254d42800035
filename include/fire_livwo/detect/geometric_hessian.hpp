#pragma once
/// @file The geometric Hessian H_G = J_Gᵀ W_G J_G of stacked point-to-plane residuals over the pose
/// error (δθ, δp) (paper §V-C-2), accumulated row by row without allocation.
///
/// A row is the Jacobian of one point-to-plane distance d = nᵀ(R_G_I·ᴵp + p_G_I − q) over the
/// right-perturbed pose (docs/conventions.md): ∂d/∂δθ = (ᴵp × R_G_Iᵀ n)ᵀ, ∂d/∂δp = nᵀ, with weight
/// w = 1/σ² (the paper's (P_L^i)⁻¹, (P_R^i)⁻¹). Rows whose Jacobian or weight is NaN/Inf, or whose
/// weight is negative, are skipped and counted; they never enter H.

#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

namespace fire_livwo {

/// 6×6 pose block of a geometric Hessian, order (δθ [rad], δp [m]) as in the state.
using PoseHessian = Eigen::Matrix<double, 6, 6>;
/// One row of a pose Jacobian, columns (δθ, δp).
using PoseJacobianRow = Eigen::Matrix<double, 1, 6>;

/// Accumulates H_G = Σ wᵢ Jᵢᵀ Jᵢ over (δθ, δp); see the file comment.
class GeometricHessianAccumulator {
 public:
  /// Clears the sum and the counters.
  void reset() {
    H_.setZero();
    used_ = 0;
    skipped_ = 0;
  }

  /// Adds one weighted row (w = 1/σ² in 1/m² for a distance residual in m). Returns false (and
  /// counts the row as skipped) when J or w is not finite or w < 0.
  bool add_row(const PoseJacobianRow& J, double weight) {
    if (!std::isfinite(J.sum() + weight) || weight < 0.0) {
      ++skipped_;
      return false;
    }
    H_.noalias() += weight * J.transpose() * J;
    ++used_;
    return true;
  }

  /// Adds the row of a world point `p_G` [m] on the plane with unit normal `n_G`, distance
  /// standard deviation `sigma_m` [m] (> 0), for the body pose (R_G_I, p_G_I): the point is taken
  /// into the body frame, ᴵp = R_G_Iᵀ (p_G − p_G_I), so the rotation acts about the body origin as
  /// in the filter. Non-finite input, a non-unit normal or σ ≤ 0 is skipped and counted.
  bool add_point(const Vec3d& p_G, const Vec3d& n_G, double sigma_m,
                 const Mat3d& R_G_I = Mat3d::Identity(), const Vec3d& p_G_I = Vec3d::Zero()) {
    if (!(sigma_m > 0.0) || !std::isfinite(sigma_m + p_G.sum() + n_G.sum()) ||
        std::abs(n_G.norm() - 1.0) > 1e-6) {
      ++skipped_;
      return false;
    }
    const Vec3d p_I = R_G_I.transpose() * (p_G - p_G_I);
    PoseJacobianRow J;
    J.head<3>() = p_I.cross(R_G_I.transpose() * n_G).transpose();
    J.tail<3>() = n_G.transpose();
    return add_row(J, 1.0 / (sigma_m * sigma_m));
  }

  /// Adds a point-to-plane factor linearized at `x` (any state holding R_G_I and p_G_I). The
  /// factor's Jacobian is already whitened (weight 1).
  template <class State>
  bool add_factor(const PointToPlaneFactor& factor, const State& x) {
    FactorResidual<PointToPlaneFactor> r;
    FactorJacobian<PointToPlaneFactor> J;
    if (!factor.linearize(x, r, &J)) {
      ++skipped_;
      return false;
    }
    return add_row(J, 1.0);
  }

  /// H_G over (δθ, δp).
  const PoseHessian& hessian() const { return H_; }
  /// Rows that entered H.
  std::size_t rows_used() const { return used_; }
  /// Rows skipped as NaN/Inf or invalid.
  std::size_t rows_skipped() const { return skipped_; }

 private:
  PoseHessian H_ = PoseHessian::Zero();
  std::size_t used_ = 0;
  std::size_t skipped_ = 0;
};

}  // namespace fire_livwo
