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

/// A point in the world frame G with its 3×3 position covariance (m²) and its source.
struct MapPoint {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();    ///< position in G (m)
  Eigen::Matrix3d cov_G = Eigen::Matrix3d::Zero();  ///< position covariance in G (m²)
  PointSource source = PointSource::kLidar;         ///< sensor that measured it
};

/// A map point as exported by VoxelMap::export_points (no covariance, plain Eigen types).
struct ExportedPoint {
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< position in G (m)
  PointSource source = PointSource::kLidar;       ///< sensor that measured it
};

}  // namespace fire_livwo
