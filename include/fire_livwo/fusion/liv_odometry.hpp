#pragma once
/// @file The LiDAR–inertial–visual odometry (LIV, the paper's FIRE-Base; FAST-LIVO2's
/// structure on the unified VoxelMap): Odometry<LivState, LidarChannel, CameraChannel> over the
/// navigation state with the inverse exposure τ appended (eq. (11)). The LiDAR updates first, the
/// camera after it on that posterior (odometry.hpp's appearance stage; camera_channel.hpp says
/// why). Its template instance is compiled once, in src/fusion/liv_odometry.cpp.

#include <fire_livwo/fusion/camera_channel.hpp>
#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/odometry.hpp>
#include <fire_livwo/vision/photometric_factor.hpp>

#include <vector>

namespace fire_livwo {

/// Navigation state + inverse exposure (21 + 1 = 22 DoF).
using LivState = ExtendState<NavState, nav::inv_exposure>;

/// The LiDAR–inertial–visual odometry; see the file comment. Not thread-safe.
class LivOdometry : public Odometry<LivState, LidarChannel<LivState>, CameraChannel<LivState>> {
 public:
  using Base = Odometry<LivState, LidarChannel<LivState>, CameraChannel<LivState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param camera  the camera channel's settings (validated, naming the key)
  /// @param rig     intrinsics and extrinsics; rig.T_I_L is also the LiDAR channel's extrinsic
  LivOdometry(const LioConfig& config, const CameraChannelConfig& camera, const CameraRig& rig);

  /// The camera channel.
  const CameraChannel<LivState>& camera() const { return channel<CameraChannel<LivState>>(); }
  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const {
    return channel<LidarChannel<LivState>>().points_L();
  }
};

extern template class Odometry<LivState, LidarChannel<LivState>, CameraChannel<LivState>>;

}  // namespace fire_livwo
