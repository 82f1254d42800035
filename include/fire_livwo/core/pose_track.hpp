#pragma once
/// @file The IMU-rate pose track recorded during forward propagation: one knot per propagation
/// step with the input that was held over it, so the pose at any time inside the step follows the
/// same kinematics as the filter (FAST-LIO2's backward propagation uses exactly this).
///
/// Inside the step that starts at knot k (τ = t − t_k):
///   R(t) = R_k·Exp(ω̂_k τ),   p(t) = p_k + v_k τ + ½ a_k τ²,   v(t) = v_k + a_k τ,   ω̂(t) = ω̂_k,
/// so velocity_at() is the time derivative of pose_at().p and angular_rate_at() is the body rate
/// of pose_at().R (R(t)ᵀṘ(t) = [ω̂_k]×). ω̂_k is the interval mean ½(ω₀ + ω₁) − b_g the filter
/// integrated; it differs from the instantaneous rate by at most |ω̇|Δt/2 inside a step.

#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace fire_livwo {

/// A rigid pose T_G_I as rotation and translation.
struct Pose {
  Mat3d R = Mat3d::Identity();  ///< rotation (maps body vectors into G)
  Vec3d p = Vec3d::Zero();      ///< translation [m]

  /// This pose applied to a point.
  Vec3d operator*(const Vec3d& x) const { return R * x + p; }
  /// Composition this ∘ other.
  Pose operator*(const Pose& o) const { return Pose{R * o.R, R * o.p + p}; }
  /// Inverse pose.
  Pose inverse() const { return Pose{R.transpose(), -(R.transpose() * p)}; }
};

/// One knot of the track: the state at t and the motion held until the next knot.
struct TrackKnot {
  double t = 0.0;                   ///< stamp [s]
  Mat3d R_G_I = Mat3d::Identity();  ///< attitude at t
  Vec3d p_G_I = Vec3d::Zero();      ///< position at t [m]
  Vec3d v_G = Vec3d::Zero();        ///< velocity at t [m/s]
  Vec3d omega_I = Vec3d::Zero();    ///< bias-corrected angular rate held from t [rad/s]
  Vec3d acc_G = Vec3d::Zero();      ///< world acceleration R(a − b_a) + g held from t [m/s²]
  Vec3d b_g = Vec3d::Zero();        ///< gyro bias omega_I was corrected with [rad/s]
};

/// Time-ordered knots; pose_at() evaluates the held-input kinematics between them.
class PoseTrack {
 public:
  /// Removes every knot.
  void clear() { knots_.clear(); }
  /// Appends a knot; knots must come in non-decreasing time.
  void push_back(const TrackKnot& k) { knots_.push_back(k); }
  /// Removes the last knot (requires a non-empty track).
  void pop_back() { knots_.pop_back(); }
  /// True without knots.
  bool empty() const { return knots_.empty(); }
  /// Knots in time order.
  const std::vector<TrackKnot>& knots() const { return knots_; }

  /// Index of the knot governing time t: the last knot with knot.t ≤ t (0 before the first).
  std::size_t segment(double t) const {
    const auto it = std::upper_bound(knots_.begin(), knots_.end(), t,
                                     [](double tt, const TrackKnot& k) { return tt < k.t; });
    return it == knots_.begin() ? 0 : static_cast<std::size_t>(it - knots_.begin() - 1);
  }

  /// Pose T_G_I at time t from the governing knot (extrapolates outside the track). Requires a
  /// non-empty track.
  Pose pose_at(double t) const { return pose_in_segment(segment(t), t); }

  /// Pose at t using knot i (no search), for callers that walk sorted times.
  Pose pose_in_segment(std::size_t i, double t) const {
    const TrackKnot& k = knots_[i];
    const double tau = t - k.t;
    return Pose{k.R_G_I * so3::Exp(k.omega_I * tau),
                k.p_G_I + k.v_G * tau + 0.5 * tau * tau * k.acc_G};
  }

  /// Velocity v_G of the IMU origin at time t [m/s]: v_k + a_k (t − t_k), the derivative of
  /// pose_at(t).p (extrapolates outside the track). Requires a non-empty track.
  ///
  /// A factor at its own stamp t inside the scan (Doppler, paper eq. (8); wheel, eq. (12)) that
  /// is evaluated at a filter iterate x (state at the scan end t_e) uses
  ///   v_G(t) = x.v_G + (velocity_at(t) − velocity_at(t_e)),   ∂v_G(t)/∂δv_G = I,
  /// i.e. the track supplies the motion between t and t_e, the iterate the end velocity.
  Vec3d velocity_at(double t) const {
    const TrackKnot& k = knots_[segment(t)];
    return k.v_G + (t - k.t) * k.acc_G;
  }

  /// Bias-corrected angular rate ω̂ in I at time t [rad/s], as integrated by the filter (the
  /// governing step's ω̂ = ½(ω₀ + ω₁) − b̂_g, with b̂_g the bias at propagation time). Paper
  /// eqs. (7), (8) and (12) use this ω̂. Requires a non-empty track.
  Vec3d angular_rate_at(double t) const { return knots_[segment(t)].omega_I; }

  /// The same rate corrected with another gyro bias b_g (e.g. a filter iterate's):
  /// ω̂ = ω_m − b_g = angular_rate_at(t) + b̂_g − b_g, hence ∂ω̂/∂b_g = −I (the Jacobian that
  /// Doppler and wheel factors chain with ∂r/∂ω̂). Requires a non-empty track.
  Vec3d angular_rate_at(double t, const Vec3d& b_g) const {
    const TrackKnot& k = knots_[segment(t)];
    return k.omega_I + k.b_g - b_g;
  }

 private:
  std::vector<TrackKnot> knots_;
};

/// The motion between a measurement's own stamp t and the frame end t_e on a track, for factors
/// evaluated at the frame-end iterate x (Doppler, eq. (8); wheel, eq. (12)):
///   R_G_I(t) = x.R_G_I · ΔR,   v_G(t) = x.v_G + Δv,   ω̂(t) = ω_m − x.b_g.
/// The identity motion (the defaults) is a measurement at t_e.
struct StampMotion {
  Mat3d dR = Mat3d::Identity();   ///< ΔR = R_track(t_e)ᵀ R_track(t)
  Vec3d dv_G = Vec3d::Zero();     ///< Δv = v_track(t) − v_track(t_e) [m/s]
  Vec3d omega_m = Vec3d::Zero();  ///< measured (bias-uncorrected) body rate at t [rad/s]
};

/// The StampMotion of stamp t against the frame end t_e on `track` (non-empty).
inline StampMotion stamp_motion(const PoseTrack& track, double t, double t_e) {
  StampMotion out;
  const std::size_t k = track.segment(t);
  out.dR = track.pose_at(t_e).R.transpose() * track.pose_in_segment(k, t).R;
  out.dv_G = track.velocity_at(t) - track.velocity_at(t_e);
  out.omega_m = track.knots()[k].omega_I + track.knots()[k].b_g;
  return out;
}

}  // namespace fire_livwo
