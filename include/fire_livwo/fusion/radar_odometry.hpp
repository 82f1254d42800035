#pragma once
/// @file The odometries with radar (paper §V-A-2): Odometry<NavState, ...> over the radar
/// point-to-plane channel (geometric stage) and the Doppler channel (velocity stage), sharing one
/// radar front end (radar_frame_processor.hpp):
///   RioOdometry   radar–inertial: IMU + Doppler + radar geometry, no LiDAR, no camera (`rio`).
///                 Its frames are the radar scans (FrameAssembler with FrameClock::kRadar); a
///                 frame that only the Doppler constrained is usable (degraded), so the radar map
///                 grows from Doppler-aided poses (TrackingConfig::velocity_only_usable, set by
///                 the constructor).
///   LivrOdometry  LiDAR + radar: the LiDAR and radar points against the one VoxelMap in the
///                 geometric stage, the Doppler in the velocity stage (`livr`).
/// Each template instance is compiled once, in src/fusion/.

#include <fire_livwo/fusion/doppler_channel.hpp>
#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/odometry.hpp>
#include <fire_livwo/fusion/radar_frame_processor.hpp>
#include <fire_livwo/fusion/radar_point_channel.hpp>

#include <memory>
#include <vector>

namespace fire_livwo {

/// The radar–inertial odometry; see the file comment. Not thread-safe.
class RioOdometry
    : public Odometry<NavState, RadarPointChannel<NavState>, DopplerChannel<NavState>> {
 public:
  using Base = Odometry<NavState, RadarPointChannel<NavState>, DopplerChannel<NavState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value); its
  ///                tracking.velocity_only_usable is set (see the file comment)
  /// @param mount   the radar's mounting T_I_R; the channels' settings are config.radar
  RioOdometry(const LioConfig& config, const RadarMounting& mount);

  /// The Doppler channel (its counts and the NIS of the last frame's scans).
  const DopplerChannel<NavState>& doppler() const { return channel<DopplerChannel<NavState>>(); }
  /// The radar point-to-plane channel.
  const RadarPointChannel<NavState>& radar_points() const {
    return channel<RadarPointChannel<NavState>>();
  }

 private:
  RioOdometry(const LioConfig& config, const RadarMounting& mount,
              const std::shared_ptr<RadarFrameProcessor>& front_end);
};

/// The LiDAR–radar–inertial odometry; see the file comment. Not thread-safe.
class LivrOdometry : public Odometry<NavState, LidarChannel<NavState>, RadarPointChannel<NavState>,
                                     DopplerChannel<NavState>> {
 public:
  using Base = Odometry<NavState, LidarChannel<NavState>, RadarPointChannel<NavState>,
                        DopplerChannel<NavState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param T_I_L   LiDAR extrinsic (maps LiDAR-frame points into I)
  /// @param mount   the radar's mounting T_I_R; the radar channels' settings are config.radar
  LivrOdometry(const LioConfig& config, const Pose& T_I_L, const RadarMounting& mount);

  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const {
    return channel<LidarChannel<NavState>>().points_L();
  }
  /// The Doppler channel.
  const DopplerChannel<NavState>& doppler() const { return channel<DopplerChannel<NavState>>(); }
  /// The radar point-to-plane channel.
  const RadarPointChannel<NavState>& radar_points() const {
    return channel<RadarPointChannel<NavState>>();
  }

 private:
  LivrOdometry(const LioConfig& config, const Pose& T_I_L, const RadarMounting& mount,
               const std::shared_ptr<RadarFrameProcessor>& front_end);
};

extern template class Odometry<NavState, RadarPointChannel<NavState>, DopplerChannel<NavState>>;
extern template class Odometry<NavState, LidarChannel<NavState>, RadarPointChannel<NavState>,
                               DopplerChannel<NavState>>;

}  // namespace fire_livwo
