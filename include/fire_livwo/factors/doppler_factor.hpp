#pragma once
/// @file Doppler (range-rate) residual of one static radar point, paper eqs. (7)–(8), at the
/// radar's own stamp t, through the radar–IMU extrinsic T_I_R = (R_I_R, p_I_R):
///
///   eq. (7):  v_R = R_I_Rᵀ (R_G_I(t)ᵀ v_G(t) + ω̂ × p_I_R),     ω̂ = ω_m − b_g,
///   h       = −uᵀ v_R                      (predicted range rate, u = ᴿp/|ᴿp|),
///   r       = (h − d) / σ_d                (d: measured range rate, positive receding).
///
/// Sign: the library takes the sensor's range rate (docs/conventions.md), so a static point gives
/// d = −u·v_R; eq. (8) is written for the opposite sign (v̂ = −d): r here is −(eq. (8))/σ_d, the
/// same squared cost.
///
/// Time: the filter iterate x is the state at the frame end t_e; the pose track supplies the
/// motion between t and t_e (core/pose_track.hpp):
///   R_G_I(t) = x.R_G_I · ΔR,  ΔR = R_track(t_e)ᵀ R_track(t);
///   v_G(t)   = x.v_G + Δv,    Δv = v_track(t) − v_track(t_e);
///   ω_m      = the track's rate at t plus the bias it was corrected with.
/// DopplerTiming holds (ΔR, Δv, ω_m); doppler_timing() reads it off a track.
///
/// Jacobians (right perturbation R ⊞ δθ = R·Exp(δθ)), with a = R_I_R u (the direction in I) and
/// b = R_G_I(t)ᵀ v_G(t):
///   ∂h/∂δθ     = −(ΔR (a × b))ᵀ
///   ∂h/∂δv_G   = −(R_G_I(t) a)ᵀ
///   ∂h/∂δb_g   =  (p_I_R × a)ᵀ          (through ω̂ × p_I_R, ∂ω̂/∂b_g = −I)
///   ∂h/∂δφ     =  (v_R × u)ᵀ            (extrinsic rotation, R_I_R ⊞ δφ = R_I_R·Exp(δφ))
/// all divided by σ_d. doppler_linearize() returns these 1×3 row blocks, so a radar channel can
/// scatter them itself; DopplerFactor and DopplerExtrinsicFactor wrap it in the factor concept.

