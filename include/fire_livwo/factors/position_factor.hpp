#pragma once
/// @file Absolute position of a point rigidly attached to the body (a total-station prism, a GNSS
/// antenna) at lever arm ᴵp_A:  r = L·(R_G_I·ᴵp_A + p_G_I − z),  LᵀL = Σ⁻¹.
/// Used for control points, loop anchors and the filter-consistency tests.

#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <stdexcept>

namespace fire_livwo {

/// Position measurement of a body-fixed point in G.
class PositionFactor {
 public:
  static constexpr int kResidualDim = 3;
  using Components = ComponentList<nav::R_G_I, nav::p_G_I>;

  /// @param z_G       measured position in G [m]
  /// @param cov       measurement covariance [m²] (symmetric positive definite)
  /// @param lever_I   measured point in the IMU frame, ᴵp_A [m]
  /// Throws std::invalid_argument when z or the lever arm is not finite or cov is not SPD.
  PositionFactor(const Vec3d& z_G, const Mat3d& cov, const Vec3d& lever_I = Vec3d::Zero())
      : z_G_(z_G), lever_I_(lever_I) {
    if (!z_G.allFinite()) throw std::invalid_argument("PositionFactor: z_G is not finite");
    if (!lever_I.allFinite()) throw std::invalid_argument("PositionFactor: lever_I is not finite");
    const Eigen::LLT<Mat3d> llt(cov);
    if (!cov.allFinite() || llt.info() != Eigen::Success) {
      throw std::invalid_argument("PositionFactor: covariance is not symmetric positive definite");
    }
    // Σ = C Cᵀ  →  Σ⁻¹ = C⁻ᵀ C⁻¹, so L = C⁻¹ whitens.
    sqrt_info_ = llt.matrixL().solve(Mat3d::Identity());
  }

  /// Whitened residual and its Jacobian over (δθ, δp).
  template <class State>
  bool linearize(const State& x, FactorResidual<PositionFactor>& r,
                 FactorJacobian<PositionFactor>* J = nullptr) const {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& p = x.template get<nav::p_G_I>();
    r = sqrt_info_ * (R * lever_I_ + p - z_G_);
    if (J != nullptr) {
      // ∂(R·Exp(δθ)·a)/∂δθ = −R[a]×
      J->template leftCols<3>() = -sqrt_info_ * R * so3::hat(lever_I_);
      J->template rightCols<3>() = sqrt_info_;
    }
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 3, 1>& r) const {
    using T = typename State::Scalar;
    const Mat3<T>& R = x.template get<nav::R_G_I>();
    const Vec3<T>& p = x.template get<nav::p_G_I>();
    r = sqrt_info_.cast<T>() * (R * lever_I_.cast<T>() + p - z_G_.cast<T>());
    return true;
  }

  /// Measured position [m].
  const Vec3d& measurement() const { return z_G_; }
  /// Square-root information L (LᵀL = Σ⁻¹).
  const Mat3d& sqrt_information() const { return sqrt_info_; }

 private:
  Vec3d z_G_;
  Vec3d lever_I_;
  Mat3d sqrt_info_;
};

}  // namespace fire_livwo
