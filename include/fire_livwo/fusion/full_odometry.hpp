#pragma once
/// @file The full system (paper §V, FIRE-LIVWO): one Odometry over every channel —
///   geometric stage   LiDAR and radar points against the one VoxelMap (eqs. 5, 6),
///   velocity stage    Doppler (eqs. 7–8), wheel NHC with online lever arm and scale (eq. 12),
///   appearance stage  the sparse direct photometric channel (eq. 11) —
/// over the navigation state with the wheel lever arm p_I_W, the wheel scale s_W and the inverse
/// exposure τ appended. Which channels act is the ModePolicy's decision per frame: adaptive in
/// `full` (LIV nominal, LIVR when D_V = 1, LIVW when D_G = 1, LIVRW when both), fixed in `livrw`
/// and `all`. A channel with weight 0 still prepares (the detectors and the reports read it) but
/// adds no information. Its template instance is compiled once, in src/fusion/full_odometry.cpp
/// (with the vision module: the camera channel needs OpenCV).

#include <fire_livwo/factors/wheel_factor.hpp>
#include <fire_livwo/fusion/camera_channel.hpp>
#include <fire_livwo/fusion/doppler_channel.hpp>
#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/odometry.hpp>
#include <fire_livwo/fusion/radar_frame_processor.hpp>
#include <fire_livwo/fusion/radar_point_channel.hpp>
#include <fire_livwo/fusion/wheel_channel.hpp>
#include <fire_livwo/vision/photometric_factor.hpp>

#include <memory>
#include <vector>

namespace fire_livwo {

/// Navigation state + wheel lever arm + wheel scale + inverse exposure (21 + 3 + 1 + 1 = 26 DoF).
using FullState = ExtendState<NavState, nav::p_I_W, nav::s_W, nav::inv_exposure>;

/// Where the full system's sensors sit (from the calibration).
struct FullRig {
  CameraRig camera;     ///< intrinsics, T_I_C and the LiDAR extrinsic T_I_L
  RadarMounting radar;  ///< T_I_R
  WheelMounting wheel;  ///< R_I_W, p_I_W, scale
};

/// The full system; see the file comment. Not thread-safe.
class FullOdometry : public Odometry<FullState, LidarChannel<FullState>,
                                     RadarPointChannel<FullState>, DopplerChannel<FullState>,
                                     WheelChannel<FullState>, CameraChannel<FullState>> {
 public:
  using Base =
      Odometry<FullState, LidarChannel<FullState>, RadarPointChannel<FullState>,
               DopplerChannel<FullState>, WheelChannel<FullState>, CameraChannel<FullState>>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value);
  ///                config.policy.mode selects adaptive (`full`) or a fixed mode
  /// @param camera  the camera channel's settings (validated, naming the key)
  /// @param rig     the sensors' mountings; rig.camera.T_I_L is the LiDAR channel's extrinsic
  FullOdometry(const LioConfig& config, const CameraChannelConfig& camera, const FullRig& rig);

  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const {
    return channel<LidarChannel<FullState>>().points_L();
  }
  /// The camera channel.
  const CameraChannel<FullState>& camera() const { return channel<CameraChannel<FullState>>(); }
  /// The Doppler channel.
  const DopplerChannel<FullState>& doppler() const { return channel<DopplerChannel<FullState>>(); }
  /// The radar point-to-plane channel.
  const RadarPointChannel<FullState>& radar_points() const {
    return channel<RadarPointChannel<FullState>>();
  }
  /// The wheel channel's counts over the run.
  const WheelChannelStats& wheel_stats() const {
    return channel<WheelChannel<FullState>>().stats();
  }

 private:
  FullOdometry(const LioConfig& config, const CameraChannelConfig& camera, const FullRig& rig,
               const std::shared_ptr<RadarFrameProcessor>& front_end);
};

extern template class Odometry<FullState, LidarChannel<FullState>, RadarPointChannel<FullState>,
                               DopplerChannel<FullState>, WheelChannel<FullState>,
                               CameraChannel<FullState>>;

}  // namespace fire_livwo