#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fire_livwo {
namespace nav {
/// Radar → IMU rotation as an augmented state component (online extrinsic calibration).
struct R_I_R : Component<SO3Manifold> {
  static constexpr const char* kName = "R_I_R";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
}  // namespace nav

/// Motion between the radar stamp t and the frame end t_e, from the pose track.
using DopplerTiming = StampMotion;

/// The timing of a radar stamp t against the frame end t_e on `track` (non-empty).
inline DopplerTiming doppler_timing(const PoseTrack& track, double t, double t_e) {
  return stamp_motion(track, t, t_e);
}

/// One static radar point's Doppler measurement and the radar's mounting.
struct DopplerMeasurement {
  Vec3d u_R = Vec3d::UnitX();   ///< unit direction of the point in R
  double range_rate_mps = 0.0;  ///< measured range rate d (positive receding) [m/s]
  double sigma_mps = 0.05;      ///< standard deviation of d [m/s], > 0
  Vec3d p_I_R = Vec3d::Zero();  ///< radar origin in I (lever arm) [m]
  DopplerTiming timing;         ///< motion between the radar stamp and the frame end
};

/// Whitened residual and its 1×3 Jacobian row blocks (see the file comment).
struct DopplerRows {
  double residual = 0.0;       ///< (h − d) / σ_d
  double predicted_mps = 0.0;  ///< h, the predicted range rate [m/s]
  Eigen::RowVector3d d_r_d_theta = Eigen::RowVector3d::Zero();  ///< ∂r/∂δθ of R_G_I
  Eigen::RowVector3d d_r_d_v = Eigen::RowVector3d::Zero();      ///< ∂r/∂δv_G
  Eigen::RowVector3d d_r_d_bg = Eigen::RowVector3d::Zero();     ///< ∂r/∂δb_g
  Eigen::RowVector3d d_r_d_phi = Eigen::RowVector3d::Zero();    ///< ∂r/∂δφ of R_I_R
};

/// Eq. (7): the radar's velocity in R at the measurement's stamp, on any scalar.
template <typename T>
Vec3<T> doppler_radar_velocity(const Mat3<T>& R_G_I, const Vec3<T>& v_G, const Vec3<T>& b_g,
                               const Mat3<T>& R_I_R, const DopplerMeasurement& m) {
  const Mat3<T> R_t = R_G_I * m.timing.dR.cast<T>();
  const Vec3<T> v_t = v_G + m.timing.dv_G.cast<T>();
  const Vec3<T> omega = m.timing.omega_m.cast<T>() - b_g;
  return R_I_R.transpose() * (R_t.transpose() * v_t + omega.cross(m.p_I_R.cast<T>()));
}

/// Residual and (when `rows` asks for it) the Jacobian blocks at state (R_G_I, v_G, b_g, R_I_R).
/// Returns the whitened residual.
inline double doppler_linearize(const Mat3d& R_G_I, const Vec3d& v_G, const Vec3d& b_g,
                                const Mat3d& R_I_R, const DopplerMeasurement& m,
                                DopplerRows* rows = nullptr) {
  const double inv_sigma = 1.0 / m.sigma_mps;
  const Mat3d R_t = R_G_I * m.timing.dR;
  const Vec3d b = R_t.transpose() * (v_G + m.timing.dv_G);
  const Vec3d omega = m.timing.omega_m - b_g;
  const Vec3d v_R = R_I_R.transpose() * (b + omega.cross(m.p_I_R));
  const double h = -m.u_R.dot(v_R);
  const double r = inv_sigma * (h - m.range_rate_mps);
  if (rows != nullptr) {
    const Vec3d a = R_I_R * m.u_R;
    rows->residual = r;
    rows->predicted_mps = h;
    rows->d_r_d_theta = -inv_sigma * (m.timing.dR * a.cross(b)).transpose();
    rows->d_r_d_v = -inv_sigma * (R_t * a).transpose();
    rows->d_r_d_bg = inv_sigma * m.p_I_R.cross(a).transpose();
    rows->d_r_d_phi = inv_sigma * v_R.cross(m.u_R).transpose();
  }
  return r;
}

namespace detail {
/// Checks a measurement; @throws std::invalid_argument naming the value.
inline void check_doppler_measurement(const DopplerMeasurement& m) {
  if (!m.u_R.allFinite() || std::abs(m.u_R.norm() - 1.0) > 1e-6) {
    throw std::invalid_argument("DopplerFactor: u_R must be a unit vector, |u_R| = " +
                                std::to_string(m.u_R.norm()));
  }
  if (!std::isfinite(m.range_rate_mps)) {
    throw std::invalid_argument("DopplerFactor: range_rate_mps is not finite");
  }
  if (!(m.sigma_mps > 0.0) || !std::isfinite(m.sigma_mps)) {
    throw std::invalid_argument("DopplerFactor: sigma_mps must be > 0, got " +
                                std::to_string(m.sigma_mps));
  }
  if (!m.p_I_R.allFinite() || !m.timing.dR.allFinite() || !m.timing.dv_G.allFinite() ||
      !m.timing.omega_m.allFinite()) {
    throw std::invalid_argument("DopplerFactor: lever arm or timing is not finite");
  }
}
}  // namespace detail

/// Doppler residual of one static point. kExtrinsic = false: over (R_G_I, v_G, b_g) with a fixed
/// extrinsic rotation R_I_R (DopplerFactor); true: over (R_G_I, v_G, b_g, R_I_R) with the rotation
/// a state component, ExtendState<NavState, nav::R_I_R> (DopplerExtrinsicFactor). One
/// linearisation (doppler_linearize) and one templated residual serve both.
template <bool kExtrinsic>
class DopplerPointFactor {
 public:
  static constexpr int kResidualDim = 1;
  using Components =
      std::conditional_t<kExtrinsic, ComponentList<nav::R_G_I, nav::v_G, nav::b_g, nav::R_I_R>,
                         ComponentList<nav::R_G_I, nav::v_G, nav::b_g>>;

  DopplerPointFactor() = default;
  /// Fixed extrinsic rotation (DopplerFactor).
  /// @throws std::invalid_argument naming the value for a non-unit direction, σ ≤ 0 or a
  ///         non-finite input.
  template <bool E = kExtrinsic, std::enable_if_t<!E, int> = 0>
  DopplerPointFactor(const DopplerMeasurement& m, const Mat3d& R_I_R) : m_(m), R_I_R_(R_I_R) {
    detail::check_doppler_measurement(m);
    if (!R_I_R.allFinite()) throw std::invalid_argument("DopplerFactor: R_I_R is not finite");
  }
  /// Extrinsic rotation from the state (DopplerExtrinsicFactor). @throws as above.
  template <bool E = kExtrinsic, std::enable_if_t<E, int> = 0>
  explicit DopplerPointFactor(const DopplerMeasurement& m) : m_(m) {
    detail::check_doppler_measurement(m);
  }

