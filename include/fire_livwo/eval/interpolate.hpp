#pragma once
/// @file Pose of a trajectory at an arbitrary time: linear in position, slerp in attitude.

#include <fire_livwo/eval/stamped_pose.hpp>

#include <algorithm>
#include <optional>

namespace fire_livwo {

/// The pose of `trajectory` (increasing stamps) at time t, interpolated between the two poses
/// around t. Empty when t lies outside the trajectory or the bracketing poses are more than
/// `max_gap_s` apart (a gap in the data is not bridged).
inline std::optional<StampedPose> interpolate_pose(const StampedTrajectory& trajectory, double t,
                                                   double max_gap_s = 0.5) {
  if (trajectory.empty() || !(t >= trajectory.front().t) || !(t <= trajectory.back().t)) {
    return std::nullopt;
  }
  const auto hi = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                   [](const StampedPose& p, double s) { return p.t < s; });
  if (hi->t == t) return *hi;
  const auto lo = hi - 1;  // hi != begin: t > front().t here
  const double span = hi->t - lo->t;
  if (!(span <= max_gap_s)) return std::nullopt;
  const double a = (t - lo->t) / span;
  StampedPose out;
  out.t = t;
  out.p_G_I = (1.0 - a) * lo->p_G_I + a * hi->p_G_I;
  out.q_G_I = lo->q_G_I.slerp(a, hi->q_G_I);
  return out;
}

}  // namespace fire_livwo
