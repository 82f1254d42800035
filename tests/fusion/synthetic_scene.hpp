#pragma once
// A static synthetic scene for the fusion tests: an axis-aligned room with box pillars, an
// analytic trajectory (static, then smooth acceleration into a turn) with exact IMU samples, and
// a LiDAR whose points are each taken at their own time (real motion distortion).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>

namespace fire_livwo {
namespace test {

/// Axis-aligned box [lo, hi].
struct Box {
  Eigen::Vector3d lo, hi;
};

/// The room (seen from inside) and pillars (seen from outside).
struct Scene {
  Box room{Eigen::Vector3d(-6.0, -4.0, -1.0), Eigen::Vector3d(8.0, 5.0, 2.5)};
  std::vector<Box> pillars{{Eigen::Vector3d(2.0, 1.5, -1.0), Eigen::Vector3d(2.6, 2.1, 2.5)},
                           {Eigen::Vector3d(-3.0, -2.8, -1.0), Eigen::Vector3d(-2.2, -2.2, 2.5)},
                           {Eigen::Vector3d(4.5, -3.0, -1.0), Eigen::Vector3d(5.5, -2.0, 0.3)},
                           {Eigen::Vector3d(-1.0, 3.0, 0.5), Eigen::Vector3d(0.5, 5.0, 1.2)}};

  /// Range along unit direction d from o (inside the room) to the first surface.
  double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {  // exit through the room walls
      if (d[a] > 1e-12) best = std::min(best, (room.hi[a] - o[a]) / d[a]);
      if (d[a] < -1e-12) best = std::min(best, (room.lo[a] - o[a]) / d[a]);
    }
    for (const Box& b : pillars) {  // slab test
      double t0 = 0.0, t1 = best;
      bool hit = true;
      for (int a = 0; a < 3 && hit; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          hit = o[a] >= b.lo[a] && o[a] <= b.hi[a];
          continue;
        }
        double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        hit = t0 <= t1;
      }
      if (hit && t0 > 0.0) best = std::min(best, t0);
    }
    return best;
  }
};

/// Analytic motion: still until t_start, then yaw rate and forward speed ramp up smoothly
/// (cubic smoothstep over ramp_s) to omega_max and v_max; position moves along G's x axis.
struct Motion {
  double t_start = 1.0;
  double ramp_s = 1.0;
  double omega_max = 0.6;  // rad/s
  double v_max = 1.0;      // m/s
  Eigen::Vector3d p0 = Eigen::Vector3d(-2.0, 0.5, 0.2);
  double yaw0 = 0.3;
  double g = 9.81;

  // Smoothstep s(t), its integral S(t) and derivative ds/dt.
  void profile(double t, double& s, double& S, double& ds) const {
    const double u = std::clamp((t - t_start) / ramp_s, 0.0, 1.0);
    s = 3 * u * u - 2 * u * u * u;
    ds = (t > t_start && t < t_start + ramp_s) ? (6 * u - 6 * u * u) / ramp_s : 0.0;
    S = ramp_s * (u * u * u - 0.5 * u * u * u * u) + std::max(0.0, t - t_start - ramp_s);
  }
  Pose pose(double t) const {
    double s, S, ds;
    profile(t, s, S, ds);
    Pose T;
    T.R = so3::Exp(Eigen::Vector3d(0, 0, yaw0 + omega_max * S));
    T.p = p0 + Eigen::Vector3d(v_max * S, 0, 0);
    return T;
  }
  ImuSample imu(double t) const {
    double s, S, ds;
    profile(t, s, S, ds);
    const Pose T = pose(t);
    ImuSample m;
    m.t = t;
    m.gyro = Eigen::Vector3d(0, 0, omega_max * s);  // body z = world z
    const Eigen::Vector3d a_G(v_max * ds, 0, 0);
    m.acc = T.R.transpose() * (a_G - Eigen::Vector3d(0, 0, -g));
    return m;
  }
};

/// A spinning-LiDAR-like scan starting at t0: n points over period_s, directions on a
/// golden-angle spiral over the sphere (elevation within ±60°), each taken at its own time.
/// With `stamp_offsets` false the scan is stamped at its end and every point claims offset 0
/// (the distortion is left in the data).
inline LidarScan synthetic_scan(const Scene& scene, const Motion& motion, const Pose& T_I_L,
                                double t0, int n, double period_s, bool stamp_offsets = true) {
  LidarScan scan;
  scan.t = stamp_offsets ? t0 : t0 + period_s;  // without offsets: claims all at the end
  for (int i = 0; i < n; ++i) {
    const double dt = period_s * (i + 1) / n;
    const double z = std::sin(-1.047 + 2.094 * (i + 0.5) / n);
    const double phi = 2.399963 * i;
    const double rxy = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d d_L(rxy * std::cos(phi), rxy * std::sin(phi), z);
    const Pose T_G_L = motion.pose(t0 + dt) * T_I_L;
    const Eigen::Vector3d d_G = T_G_L.R * d_L;
    const double r = scene.cast(T_G_L.p, d_G);
    if (!std::isfinite(r)) continue;
    LidarPoint p;
    p.p_L = (d_L * r).cast<float>();
    p.time_offset = stamp_offsets ? static_cast<float>(dt) : 0.0f;
    scan.points.push_back(p);
  }
  return scan;
}

}  // namespace test
}  // namespace fire_livwo
