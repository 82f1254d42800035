#pragma once
/// @file Plain trajectory records shared by the evaluation, the file formats (io/) and the
/// pipelines: a stamped pose T_G_I and a surveyed control point.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace fire_livwo {

/// Pose of the IMU/body frame I in G at time t (a TUM trajectory line).
struct StampedPose {
  double t = 0.0;                                             ///< stamp [s]
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();            ///< position [m]
  Eigen::Quaterniond q_G_I = Eigen::Quaterniond::Identity();  ///< attitude (maps I into G)
};

/// A trajectory: poses in increasing time.
using StampedTrajectory = std::vector<StampedPose>;

/// A surveyed reference point the robot passed (paper Sec. VI: total-station control points).
struct ControlPointRef {
  int id = 0;                                     ///< index along the route
  double t = 0.0;                                 ///< time the robot's IMU passes it [s]
  Eigen::Vector3d p_G = Eigen::Vector3d::Zero();  ///< surveyed position of the IMU in G [m]
};

}  // namespace fire_livwo
