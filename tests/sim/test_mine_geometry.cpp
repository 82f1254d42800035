// The mine's geometric degeneracy as the LiDAR sees it under perfect localisation (issue 8
// item 2): simulated scans of the `mine` route are mapped with their true poses into a VoxelMap
// (the LIO's map rules: 0.2 m downsampling, ranges 0.3–100 m, sliding 50 m local map), later
// scans are associated with it and the matched rows build the geometric Hessian H_G, scored by
// the LIO's detector (thresholds s_p = s_r = 130). This separates the geometry from whatever an
// estimator does with it.
//
// FIRE_LIVWO_PRINT_MINE_GEOMETRY=1 sweeps the whole route (every 5 m) and prints the table of
// docs/simulator.md; the test itself checks a few stations per tunnel.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/detect/geometric_hessian.hpp>
#include <fire_livwo/map/voxel_downsample.hpp>
#include <fire_livwo/map/voxel_map.hpp>
#include <fire_livwo/sim/lidar_model.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

struct Station {
  double s = 0.0;           // path position [m]
  double s_p = 0.0;         // translation-block ratio λmax/λmin
  double s_r = 0.0;         // rotation-block ratio
  double axial_info = 0.0;  // tᵀ H_pp t over the matched rows [1/m²], t the tunnel axis
  bool degenerate = false;  // D_G
  int matched = 0;
};

/// The mine route with one LiDAR and a map fed with true poses.
class GeometryOracle {
 public:
  explicit GeometryOracle(const std::string& scenario)
      : sc_(resolve_scenario(scenario)),
        traj_(sc_),
        world_(sc_),
        line_(sc_),
        lidar_(sc_, world_, smoke_, line_) {
    T_I_L_ = sc_.calibration.T_I_L;
  }

  /// The time at which the body passes path position s.
  double time_at(double s) const {
    double lo = 0.0, hi = traj_.duration();
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (traj_.at(mid).s < s ? lo : hi) = mid;
    }
    return hi;
  }

  /// eq. (21) on the LiDAR's ideal information (LidarScanStats::ideal_information) of `evals`
  /// scans at s: the truth conditions.csv carries (ConditionSample::ideal_s_p / ideal_s_r).
  Station ideal_station(double s, int evals = 3) {
    Station out;
    out.s = s;
    const Eigen::Vector3d axis = line_.at(s).tangent();
    PoseHessian H = PoseHessian::Zero();
    for (int k = 0; k < evals; ++k) {
      LidarScanStats st;
      lidar_.scan(
          time_at(s) + 0.1 * k, [this](double tt) { return traj_.at(tt); }, &st);
      H += st.ideal_information;
      out.matched += st.wall_returns;
    }
    const GeometricDegeneracyResult r = GeometricDegeneracyDetector().evaluate(H);
    out.s_p = r.s_p();
    out.s_r = r.s_r();
    out.degenerate = r.degenerate;
    out.axial_info = axis.dot(H.bottomRightCorner<3, 3>() * axis) / evals;
    return out;
  }

  /// Maps `history_m` of travel before s at `insert_hz`, then scores `evals` scans at s.
  Station station(double s, double history_m = 10.0, double insert_hz = 5.0, int evals = 3) {
    VoxelMap map;
    const double t_end = time_at(s);
    const double t_begin = std::max(2.0, time_at(std::max(0.0, s - history_m)));
    for (double t = t_begin; t < t_end; t += 1.0 / insert_hz) {
      std::vector<Eigen::Vector3d> pts;
      ScanPose pose;
      scan_at(t, pts, pose);
      map.update_local_map(pose.p_G_I);
      map.insert_scan(pts, noise_, pose);
    }
    Station out;
    out.s = s;
    const Eigen::Vector3d axis = line_.at(s).tangent();
    GeometricHessianAccumulator acc;
    for (int k = 0; k < evals; ++k) {
      std::vector<Eigen::Vector3d> pts;
      ScanPose pose;
      scan_at(t_end + 0.1 * k, pts, pose);
      const std::size_t step = std::max<std::size_t>(1, pts.size() / 1800);
      for (std::size_t i = 0; i < pts.size(); i += step) {
        const MapPoint m = to_world(pts[i], noise_.covariance(pts[i]), pose, PointSource::kLidar);
        PlaneMatch match;
        if (!map.find_plane(m, match)) continue;
        ++out.matched;
        acc.add_point(m.p_G, match.normal, std::sqrt(match.sigma_sq_m2), pose.R_G_I, pose.p_G_I);
      }
    }
    const GeometricDegeneracyResult r = GeometricDegeneracyDetector().evaluate(acc.hessian());
    out.s_p = r.s_p();
    out.s_r = r.s_r();
    out.degenerate = r.degenerate;
    out.axial_info = axis.dot(acc.hessian().bottomRightCorner<3, 3>() * axis) / evals;
    return out;
  }

 private:
  /// One scan at t, its points undistorted with the true poses into L at the scan end and
  /// downsampled at 0.2 m; `pose` the body pose at the scan end with the LiDAR extrinsic.
  void scan_at(double t, std::vector<Eigen::Vector3d>& pts_L, ScanPose& pose) {
    const LidarScan scan = lidar_.scan(t, [this](double tt) { return traj_.at(tt); });
    const double t_end = t + 1.0 / sc_.lidar.rate_hz;
    const TrajectoryState xe = traj_.at(t_end);
    pose.R_G_I = xe.R_G_I;
    pose.p_G_I = xe.p_G_I;
    pose.R_I_S = T_I_L_.linear();
    pose.p_I_S = T_I_L_.translation();
    const Eigen::Isometry3d T_G_Le = pose_of(xe) * T_I_L_;
    std::vector<Eigen::Vector3d> raw;
    for (const LidarPoint& p : scan.points) {
      const Eigen::Vector3d q = p.p_L.cast<double>();
      const double r = q.norm();
      if (r < 0.3 || r > 100.0) continue;
      const TrajectoryState xi = traj_.at(scan.t + p.time_offset);
      raw.push_back(T_G_Le.inverse() * (pose_of(xi) * T_I_L_ * q));
    }
    std::vector<std::size_t> keep;
    down_.apply(raw, keep);
    pts_L.clear();
    for (std::size_t i : keep) pts_L.push_back(raw[i]);
  }
  static Eigen::Isometry3d pose_of(const TrajectoryState& x) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = x.R_G_I;
    T.translation() = x.p_G_I;
    return T;
  }

  Scenario sc_;
  Trajectory traj_;
  World world_;
  SmokeField smoke_;  // smoke-free: geometry only
  CentreLine line_;
  LidarSimulator lidar_;
  Eigen::Isometry3d T_I_L_;
  LidarNoiseModel noise_;
  VoxelDownsampler down_{0.2};
};

