#pragma once
/// @file The LiDAR channel's preprocessing at the predicted state (paper §V-A, FAST-LIO2):
/// point filters (NaN, blind zone, range, intensity, smoke echoes), backward propagation of every
/// point into the LiDAR frame at the scan end with the IMU pose track, voxel-grid downsampling, and
/// the evenly spread update subset in the IMU frame with its sensor-only covariance (evaluated on
/// the raw measured point, where the range/bearing model holds).

#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/fusion/lidar_channel_config.hpp>
#include <fire_livwo/fusion/lidar_echo_filter.hpp>
#include <fire_livwo/map/voxel_downsample.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Point counts of one LiDAR frame.
struct LidarPointCounts {
  std::size_t points_in = 0;           ///< points in the scan
  std::size_t dropped_non_finite = 0;  ///< NaN/Inf position or time offset
  std::size_t dropped_range = 0;       ///< zero range / blind zone (< min_range_m) or > max_range_m
  std::size_t dropped_intensity = 0;   ///< intensity below min_intensity
  std::size_t dropped_echo = 0;        ///< smoke / dust echoes (LidarEchoFilter)
  bool echo_filter_skipped = false;    ///< the echo filter left the scan alone (not in track order)
  std::size_t valid = 0;               ///< points that passed the filters
  std::size_t downsampled = 0;         ///< after the voxel grid
  std::size_t update_points = 0;       ///< offered to the update (after max_update_points)
  int matched = 0;                     ///< plane matches at the last iteration
  std::size_t map_inserted = 0;        ///< points stored in the map
};
/// The name the LiDAR-only odometry used.
using LioPointCounts = LidarPointCounts;

/// Filters, undistorts and downsamples one scan; buffers are reused across frames.
class LidarPreprocessor {
 public:
  /// @param config  validated by the caller
  /// @param T_I_L   LiDAR extrinsic
  /// @throws std::invalid_argument when config.shared_echo_verdicts was made for another echo
  ///         filter configuration or noise model.
  LidarPreprocessor(const LidarChannelConfig& config, const Pose& T_I_L);

  /// Point filters only (before propagation; they decide whether the scan is usable).
  void filter(const LidarScan& scan, LidarPointCounts& counts);
  /// Backward propagation to t_end with `track`, downsampling and the update subset.
  void undistort_and_sample(const PoseTrack& track, double t_end, LidarPointCounts& counts);

  /// Valid points of the last filter() (raw, L at their own time) [m].
  const std::vector<Eigen::Vector3d>& valid_points_L() const { return raw_L_; }
  /// The downsampled, undistorted points in L at the scan end [m] (what the map receives).
  const std::vector<Eigen::Vector3d>& points_L() const { return points_ds_L_; }
  /// The update subset in I [m].
  const std::vector<Eigen::Vector3d>& update_points_I() const { return update_p_I_; }
  /// Their sensor-only covariance in I [m²].
  const std::vector<Eigen::Matrix3d>& update_covariances_I() const { return update_cov_I_; }

 private:
  // The echo filter's verdict on raw_L_ into echo_keep_ (from the shared cache when there is one).
  void filter_echoes(LidarPointCounts& counts);

  LidarChannelConfig config_;
  Pose T_I_L_;
  VoxelDownsampler downsampler_;
  LidarEchoFilter echo_filter_;
  std::vector<Eigen::Vector3d> raw_L_;         // valid points as measured
  std::vector<std::uint16_t> rings_;           // their laser index (echo filter)
  std::vector<std::uint8_t> echo_keep_;        // echo filter verdicts
  std::vector<Eigen::Vector3d> points_L_;      // valid points undistorted (L at scan end)
  std::vector<double> point_times_;            // their absolute times [s]
  std::vector<std::size_t> keep_;              // downsampling survivors
  std::vector<Eigen::Vector3d> points_ds_L_;   // downsampled (L at scan end)
  std::vector<Eigen::Vector3d> update_p_I_;    // update subset in I
  std::vector<Eigen::Matrix3d> update_cov_I_;  // their covariance in I
};

}  // namespace fire_livwo
