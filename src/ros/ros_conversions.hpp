#pragma once
/// @file The ROS messages of the node (docs/ros.md) from a frame's outcome (app::FrameOutput):
/// odometry, pose, transform, point clouds; and the points they carry (the registered scan, the
/// voxel-downsampled map). No ROS master needed: plain functions, testable on their own.

#include <string>
#include <vector>

#include <Eigen/Core>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>

#include <fire_livwo/map/map_point.hpp>
#include <fire_livwo/sensors/calibration.hpp>

#include "frame_output.hpp"

namespace fire_livwo::ros_node {

/// A point of a published cloud: position in the odometry frame and intensity.
struct CloudPoint {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  float intensity = 0.0f;
};

/// The ROS time of a data stamp t [s]; `fallback` when t is not a valid ROS time (negative, not
/// finite, beyond 2106).
ros::Time ros_time_of(double t, const ros::Time& fallback);

/// nav_msgs/Odometry of a frame with a pose: pose of I in `odom_frame` with the covariance of
/// [position, attitude as a rotation of the odometry frame]; twist in `base_frame` (I) with the
/// velocity's and the gyro bias's covariance (row-major, x y z then rotations, as ROS orders).
nav_msgs::Odometry odometry_message(const app::FrameOutput& f, const ros::Time& stamp,
                                    const std::string& odom_frame, const std::string& base_frame);

/// The pose of a frame as a geometry_msgs/PoseStamped (for nav_msgs/Path).
geometry_msgs::PoseStamped pose_message(const app::FrameOutput& f, const ros::Time& stamp,
                                        const std::string& odom_frame);

/// The transform odom_frame → base_frame of a frame.
geometry_msgs::TransformStamped transform_message(const app::FrameOutput& f, const ros::Time& stamp,
                                                  const std::string& odom_frame,
                                                  const std::string& base_frame);

/// The frame's scan in the odometry frame: the LiDAR scan (each point moved to its own time with
/// the frame's velocity and angular rate, a constant-velocity de-skew), or, for a frame without
/// LiDAR points (the radar-inertial odometry), its radar scans. Empty without a pose.
std::vector<CloudPoint> registered_points(const app::FrameOutput& f, const Calibration& cal);

/// The map's points averaged per cube of `voxel_m` [m] (≤ 0: every point), in a stable order.
std::vector<CloudPoint> downsample(const std::vector<ExportedPoint>& points, double voxel_m);

/// A sensor_msgs/PointCloud2 (fields x, y, z, intensity: float32; one row; dense).
sensor_msgs::PointCloud2 cloud_message(const std::vector<CloudPoint>& points,
                                       const ros::Time& stamp, const std::string& frame_id);

}  // namespace fire_livwo::ros_node