TEST(MineGeometry, Tunnel1IsRichAndTunnel3DegenerateAlongItsAxis) {
  GeometryOracle oracle("mine");
  const bool sweep = std::getenv("FIRE_LIVWO_PRINT_MINE_GEOMETRY") != nullptr;
  std::vector<double> stations = {30.0, 55.0, 80.0, 150.0, 190.0, 230.0, 260.0, 276.0};
  if (sweep) {
    stations.clear();
    for (double s = 15.0; s < 280.0; s += 5.0) stations.push_back(s);
  }
  std::printf("     s   matched     s_p      s_r   axial info  D_G\n");
  for (double s : stations) {
    const Station st = oracle.station(s);
    std::printf("%6.1f %8d %8.1f %8.1f %10.1f   %d\n", st.s, st.matched, st.s_p, st.s_r,
                st.axial_info, st.degenerate ? 1 : 0);
    if (sweep) continue;
    ASSERT_GT(st.matched, 1000) << "s " << s;
    if (s < 95.0) {
      EXPECT_FALSE(st.degenerate) << "Tunnel1 s = " << s << ": s_p " << st.s_p;
    } else {
      EXPECT_TRUE(st.degenerate) << "Tunnel3 s = " << s << ": s_p " << st.s_p;
    }
  }
}

TEST(MineGeometry, TheIdealInformationIsRichInTunnels1And2AndDegenerateAlongTunnel3) {
  // The simulator's truth for D_G (conditions.csv ideal_s_p / ideal_s_r, docs/simulator.md),
  // weighted as the odometry weighs its rows (sensor variance + the residual floor). Tunnel1
  // and sparse Tunnel2 stay below the detector's threshold (the sweep: s_p 9–41 in Tunnel1,
  // 49–93 in Tunnel2, one spot of 134 at their junction, s = 90 m); Tunnel3 is far above it up
  // to its end wall.
  GeometryOracle oracle("mine");
  const bool sweep = std::getenv("FIRE_LIVWO_PRINT_MINE_GEOMETRY") != nullptr;
  const double threshold = GeometricDegeneracyConfig{}.s_p_threshold;
  std::vector<double> stations = {20.0, 30.0, 45.0, 60.0, 100.0, 105.0, 150.0, 190.0, 230.0};
  if (sweep) {
    stations.clear();
    for (double s = 5.0; s < 280.0; s += 5.0) stations.push_back(s);
  }
  std::printf("     s   returns    ideal s_p  ideal s_r   axial info  D_G\n");
  for (double s : stations) {
    const Station st = oracle.ideal_station(s, sweep ? 10 : 3);
    std::printf("%6.1f %8d %12.1f %10.1f %12.1f   %d\n", st.s, st.matched, st.s_p, st.s_r,
                st.axial_info, st.degenerate ? 1 : 0);
    if (sweep) continue;
    ASSERT_GT(st.matched, 20000) << "s " << s;
    EXPECT_LT(st.s_r, threshold) << "s = " << s;  // the rotation is held everywhere
    if (s < 112.0) {
      EXPECT_LT(st.s_p, 0.8 * threshold) << "Tunnel1/2 s = " << s;
    } else {
      EXPECT_GT(st.s_p, 3.0 * threshold) << "Tunnel3 s = " << s;
    }
  }
}

}  // namespace
}  // namespace fire_livwo