  /// Whitened residual and its Jacobian over the components.
  template <class State>
  bool linearize(const State& x, FactorResidual<DopplerPointFactor>& r,
                 FactorJacobian<DopplerPointFactor>* J = nullptr) const {
    DopplerRows rows;
    r(0) = doppler_linearize(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                             x.template get<nav::b_g>(), R_I_R_of(x), m_, J ? &rows : nullptr);
    if (J != nullptr) {
      if constexpr (kExtrinsic) {
        *J << rows.d_r_d_theta, rows.d_r_d_v, rows.d_r_d_bg, rows.d_r_d_phi;
      } else {
        *J << rows.d_r_d_theta, rows.d_r_d_v, rows.d_r_d_bg;
      }
    }
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 1, 1>& r) const {
    using T = typename State::Scalar;
    const Vec3<T> v_R =
        doppler_radar_velocity<T>(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                                  x.template get<nav::b_g>(), R_I_R_of(x), m_);
    r(0) = (-m_.u_R.cast<T>().dot(v_R) - T(m_.range_rate_mps)) / T(m_.sigma_mps);
    return true;
  }

  /// The measurement.
  const DopplerMeasurement& measurement() const { return m_; }
  /// The fixed extrinsic rotation (DopplerFactor only).
  template <bool E = kExtrinsic, std::enable_if_t<!E, int> = 0>
  const Mat3d& R_I_R() const {
    return R_I_R_;
  }

 private:
  // R_I_R on the state's scalar: the state's component, or the fixed rotation cast to it.
  template <class State>
  auto R_I_R_of(const State& x) const {
    using T = typename State::Scalar;
    if constexpr (kExtrinsic) {
      return Mat3<T>(x.template get<nav::R_I_R>());
    } else {
      return Mat3<T>(R_I_R_.cast<T>());
    }
  }

  DopplerMeasurement m_;
  Mat3d R_I_R_ = Mat3d::Identity();  // kExtrinsic = false only
};

/// Doppler residual over (R_G_I, v_G, b_g) with a fixed extrinsic rotation R_I_R.
using DopplerFactor = DopplerPointFactor<false>;
/// Doppler residual over (R_G_I, v_G, b_g, R_I_R): the extrinsic rotation as a state component
/// (ExtendState<NavState, nav::R_I_R>).
using DopplerExtrinsicFactor = DopplerPointFactor<true>;

/// The radar's whole velocity (eq. (7)) and its 3×3 Jacobian blocks at (R_G_I, v_G, b_g) for a
/// fixed R_I_R, with b = R_G_I(t)ᵀ v_G(t):
///   ∂v_R/∂δθ = R_I_Rᵀ [b]× ΔRᵀ,   ∂v_R/∂δv_G = R_I_Rᵀ R_G_I(t)ᵀ,   ∂v_R/∂δb_g = R_I_Rᵀ [p_I_R]×.
/// (−uᵀ times these are doppler_linearize()'s rows.) The Doppler channel's scan gate and the
/// zero-velocity factor use them.
struct RadarVelocityRows {
  Vec3d v_R = Vec3d::Zero();      ///< predicted radar velocity in R [m/s]
  Mat3d d_theta = Mat3d::Zero();  ///< ∂v_R/∂δθ of R_G_I
  Mat3d d_v = Mat3d::Zero();      ///< ∂v_R/∂δv_G
  Mat3d d_bg = Mat3d::Zero();     ///< ∂v_R/∂δb_g
};

/// Eq. (7) with its Jacobian blocks (see RadarVelocityRows); `timing` and `p_I_R` as in
/// DopplerMeasurement.
inline RadarVelocityRows radar_velocity_linearize(const Mat3d& R_G_I, const Vec3d& v_G,
                                                  const Vec3d& b_g, const Mat3d& R_I_R,
                                                  const Vec3d& p_I_R, const DopplerTiming& timing) {
  RadarVelocityRows out;
  const Mat3d R_t = R_G_I * timing.dR;
  const Vec3d b = R_t.transpose() * (v_G + timing.dv_G);
  const Vec3d omega = timing.omega_m - b_g;
  out.v_R = R_I_R.transpose() * (b + omega.cross(p_I_R));
  out.d_theta = R_I_R.transpose() * so3::hat(b) * timing.dR.transpose();
  out.d_v = R_I_R.transpose() * R_t.transpose();
  out.d_bg = R_I_R.transpose() * so3::hat(p_I_R);
  return out;
}

/// The radar's ego velocity as one 3-DoF measurement (a zero-velocity scan: v_R = 0 with
/// σ_zero² I; or any RANSAC + LS ego velocity with its covariance): r = W (v̂_R − v_meas),
/// WᵀW = Σ⁻¹, over (R_G_I, v_G, b_g) with a fixed extrinsic.
class RadarVelocityFactor {
 public:
  static constexpr int kResidualDim = 3;
  using Components = ComponentList<nav::R_G_I, nav::v_G, nav::b_g>;

