#pragma once
/// @file The LiDAR-inertial odometry: Odometry<NavState, LidarChannel<NavState>> (paper §V-A/§V-D
/// with the LiDAR only, FAST-LIO2 / VoxelMap pipeline) behind the constructor the tools and tests
/// use. Its template instance is compiled once, in src/fusion/lio_odometry.cpp.

#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/odometry.hpp>

#include <vector>

namespace fire_livwo {

/// The LiDAR-inertial odometry; see the file comment. Not thread-safe.
class LioOdometry : public Odometry<NavState, LidarChannel<NavState>> {
 public:
  using Base = Odometry<NavState, LidarChannel<NavState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param T_I_L   LiDAR extrinsic (maps LiDAR-frame points into I)
  LioOdometry(const LioConfig& config, const Pose& T_I_L);

  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const {
    return channel<LidarChannel<NavState>>().points_L();
  }
};

extern template class Odometry<NavState, LidarChannel<NavState>>;

}  // namespace fire_livwo
