// One frame's outcome for a live consumer (see frame_output.hpp).
#include "frame_output.hpp"

#include <cmath>

#include <fire_livwo/fusion/liw_odometry.hpp>
#ifdef FIRE_LIVWO_HAVE_LIV
#include <fire_livwo/fusion/full_odometry.hpp>
#include <fire_livwo/fusion/liv_odometry.hpp>
#endif

namespace fire_livwo::app {

template <class State>
FrameOutput frame_output_of(const OdometryFrameResult<State>& r, const Frame& frame,
                            const RunRecorder& recorder) {
  static_assert(State::template offset<nav::p_G_I>() == NavState::offset<nav::p_G_I>() &&
                    State::template offset<nav::R_G_I>() == NavState::offset<nav::R_G_I>() &&
                    State::template offset<nav::v_G>() == NavState::offset<nav::v_G>() &&
                    State::template offset<nav::b_g>() == NavState::offset<nav::b_g>(),
                "the navigation components come first in every odometry state");
  FrameOutput o;
  o.frame = &frame;
  o.t = r.t;
  o.has_pose = r.has_pose();
  o.status = to_string(r.status);
  o.reason = to_string(r.reason);
  o.tracking = to_string(r.tracking);
  o.mode = to_string(r.decision.mode);
  o.failed = recorder.failed();
  o.failure_reason = recorder.failure_reason();
  if (r.geometric_evaluated) o.o_g = r.geometric.observability;
  o.d_g = r.decision.geometric_degenerate;
  const ChannelReport& camera = r.channel(ChannelKind::kCamera);
  o.o_v = camera.observability;
  o.d_v = std::isfinite(camera.observability) && camera.degenerate;
  if (!o.has_pose) return o;

  const Eigen::Matrix3d R = r.T_G_I.R;
  o.p_G_I = r.T_G_I.p;
  o.q_G_I = Eigen::Quaterniond(R).normalized();
  o.v_G = r.state.template get<nav::v_G>();
  if (!frame.imu.empty()) o.omega_I = frame.imu.back().gyro - r.state.template get<nav::b_g>();

  const int p0 = NavState::offset<nav::p_G_I>();
  const int a0 = NavState::offset<nav::R_G_I>();
  const int v0 = NavState::offset<nav::v_G>();
  const int g0 = NavState::offset<nav::b_g>();
  const auto& P = r.covariance;
  // Pose: [δp_G; δφ_G] = diag(I, R̂) [δp_G; δθ] (right perturbation: δφ = R̂ δθ).
  Eigen::Matrix<double, 6, 6> Pp;
  Pp.block<3, 3>(0, 0) = P.template block<3, 3>(p0, p0);
  Pp.block<3, 3>(0, 3) = P.template block<3, 3>(p0, a0) * R.transpose();
  Pp.block<3, 3>(3, 0) = R * P.template block<3, 3>(a0, p0);
  Pp.block<3, 3>(3, 3) = R * P.template block<3, 3>(a0, a0) * R.transpose();
  o.pose_covariance = 0.5 * (Pp + Pp.transpose());
  // Twist: [δv_I; δω_I] = diag(R̂ᵀ, −I) [δv_G; δb_g] (the rotation's own error on v_I left out).
  Eigen::Matrix<double, 6, 6> Pt;
  Pt.block<3, 3>(0, 0) = R.transpose() * P.template block<3, 3>(v0, v0) * R;
  Pt.block<3, 3>(0, 3) = -R.transpose() * P.template block<3, 3>(v0, g0);
  Pt.block<3, 3>(3, 0) = -P.template block<3, 3>(g0, v0) * R;
  Pt.block<3, 3>(3, 3) = P.template block<3, 3>(g0, g0);
  o.twist_covariance = 0.5 * (Pt + Pt.transpose());
  return o;
}

template FrameOutput frame_output_of<NavState>(const OdometryFrameResult<NavState>&, const Frame&,
                                               const RunRecorder&);
template FrameOutput frame_output_of<LiwState>(const OdometryFrameResult<LiwState>&, const Frame&,
                                               const RunRecorder&);
#ifdef FIRE_LIVWO_HAVE_LIV
template FrameOutput frame_output_of<LivState>(const OdometryFrameResult<LivState>&, const Frame&,
                                               const RunRecorder&);
template FrameOutput frame_output_of<FullState>(const OdometryFrameResult<FullState>&, const Frame&,
                                                const RunRecorder&);
#endif

}  // namespace fire_livwo::app
