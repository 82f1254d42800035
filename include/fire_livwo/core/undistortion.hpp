#pragma once
/// @file Backward propagation (motion compensation): each point, taken at its own time inside
/// the scan, is moved into the sensor frame at the scan-end time t_k, so the scan can be treated
/// as sampled at t_k (paper §V-A-2, following FAST-LIO2):
///   ᴸp_k = (T_G_I(t_k) · T_I_L)⁻¹ · T_G_I(t_j) · T_I_L · ᴸp_j.

#include <fire_livwo/core/pose_track.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <limits>

namespace fire_livwo {

/// Undistorts points of one scan against a PoseTrack that covers it.
class Undistorter {
 public:
  /// @param track   poses recorded by ImuPropagator over the scan (non-empty)
  /// @param t_end   the time all points are moved to [s]
  /// @param T_I_S   extrinsics of the sensor S (LiDAR, radar) in the IMU frame
  Undistorter(const PoseTrack& track, double t_end, const Pose& T_I_S)
      : track_(track), T_I_S_(T_I_S) {
    const Pose T_G_Send = track.pose_at(t_end) * T_I_S;
    T_Send_G_ = T_G_Send.inverse();
  }

  /// Moves a point ˢp taken at time t into the sensor frame at t_end. Times may come in any
  /// order; sorted times reuse the last segment (amortised O(1) instead of a binary search).
  Vec3d operator()(const Vec3d& p_S, double t) {
    // The points of one firing share a stamp: their pose is evaluated once (Exp per stamp).
    if (t == t_last_) return T_Send_G_ * (T_G_I_last_ * (T_I_S_ * p_S));
    const auto& knots = track_.knots();
    const bool in_cached = cached_ < knots.size() && knots[cached_].t <= t &&
                           (cached_ + 1 == knots.size() || t < knots[cached_ + 1].t);
    if (!in_cached) {
      if (cached_ + 1 < knots.size() && knots[cached_ + 1].t <= t &&
          (cached_ + 2 >= knots.size() || t < knots[cached_ + 2].t)) {
        ++cached_;
      } else {
        cached_ = track_.segment(t);
      }
    }
    T_G_I_last_ = track_.pose_in_segment(cached_, t);
    t_last_ = t;
    return T_Send_G_ * (T_G_I_last_ * (T_I_S_ * p_S));
  }

 private:
  const PoseTrack& track_;
  Pose T_I_S_;
  Pose T_Send_G_;
  std::size_t cached_ = 0;
  double t_last_ = std::numeric_limits<double>::quiet_NaN();  // stamp of T_G_I_last_ (NaN: none)
  Pose T_G_I_last_;                                           // T_G_I(t_last_)
};

}  // namespace fire_livwo