  RadarVelocityFactor() = default;
  /// @param v_R_meas  measured radar velocity in R [m/s]
  /// @param cov       its covariance [m²/s²], symmetric positive definite
  /// @param R_I_R, p_I_R  the radar mounting
  /// @param timing    motion between the radar stamp and the frame end
  /// @throws std::invalid_argument for a non-finite input or a covariance that is not positive
  ///         definite.
  RadarVelocityFactor(const Vec3d& v_R_meas, const Mat3d& cov, const Mat3d& R_I_R,
                      const Vec3d& p_I_R, const DopplerTiming& timing)
      : v_meas_(v_R_meas), R_I_R_(R_I_R), p_I_R_(p_I_R), timing_(timing) {
    if (!v_R_meas.allFinite() || !cov.allFinite() || !R_I_R.allFinite() || !p_I_R.allFinite() ||
        !timing.dR.allFinite() || !timing.dv_G.allFinite() || !timing.omega_m.allFinite()) {
      throw std::invalid_argument("RadarVelocityFactor: an input is not finite");
    }
    const Eigen::LLT<Mat3d> llt(0.5 * (cov + cov.transpose()));
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument("RadarVelocityFactor: the covariance is not positive definite");
    }
    // Σ = L Lᵀ → W = L⁻¹ whitens: WᵀW = Σ⁻¹.
    W_ = llt.matrixL().solve(Mat3d::Identity());
  }

  /// Whitened residual and its Jacobian over (δθ, δv_G, δb_g).
  template <class State>
  bool linearize(const State& x, FactorResidual<RadarVelocityFactor>& r,
                 FactorJacobian<RadarVelocityFactor>* J = nullptr) const {
    const RadarVelocityRows rows =
        radar_velocity_linearize(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                                 x.template get<nav::b_g>(), R_I_R_, p_I_R_, timing_);
    r = W_ * (rows.v_R - v_meas_);
    if (J != nullptr) *J << W_ * rows.d_theta, W_ * rows.d_v, W_ * rows.d_bg;
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, 3, 1>& r) const {
    using T = typename State::Scalar;
    DopplerMeasurement m;
    m.p_I_R = p_I_R_;
    m.timing = timing_;
    const Vec3<T> v_R =
        doppler_radar_velocity<T>(x.template get<nav::R_G_I>(), x.template get<nav::v_G>(),
                                  x.template get<nav::b_g>(), R_I_R_.cast<T>(), m);
    r = W_.cast<T>() * (v_R - v_meas_.cast<T>());
    return true;
  }

  /// The measured radar velocity.
  const Vec3d& measured() const { return v_meas_; }

 private:
  Vec3d v_meas_ = Vec3d::Zero();
  Mat3d W_ = Mat3d::Identity();
  Mat3d R_I_R_ = Mat3d::Identity();
  Vec3d p_I_R_ = Vec3d::Zero();
  DopplerTiming timing_;
};

/// Robust gating of Doppler residuals against the predicted state (GaRLIO-style).
struct DopplerGateConfig {
  /// A point is used when |h − d| ≤ max_normalized_innovation · √(σ_d² + σ_h²), with σ_h² the
  /// predicted variance of h (J P Jᵀ, 0 when unknown). 3.0 ≈ the 99.7 % bound.
  double max_normalized_innovation = 3.0;
  /// The whole scan is skipped when the RANSAC ego velocity differs from the predicted v_R by
  /// more than this [m/s] (GaRLIO: 0.5).
  double max_ego_velocity_difference_mps = 0.5;
};

/// True when the point's innovation h − d passes the gate. `predicted_variance` is σ_h² [m²/s²].
inline bool doppler_point_passes(double predicted_mps, double measured_mps, double sigma_mps,
                                 double predicted_variance, const DopplerGateConfig& gate) {
  const double s2 = sigma_mps * sigma_mps + std::max(0.0, predicted_variance);
  const double e = predicted_mps - measured_mps;
  return std::isfinite(e) &&
         e * e <= gate.max_normalized_innovation * gate.max_normalized_innovation * s2;
}

/// True when the scan's ego velocity (RANSAC + LS, in R) agrees with the predicted v_R.
inline bool doppler_scan_passes(const Vec3d& ego_v_R, const Vec3d& predicted_v_R,
                                const DopplerGateConfig& gate) {
  const double d = (ego_v_R - predicted_v_R).norm();
  return std::isfinite(d) && d <= gate.max_ego_velocity_difference_mps;
}

}  // namespace fire_livwo
