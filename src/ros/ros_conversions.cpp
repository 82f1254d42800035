// The node's messages (see ros_conversions.hpp).
#include "ros_conversions.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <tuple>

#include <Eigen/Geometry>

#include <fire_livwo/core/so3.hpp>

namespace fire_livwo::ros_node {
namespace {

void set_pose(const app::FrameOutput& f, geometry_msgs::Pose& pose) {
  pose.position.x = f.p_G_I.x();
  pose.position.y = f.p_G_I.y();
  pose.position.z = f.p_G_I.z();
  pose.orientation.w = f.q_G_I.w();
  pose.orientation.x = f.q_G_I.x();
  pose.orientation.y = f.q_G_I.y();
  pose.orientation.z = f.q_G_I.z();
}

template <class Array>
void set_covariance(const Eigen::Matrix<double, 6, 6>& P, Array& out) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out[static_cast<std::size_t>(6 * r + c)] = P(r, c);
  }
}

}  // namespace

ros::Time ros_time_of(double t, const ros::Time& fallback) {
  if (!std::isfinite(t) || t < 0.0 || t >= 4294967295.0) return fallback;
  return ros::Time(t);
}

nav_msgs::Odometry odometry_message(const app::FrameOutput& f, const ros::Time& stamp,
                                    const std::string& odom_frame, const std::string& base_frame) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp;
  m.header.frame_id = odom_frame;
  m.child_frame_id = base_frame;
  set_pose(f, m.pose.pose);
  set_covariance(f.pose_covariance, m.pose.covariance);
  const Eigen::Vector3d v_I = f.q_G_I.conjugate() * f.v_G;
  m.twist.twist.linear.x = v_I.x();
  m.twist.twist.linear.y = v_I.y();
  m.twist.twist.linear.z = v_I.z();
  m.twist.twist.angular.x = f.omega_I.x();
  m.twist.twist.angular.y = f.omega_I.y();
  m.twist.twist.angular.z = f.omega_I.z();
  set_covariance(f.twist_covariance, m.twist.covariance);
  return m;
}

geometry_msgs::PoseStamped pose_message(const app::FrameOutput& f, const ros::Time& stamp,
                                        const std::string& odom_frame) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = odom_frame;
  set_pose(f, m.pose);
  return m;
}

geometry_msgs::TransformStamped transform_message(const app::FrameOutput& f, const ros::Time& stamp,
                                                  const std::string& odom_frame,
                                                  const std::string& base_frame) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = odom_frame;
  m.child_frame_id = base_frame;
  m.transform.translation.x = f.p_G_I.x();
  m.transform.translation.y = f.p_G_I.y();
  m.transform.translation.z = f.p_G_I.z();
  m.transform.rotation.w = f.q_G_I.w();
  m.transform.rotation.x = f.q_G_I.x();
  m.transform.rotation.y = f.q_G_I.y();
  m.transform.rotation.z = f.q_G_I.z();
  return m;
}

std::vector<CloudPoint> registered_points(const app::FrameOutput& f, const Calibration& cal) {
  std::vector<CloudPoint> out;
  if (!f.has_pose || f.frame == nullptr) return out;
  const Frame& frame = *f.frame;
  const Eigen::Matrix3d R = f.q_G_I.toRotationMatrix();
  if (!frame.scan.points.empty()) {
    const Eigen::Matrix3d R_I_L = cal.T_I_L.linear();
    const Eigen::Vector3d p_I_L = cal.T_I_L.translation();
    out.reserve(frame.scan.points.size());
    for (const LidarPoint& q : frame.scan.points) {
      // The pose at the point's time, from the frame end at constant velocity and rate.
      const double dt = frame.scan.t + static_cast<double>(q.time_offset) - f.t;
      const Eigen::Vector3d omega_dt = f.omega_I * dt;
      const Eigen::Matrix3d R_i = R * so3::Exp(omega_dt);
      const Eigen::Vector3d p_i = f.p_G_I + f.v_G * dt;
      const Eigen::Vector3d p_G = R_i * (R_I_L * q.p_L.cast<double>() + p_I_L) + p_i;
      if (!p_G.allFinite()) continue;
      out.push_back(CloudPoint{p_G.cast<float>(), q.intensity});
    }
    return out;
  }
  const Eigen::Matrix3d R_I_R = cal.T_I_R.linear();
  const Eigen::Vector3d p_I_R = cal.T_I_R.translation();
  for (const RadarScan& scan : frame.radar) {
    const double dt = scan.t - f.t;
    const Eigen::Vector3d omega_dt = f.omega_I * dt;
    const Eigen::Matrix3d R_i = R * so3::Exp(omega_dt);
    const Eigen::Vector3d p_i = f.p_G_I + f.v_G * dt;
    for (const RadarPoint& q : scan.points) {
      const Eigen::Vector3d p_G = R_i * (R_I_R * q.p_R.cast<double>() + p_I_R) + p_i;
      if (!p_G.allFinite()) continue;
      out.push_back(CloudPoint{p_G.cast<float>(), q.power});
    }
  }
  return out;
}

std::vector<CloudPoint> downsample(const std::vector<ExportedPoint>& points, double voxel_m) {
  std::vector<CloudPoint> out;
  if (!(voxel_m > 0.0)) {
    out.reserve(points.size());
    for (const ExportedPoint& q : points) {
      if (q.p_G.allFinite()) out.push_back(CloudPoint{q.p_G.cast<float>(), 0.0f});
    }
    return out;
  }
  struct Cell {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::map<std::tuple<long long, long long, long long>, Cell> cells;
  for (const ExportedPoint& q : points) {
    if (!q.p_G.allFinite()) continue;
    const Eigen::Vector3d k = (q.p_G / voxel_m).array().floor().matrix();
    if (!k.allFinite() || k.cwiseAbs().maxCoeff() > 1e15) continue;
    Cell& c = cells[{static_cast<long long>(k.x()), static_cast<long long>(k.y()),
                     static_cast<long long>(k.z())}];
    c.sum += q.p_G;
    ++c.n;
  }
  out.reserve(cells.size());
  for (const auto& [key, c] : cells) {
    out.push_back(
        CloudPoint{(c.sum / static_cast<double>(c.n)).cast<float>(), static_cast<float>(c.n)});
  }
  return out;
}

sensor_msgs::PointCloud2 cloud_message(const std::vector<CloudPoint>& points,
                                       const ros::Time& stamp, const std::string& frame_id) {
  sensor_msgs::PointCloud2 m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(points.size());
  const char* names[] = {"x", "y", "z", "intensity"};
  for (std::uint32_t i = 0; i < 4; ++i) {
    sensor_msgs::PointField fl;
    fl.name = names[i];
    fl.offset = 4 * i;
    fl.datatype = sensor_msgs::PointField::FLOAT32;
    fl.count = 1;
    m.fields.push_back(fl);
  }
  m.is_bigendian = false;
  m.point_step = 16;
  m.row_step = m.point_step * m.width;
  m.is_dense = true;
  m.data.resize(static_cast<std::size_t>(m.row_step));
  std::uint8_t* d = m.data.data();
  for (const CloudPoint& q : points) {
    const float v[4] = {q.p.x(), q.p.y(), q.p.z(), q.intensity};
    std::memcpy(d, v, sizeof(v));
    d += sizeof(v);
  }
  return m;
}

}  // namespace fire_livwo::ros_node
