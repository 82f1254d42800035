#pragma once
/// @file Wheel-odometry residual with the non-holonomic constraint, paper eq. (12), at the
/// twist's stamp t, through the wheel frame W (R_I_W fixed, origin p_I_W in I):
///
///   v_I  = R_G_I(t)ᵀ v_G(t) + ω̂ × p_I_W         (velocity of W's origin in I, ω̂ = ω_m − b_g)
///   v_W  = R_I_Wᵀ v_I
///   h    = S v_W,  S = diag(s_W, 1, 1)          (measured = s_W · true along x_W, calibration.hpp)
///   r    = Σ⁻½ (h − z)                          z = (encoder speed, 0, 0): forward measured,
///                                               lateral and vertical zero (NHC)
/// with Σ = diag(σ_fwd², σ_lat², σ_vert²) per axis. Time: as the Doppler factor, the iterate x is
/// the state at the frame end and StampMotion (core/pose_track.hpp) carries the motion between t
/// and t_e; the wheel channel interpolates its twists to t_e, where the motion is the identity.
///
/// Jacobians (right perturbation R ⊞ δθ = R·Exp(δθ), M = Σ⁻½ S R_I_Wᵀ, R_t = R_G_I ΔR):
///   ∂r/∂δθ     = M ΔRᵀ [R_G_Iᵀ v_G(t)]×
///   ∂r/∂δv_G   = M R_tᵀ
///   ∂r/∂δb_g   = M [p_I_W]×                  (ω̂ × p = −[p]× ω̂, ∂ω̂/∂b_g = −I)
///   ∂r/∂δp_I_W = M [ω̂]×
///   ∂r/∂δs_W   = Σ⁻½ e_x (v_W)_x
/// wheel_linearize() returns these blocks; WheelNhcFactor picks its own: WheelFactor (fixed
/// p_I_W and s_W) or WheelCalibrationFactor (both as augmented states,
/// ExtendState<NavState, p_I_W, s_W>). The templated wheel_residual() is the one formula both
/// factors' autodiff checks use.
///
/// WheelYawRateFactor: the encoders' yaw rate against the gyro, r = ((R_I_Wᵀ ω̂)_z − ω_z)/σ,
/// ∂r/∂δb_g = −(R_I_W e_z)ᵀ/σ. A skid-steer robot's encoder yaw is off by tens of percent
/// (track slip), so the wheel channel leaves it off by default.

