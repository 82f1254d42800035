#pragma once
/// @file LiDAR-inertial odometry on the iterated ESKF (paper §V-A/§V-D with the LiDAR only,
/// FAST-LIO2 / VoxelMap pipeline):
///   1. static IMU initialisation (gravity, gyro bias, accelerometer units), start pose given or
///      gravity-aligned at the origin;
///   2. forward propagation through the frame's IMU samples to the scan end (eq. (1));
///   3. backward propagation: every point moved to the LiDAR frame at the scan end;
///   4. voxel-grid downsampling;
///   5. iterated update (eq. (4)) with the point-to-plane model (eq. (5)) re-associated with the
///      VoxelMap at every iteration — other modalities' measurement models join the same update;
///   6. map update with the posterior pose and covariance, sliding local map.
/// The first frame after initialisation builds the map.
///
/// Bad input never corrupts the state: NaN / zero-range points are dropped and counted, an empty
/// or too-sparse scan gives a no-update frame (state only predicted), a scan ending before the
/// filter time or not covered by the IMU is refused untouched, IMU samples that go backwards are
/// refused by the propagator and counted, IMU gaps are reported.

#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/fusion/lidar_plane_model.hpp>
#include <fire_livwo/fusion/lio_config.hpp>
#include <fire_livwo/fusion/lio_frame.hpp>
#include <fire_livwo/fusion/lio_result.hpp>
#include <fire_livwo/map/voxel_downsample.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace fire_livwo {

/// The LiDAR-inertial odometry; see the file comment. Not thread-safe.
class LioOdometry {
 public:
  using Filter = IteratedEskf<NavState>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param T_I_L   LiDAR extrinsic (maps LiDAR-frame points into I)
  LioOdometry(const LioConfig& config, const Pose& T_I_L);

  /// Sets the start pose T_G_I used at initialisation (the paper's known start pose): position
  /// and yaw are taken from it, roll and pitch from gravity. Without it the start is the origin
  /// with zero yaw. Throws std::invalid_argument when the pose is not finite.
  void set_initial_pose(const Pose& T_G_I);

  /// Processes one frame with the LiDAR only.
  LioFrameResult process(const LioFrame& frame) { return process_with(frame); }

  /// Processes one frame; `extra` measurement models (radar, Doppler, wheel, photometric: any
  /// type with `accumulate(const NavState&, int, InformationAccumulator<NavState>&)`) join the
  /// LiDAR model in the same iterated update.
  template <class... Extra>
  LioFrameResult process_with(const LioFrame& frame, Extra&&... extra) {
    LioFrameResult result;
    const double t0 = cpu_ms();
    if (begin_frame(frame, result)) {
      const double tu = cpu_ms();
      const UpdateResult<NavState::kDof> u =
          filter_->update(config_.ieskf, lidar_model_, std::forward<Extra>(extra)...);
      result.timing.update_ms = cpu_ms() - tu;
      end_frame(u, result);
    }
    result.timing.total_ms = cpu_ms() - t0;
    return result;
  }

  /// True once the IMU initialisation is done.
  bool initialised() const { return filter_ != nullptr; }
  /// The filter (valid when initialised()).
  const Filter& filter() const { return *filter_; }
  /// Filter time [s] (valid when initialised()).
  double time() const { return propagator_.time(); }
  /// The map.
  const VoxelMap& map() const { return map_; }
  /// The configuration in use.
  const LioConfig& config() const { return config_; }
  /// The IMU initialisation (valid when initialised()).
  const ImuInitialization& initialization() const { return initializer_.result(); }
  /// Frames processed.
  std::size_t frames() const { return frames_; }
  /// The downsampled, undistorted points of the last frame in the LiDAR frame at its end [m].
  const std::vector<Eigen::Vector3d>& last_points_L() const { return points_ds_L_; }

 private:
  bool begin_frame(const LioFrame& frame, LioFrameResult& result);
  void end_frame(const UpdateResult<NavState::kDof>& u, LioFrameResult& result);
  void feed_imu(const LioFrame& frame, LioFrameResult& result);
  void initialise_filter();
  void insert_into_map(LioFrameResult& result);
  void fill_state(LioFrameResult& result) const;
  /// CPU time of the calling thread [ms] (steady clock where the platform has no thread clock):
  /// what one core spends on the frame, whatever else the machine runs.
  static double cpu_ms();

  LioConfig config_;
  Pose T_I_L_;
  std::optional<Pose> initial_pose_;
  ImuInitializer initializer_;
  ImuPropagator propagator_;
  std::unique_ptr<Filter> filter_;
  VoxelMap map_;
  VoxelDownsampler downsampler_;
  LidarPlaneModel<NavState> lidar_model_;
  PoseTrack track_;
  bool map_built_ = false;
  std::size_t frames_ = 0;
  double acc_scale_ = 1.0;

  // Per-frame buffers, reused.
  std::vector<Eigen::Vector3d> points_L_;      // valid points, then undistorted (L at scan end)
  std::vector<double> point_times_;            // their absolute times [s]
  std::vector<std::size_t> keep_;              // downsampling survivors
  std::vector<Eigen::Vector3d> points_ds_L_;   // downsampled (L at scan end)
  std::vector<Eigen::Vector3d> update_p_I_;    // update subset in I
  std::vector<Eigen::Matrix3d> update_cov_I_;  // their covariance in I
};

}  // namespace fire_livwo
