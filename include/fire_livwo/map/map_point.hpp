#pragma once
/// @file A world-frame point with its covariance and the sensor it came from.

#include <Eigen/Core>
#include <cstdint>

namespace fire_livwo {

/// Which sensor produced a map point (paper §V-A-1: LiDAR and radar points feed one VoxelMap).
enum class PointSource : std::uint8_t {
  kLidar = 0,  ///< LiDAR return
  kRadar = 1,  ///< 4D mmWave radar detection
};

/// A point in the world frame G with its 3×3 position covariance (m²) and its source. The
/// covariance comes in two parts: the sensor noise of this point alone (independent between
/// points; what plane fits and planarity tests use) and the scan-pose term J Σ_pose Jᵀ that every
/// point of the same scan shares (carried once per plane, not averaged over points).
struct MapPoint {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< position in G (m)
  /// Sensor-noise covariance in G (m²): R_G_S Σ_S R_G_Sᵀ.
  Eigen::Matrix3d cov_G = Eigen::Matrix3d::Zero();
  /// Scan-pose part of the covariance in G (m²): J Σ_pose Jᵀ, J = [−R_G_I[p_I]×, I] (zero when
  /// the pose is exact or unknown).
  Eigen::Matrix3d cov_pose_G = Eigen::Matrix3d::Zero();
  /// Rotation part of the scan-pose error, Σ_φφ = R_G_I Σ_θθ R_G_Iᵀ (rad²), with δφ = R_G_I δθ
  /// the scan's attitude error as a rotation of the world: what a map built from this scan is
  /// tilted or turned by (zero when the pose is exact or unknown).
  Eigen::Matrix3d cov_rot_G = Eigen::Matrix3d::Zero();
  /// Cross term Cov(δφ, δp_G) of that attitude error with this point's pose-induced position error
  /// (rad·m): with cov_rot_G and cov_pose_G the 6×6 covariance of the map's rigid error here.
  Eigen::Matrix3d cov_rot_pos_G = Eigen::Matrix3d::Zero();
  PointSource source = PointSource::kLidar;  ///< sensor that measured it

  /// Total covariance (m²): sensor noise plus pose term, e.g. for a query gate.
  Eigen::Matrix3d total_covariance() const { return cov_G + cov_pose_G; }
};

/// A map point as exported by VoxelMap::export_points (no covariance, plain Eigen types).
struct ExportedPoint {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< position in G (m)
  PointSource source = PointSource::kLidar;       ///< sensor that measured it
};

}  // namespace fire_livwo