#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fire_livwo {
namespace nav {
/// Wheel-frame origin in I (lever arm) as an augmented state component [m].
struct p_I_W : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "p_I_W";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
/// Wheel scale factor as an augmented state component (measured = s_W · true, unitless).
struct s_W : Component<EuclideanManifold<1>> {
  static constexpr const char* kName = "s_W";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
}  // namespace nav

/// One wheel twist (interpolated to its evaluation time) and the wheel mounting.
struct WheelMeasurement {
  Vec3d v_W = Vec3d::Zero();  ///< measured velocity in W [m/s]: (forward, 0, 0) under the NHC
  /// σ per axis of W [m/s] (forward, lateral, vertical), each > 0.
  Vec3d sigma_mps = Vec3d(0.02, 0.05, 0.05);
  Mat3d R_I_W = Mat3d::Identity();  ///< wheel frame → IMU rotation (fixed)
  Vec3d p_I_W = Vec3d::Zero();      ///< lever arm [m] (WheelFactor; the state's otherwise)
  double scale = 1.0;               ///< wheel scale (WheelFactor; the state's otherwise)
  StampMotion timing;               ///< motion between the twist's time and the frame end
};

/// Whitened residual and its Jacobian blocks (see the file comment).
struct WheelRows {
  Vec3d residual = Vec3d::Zero();   ///< Σ⁻½ (h − z)
  Vec3d predicted = Vec3d::Zero();  ///< h, the predicted measurement [m/s]
  Mat3d d_theta = Mat3d::Zero();    ///< ∂r/∂δθ of R_G_I
  Mat3d d_v = Mat3d::Zero();        ///< ∂r/∂δv_G
  Mat3d d_bg = Mat3d::Zero();       ///< ∂r/∂δb_g
  Mat3d d_p = Mat3d::Zero();        ///< ∂r/∂δp_I_W
  Vec3d d_s = Vec3d::Zero();        ///< ∂r/∂δs_W
};

/// Eq. (12) on any scalar: the whitened residual at (R_G_I, v_G, b_g) with lever arm p and
/// scale s.
template <typename T>
Vec3<T> wheel_residual(const Mat3<T>& R_G_I, const Vec3<T>& v_G, const Vec3<T>& b_g,
                       const Vec3<T>& p_I_W, const T& s_W, const WheelMeasurement& m) {
  const Mat3<T> R_t = R_G_I * m.timing.dR.cast<T>();
  const Vec3<T> omega = m.timing.omega_m.cast<T>() - b_g;
  const Vec3<T> v_I = R_t.transpose() * (v_G + m.timing.dv_G.cast<T>()) + omega.cross(p_I_W);
  Vec3<T> h = m.R_I_W.transpose().cast<T>() * v_I;
  h.x() *= s_W;
  Vec3<T> r;
  for (int i = 0; i < 3; ++i) r(i) = (h(i) - T(m.v_W(i))) / T(m.sigma_mps(i));
  return r;
}

/// Residual and (when `rows` asks for it) the Jacobian blocks; returns the whitened residual.
inline Vec3d wheel_linearize(const Mat3d& R_G_I, const Vec3d& v_G, const Vec3d& b_g,
                             const Vec3d& p_I_W, double s_W, const WheelMeasurement& m,
                             WheelRows* rows = nullptr) {
  const Mat3d R_t = R_G_I * m.timing.dR;
  const Vec3d v_t = v_G + m.timing.dv_G;
  const Vec3d omega = m.timing.omega_m - b_g;
  const Vec3d v_I = R_t.transpose() * v_t + omega.cross(p_I_W);
  const Vec3d v_W = m.R_I_W.transpose() * v_I;
  Vec3d h = v_W;
  h.x() *= s_W;
  const Vec3d inv_sigma = m.sigma_mps.cwiseInverse();
  const Vec3d r = inv_sigma.cwiseProduct(h - m.v_W);
  if (rows != nullptr) {
    Mat3d M = m.R_I_W.transpose();
    M.row(0) *= s_W;
    M = inv_sigma.asDiagonal() * M;
    rows->residual = r;
    rows->predicted = h;
    rows->d_theta = M * m.timing.dR.transpose() * so3::hat(Vec3d(R_G_I.transpose() * v_t));
    rows->d_v = M * R_t.transpose();
    rows->d_bg = M * so3::hat(p_I_W);
    rows->d_p = M * so3::hat(omega);
    rows->d_s = Vec3d(inv_sigma.x() * v_W.x(), 0.0, 0.0);
  }
  return r;
}

namespace detail {
/// Checks a measurement; @throws std::invalid_argument naming the value.
inline void check_wheel_measurement(const WheelMeasurement& m, const char* who) {
  if (!m.v_W.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": v_W is not finite");
  }
  for (int i = 0; i < 3; ++i) {
    if (!(m.sigma_mps(i) > 0.0) || !std::isfinite(m.sigma_mps(i))) {
      throw std::invalid_argument(std::string(who) + ": sigma_mps(" + std::to_string(i) +
                                  ") must be finite and > 0, got " +
                                  std::to_string(m.sigma_mps(i)));
    }
  }
  if (!m.R_I_W.allFinite() || !m.p_I_W.allFinite() || !std::isfinite(m.scale) ||
      !m.timing.dR.allFinite() || !m.timing.dv_G.allFinite() || !m.timing.omega_m.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": mounting or timing is not finite");
  }
}
}  // namespace detail

/// Wheel NHC residual over (R_G_I, v_G, b_g); with kCalibrated also over (p_I_W, s_W), the lever
/// arm and scale as augmented states, else the measurement's fixed p_I_W and scale.
template <bool kCalibrated>
class WheelNhcFactor {
 public:
  static constexpr int kResidualDim = 3;
  using Components =
      std::conditional_t<kCalibrated,
                         ComponentList<nav::R_G_I, nav::v_G, nav::b_g, nav::p_I_W, nav::s_W>,
                         ComponentList<nav::R_G_I, nav::v_G, nav::b_g>>;

