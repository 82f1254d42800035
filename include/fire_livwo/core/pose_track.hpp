#pragma once
/// @file The IMU-rate pose track recorded during forward propagation: one knot per propagation
/// step with the input that was held over it, so the pose at any time inside the step follows the
/// same kinematics as the filter (FAST-LIO2's backward propagation uses exactly this).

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
};

/// Time-ordered knots; pose_at() evaluates the held-input kinematics between them.
class PoseTrack {
 public:
  /// Removes every knot.
  void clear() { knots_.clear(); }
  /// Appends a knot; knots must come in non-decreasing time.
  void push_back(const TrackKnot& k) { knots_.push_back(k); }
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

 private:
  std::vector<TrackKnot> knots_;
};

}  // namespace fire_livwo
