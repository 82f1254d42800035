#pragma once
/// @file What one odometry frame gave, whatever the odometry's state type: the pose, velocity and
/// their covariance in the frames a consumer publishes, the health, the mode and the detectors'
/// readings. ModeRun hands it to a live consumer (the ROS node, src/ros) after every frame
/// (ModeRun::set_frame_hook).

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <fire_livwo/fusion/frame.hpp>
#include <fire_livwo/fusion/lio_result.hpp>

#include "run_report.hpp"

namespace fire_livwo::app {

/// One frame's outcome (see the file comment).
struct FrameOutput {
  const Frame* frame = nullptr;  ///< the frame's measurements (valid during the hook only)
  double t = 0.0;                ///< state time = scan end [s]
  bool has_pose = false;         ///< initialised: the pose, velocity and covariance are set
  const char* status = "";       ///< to_string(LioStatus): "initialising", "ok", ...
  const char* reason = "";       ///< to_string(LioNoUpdateReason): "none", "too-few-matches", ...
  const char* tracking = "";     ///< to_string(TrackingState): "tracking", "degraded", "lost"
  const char* mode = "";         ///< the fusion mode in force ("lio", "livw", ...)
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();            ///< position of I in G [m]
  Eigen::Quaterniond q_G_I = Eigen::Quaterniond::Identity();  ///< attitude of I in G
  Eigen::Vector3d v_G = Eigen::Vector3d::Zero();              ///< velocity of I in G [m/s]
  /// Angular rate of I in I: the frame's last gyro sample minus the estimated bias [rad/s]
  /// (zero without IMU samples).
  Eigen::Vector3d omega_I = Eigen::Vector3d::Zero();
  /// Covariance of [position in G (m), attitude error as a rotation of G (rad)]: the filter's
  /// right-perturbation attitude error δθ (R̂ = R Exp(δθ)) rotated by R̂ into G.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Covariance of [velocity in I (m/s), angular rate in I (rad/s)]: the velocity's rotated
  /// into I, the rate's that of the gyro bias estimate (the gyro's white noise not included).
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double o_g = std::numeric_limits<double>::quiet_NaN();  ///< O_G (NaN when not evaluated)
  double o_v = std::numeric_limits<double>::quiet_NaN();  ///< O_V (NaN without an image)
  bool d_g = false;                                       ///< D_G (geometric degeneracy)
  bool d_v = false;                                       ///< D_V (visual degeneracy)
  bool failed = false;         ///< the run's failure criterion fired (this frame or before)
  std::string failure_reason;  ///< why, when failed
};

/// The output of one frame's result (State: NavState, LiwState, LivState, FullState; instantiated
/// in frame_output.cpp); `recorder` (which booked `r` already) gives the failure.
template <class State>
FrameOutput frame_output_of(const OdometryFrameResult<State>& r, const Frame& frame,
                            const RunRecorder& recorder);

}  // namespace fire_livwo::app