  WheelNhcFactor() = default;
  /// @throws std::invalid_argument naming the value for σ ≤ 0 or a non-finite input.
  explicit WheelNhcFactor(const WheelMeasurement& m) : m_(m) {
    detail::check_wheel_measurement(m, kCalibrated ? "WheelCalibrationFactor" : "WheelFactor");
  }

  /// Whitened residual and its Jacobian over (δθ, δv_G, δb_g[, δp_I_W, δs_W]).
  template <class State>
  bool linearize(const State& x, FactorResidual<WheelNhcFactor>& r,
                 FactorJacobian<WheelNhcFactor>* J = nullptr) const {
    WheelRows rows;
    r = wheel_linearize(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                        x.template get<nav::b_g>(), lever_arm(x), scale(x), m_,
                        J ? &rows : nullptr);
    if (J == nullptr) return true;
    if constexpr (kCalibrated) {
      *J << rows.d_theta, rows.d_v, rows.d_bg, rows.d_p, rows.d_s;
    } else {
      *J << rows.d_theta, rows.d_v, rows.d_bg;
    }
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 3, 1>& r) const {
    using T = typename State::Scalar;
    r = wheel_residual<T>(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                          x.template get<nav::b_g>(), lever_arm(x), scale(x), m_);
    return true;
  }

  /// The measurement.
  const WheelMeasurement& measurement() const { return m_; }

 private:
  template <class State>
  Vec3<typename State::Scalar> lever_arm(const State& x) const {
    if constexpr (kCalibrated) {
      return x.template get<nav::p_I_W>();
    } else {
      return m_.p_I_W.cast<typename State::Scalar>();
    }
  }
  template <class State>
  typename State::Scalar scale(const State& x) const {
    if constexpr (kCalibrated) {
      return x.template get<nav::s_W>()(0);
    } else {
      return typename State::Scalar(m_.scale);
    }
  }

  WheelMeasurement m_;
};

/// Wheel NHC residual with the lever arm and scale of the measurement (held fixed).
using WheelFactor = WheelNhcFactor<false>;
/// Wheel NHC residual with the lever arm and scale from the state (online calibration; the
/// measurement's p_I_W and scale are unused).
using WheelCalibrationFactor = WheelNhcFactor<true>;

/// The encoders' yaw rate against the gyro (see the file comment); informs b_g only.
class WheelYawRateFactor {
 public:
  static constexpr int kResidualDim = 1;
  using Components = ComponentList<nav::b_g>;

  WheelYawRateFactor() = default;
  /// @param yaw_rate  measured yaw rate about z_W [rad/s]
  /// @param sigma     its σ [rad/s], > 0
  /// @param omega_m   measured (bias-uncorrected) gyro rate at the twist's time [rad/s]
  /// @throws std::invalid_argument naming the value for σ ≤ 0 or a non-finite input.
  WheelYawRateFactor(double yaw_rate, double sigma, const Vec3d& omega_m, const Mat3d& R_I_W)
      : z_(yaw_rate), sigma_(sigma), omega_m_(omega_m), axis_I_(R_I_W.col(2)) {
    if (!std::isfinite(yaw_rate) || !omega_m.allFinite() || !R_I_W.allFinite()) {
      throw std::invalid_argument("WheelYawRateFactor: input is not finite");
    }
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      throw std::invalid_argument("WheelYawRateFactor: sigma must be finite and > 0, got " +
                                  std::to_string(sigma));
    }
  }

  /// Whitened residual and its Jacobian over δb_g.
  template <class State>
  bool linearize(const State& x, FactorResidual<WheelYawRateFactor>& r,
                 FactorJacobian<WheelYawRateFactor>* J = nullptr) const {
    r(0) = (axis_I_.dot(omega_m_ - x.template get<nav::b_g>()) - z_) / sigma_;
    if (J != nullptr) *J = -axis_I_.transpose() / sigma_;
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 1, 1>& r) const {
    using T = typename State::Scalar;
    const Vec3<T> omega = omega_m_.cast<T>() - x.template get<nav::b_g>();
    r(0) = (axis_I_.cast<T>().dot(omega) - T(z_)) / T(sigma_);
    return true;
  }

 private:
  double z_ = 0.0;
  double sigma_ = 0.01;
  Vec3d omega_m_ = Vec3d::Zero();
  Vec3d axis_I_ = Vec3d::UnitZ();
};

}  // namespace fire_livwo
