#pragma once
/// @file The LiDAR–inertial–wheel odometry: Odometry<LiwState, LidarChannel, WheelChannel> over
/// the navigation state with the wheel lever arm p_I_W and scale s_W appended (paper eq. (12)
/// with online calibration). The wheel channel's weight comes from the mode policy: always on in
/// `livw`, on while D_G = 1 in the adaptive mode (`full`). Its template instance is compiled
/// once, in src/fusion/liw_odometry.cpp.

#include <fire_livwo/factors/wheel_factor.hpp>
#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/odometry.hpp>
#include <fire_livwo/fusion/wheel_channel.hpp>

#include <vector>

namespace fire_livwo {

/// Navigation state + wheel lever arm + wheel scale (21 + 1 = 22 DoF).
using LiwState = ExtendState<NavState, nav::p_I_W, nav::s_W>;

/// The LiDAR–inertial–wheel odometry; see the file comment. Not thread-safe.
class LiwOdometry : public Odometry<LiwState, LidarChannel<LiwState>, WheelChannel<LiwState>> {
 public:
  using Base = Odometry<LiwState, LidarChannel<LiwState>, WheelChannel<LiwState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param T_I_L   LiDAR extrinsic (maps LiDAR-frame points into I)
  /// @param mount   the wheel's mounting from the calibration (R_I_W, p_I_W, scale); the wheel
  ///                channel's settings are config.wheel
  LiwOdometry(const LioConfig& config, const Pose& T_I_L, const WheelMounting& mount);

  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const {
    return channel<LidarChannel<LiwState>>().points_L();
  }
  /// The wheel channel's counts over the run.
  const WheelChannelStats& wheel_stats() const { return channel<WheelChannel<LiwState>>().stats(); }
};

extern template class Odometry<LiwState, LidarChannel<LiwState>, WheelChannel<LiwState>>;

}  // namespace fire_livwo
