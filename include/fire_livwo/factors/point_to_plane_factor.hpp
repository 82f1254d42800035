#pragma once
/// @file Point-to-plane residual of a LiDAR (paper eq. (5)) or radar (eq. (6)) point against a map
/// plane, through the sensor's extrinsic:
///   r = (nᵀ(R_G_I·ᴵp + p_G_I − q)) / σ,     ᴵp = T_I_S·ˢp,
/// with σ² the variance of the point-to-plane distance (plane uncertainty Σ_{n,q} and point
/// covariance, see point_to_plane_variance()). Jacobian (right perturbation R ⊞ δθ = R·Exp(δθ)):
///   ∂r/∂δθ = −nᵀ R [ᴵp]× / σ,   ∂r/∂δp = nᵀ / σ.
/// The factor is plain data (no map type), so the VoxelMap, a registration or a test builds it.

#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fire_livwo {

/// Which sensor a point-to-plane residual comes from (the mode policy weighs them apart).
enum class PlaneResidualSource : unsigned char { kLidar = 0, kRadar = 1 };

/// Variance (m²) of the distance d = nᵀ(p − q) of a point p with covariance Σ_p (frame G) to a
/// plane (n, q) with 6×6 covariance Σ_{n,q} over (n, q):  σ² = J Σ_{n,q} Jᵀ + nᵀ Σ_p n,
/// J = [(p − q)ᵀ, −nᵀ] (VoxelMap, Yuan et al. 2022, eq. (9)). The library's one formula: the map's
/// match gate (map/plane_match.hpp) and the association's residual weight
/// (map/point_plane_association.hpp) both call it; a plane's scan-pose term enters through Σ_p.
inline double point_to_plane_variance(const Vec3d& n, const Vec3d& q,
                                      const Eigen::Matrix<double, 6, 6>& cov_nq, const Vec3d& p,
                                      const Mat3d& cov_p) {
  Eigen::Matrix<double, 6, 1> J;
  J.head<3>() = p - q;
  J.tail<3>() = -n;
  return J.dot(cov_nq * J) + n.dot(cov_p * n);
}

/// One point-to-plane residual over (R_G_I, p_G_I).
class PointToPlaneFactor {
 public:
  static constexpr int kResidualDim = 1;
  using Components = ComponentList<nav::R_G_I, nav::p_G_I>;

  PointToPlaneFactor() = default;

  /// @param p_I      the point in the IMU frame, ᴵp = T_I_S·ˢp [m]
  /// @param n_G      unit plane normal in G
  /// @param q_G      a point on the plane (its centre) in G [m]
  /// @param sigma_m  standard deviation of the point-to-plane distance [m], > 0
  /// @param source   LiDAR (eq. (5)) or radar (eq. (6))
  /// Throws std::invalid_argument naming the value when an input is not finite, n is not unit
  /// or σ ≤ 0.
  PointToPlaneFactor(const Vec3d& p_I, const Vec3d& n_G, const Vec3d& q_G, double sigma_m,
                     PlaneResidualSource source = PlaneResidualSource::kLidar)
      : p_I_(p_I), n_G_(n_G), q_G_(q_G), inv_sigma_(1.0 / sigma_m), source_(source) {
    if (!p_I.allFinite() || !n_G.allFinite() || !q_G.allFinite()) {
      throw std::invalid_argument("PointToPlaneFactor: point, normal or centre is not finite");
    }
    if (std::abs(n_G.norm() - 1.0) > 1e-6) {
      throw std::invalid_argument("PointToPlaneFactor: normal is not unit, |n| = " +
                                  std::to_string(n_G.norm()));
    }
    if (!(sigma_m > 0.0) || !std::isfinite(sigma_m)) {
      throw std::invalid_argument("PointToPlaneFactor: sigma_m must be > 0, got " +
                                  std::to_string(sigma_m));
    }
  }

  /// Whitened residual and its Jacobian over (δθ, δp).
  template <class State>
  bool linearize(const State& x, FactorResidual<PointToPlaneFactor>& r,
                 FactorJacobian<PointToPlaneFactor>* J = nullptr) const {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& p = x.template get<nav::p_G_I>();
    const Vec3d Rp = R * p_I_;
    r(0) = inv_sigma_ * n_G_.dot(Rp + p - q_G_);
    if (J != nullptr) {
      // nᵀ·∂(R·Exp(δθ)·a)/∂δθ = −nᵀR[a]×  =  (a × Rᵀn)ᵀ
      const Vec3d Rtn = R.transpose() * n_G_;
      J->template leftCols<3>() = inv_sigma_ * p_I_.cross(Rtn).transpose();
      J->template rightCols<3>() = inv_sigma_ * n_G_.transpose();
    }
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 1, 1>& r) const {
    using T = typename State::Scalar;
    const Mat3<T>& R = x.template get<nav::R_G_I>();
    const Vec3<T>& p = x.template get<nav::p_G_I>();
    r(0) = T(inv_sigma_) * n_G_.cast<T>().dot(R * p_I_.cast<T>() + p - q_G_.cast<T>());
    return true;
  }

  /// The point in I [m].
  const Vec3d& point_I() const { return p_I_; }
  /// Plane normal in G.
  const Vec3d& normal() const { return n_G_; }
  /// Plane centre in G [m].
  const Vec3d& center() const { return q_G_; }
  /// Standard deviation of the distance [m].
  double sigma() const { return 1.0 / inv_sigma_; }
  /// Which sensor the point came from.
  PlaneResidualSource source() const { return source_; }

 private:
  Vec3d p_I_ = Vec3d::Zero();
  Vec3d n_G_ = Vec3d::UnitZ();
  Vec3d q_G_ = Vec3d::Zero();
  double inv_sigma_ = 1.0;
  PlaneResidualSource source_ = PlaneResidualSource::kLidar;
};

}  // namespace fire_livwo
