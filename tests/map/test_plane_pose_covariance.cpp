// The scan-pose covariance is counted once per plane (Plane::pose_covariance), not once per point
// and divided by N: Monte Carlo over the pose error of the scan that built a plane, the distance
// of a fixed true point to the mapped plane has the variance the map predicts (NEES ≈ 1). The
// alternatives are checked to fail: dropping the pose term, or propagating it per point as
// independent noise (the map before this change) is overconfident by an order of magnitude.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/map/plane.hpp>
#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

struct Nees {
  double carried = 0.0;    // mean d²/σ² with the pose term carried once per plane
  double dropped = 0.0;    // ... with carry_pose_covariance = false
  double per_point = 0.0;  // ... with the pose term in every point's covariance (old map)
  int draws = 0;
};

Nees run(unsigned seed, int draws) {
  const LidarNoiseModel lidar;
  // A wall 6 m ahead of the sensor (body = sensor frame), 40 points within ±0.15 m of the centre
  // of root voxel (12, 0, 0), so a few cm of pose error never moves a point out of its voxel.
  const Eigen::Vector3d center(6.25, 0.25, 0.25);
  const Eigen::Vector3d normal = Eigen::Vector3d(1.0, 0.2, 0.1).normalized();
  const Eigen::Vector3d a = normal.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d b = normal.cross(a);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 40; ++i) truth.push_back(center + u(rng) * a + u(rng) * b);
  // The query: a true point on the wall, off-centre, no noise (cov 0): its distance to the mapped
  // plane is the plane's error alone.
  const Eigen::Vector3d x = center + 0.1 * a - 0.05 * b;

  ScanPose pose;  // estimated pose: identity; covariance of its error
  const double sr = 0.15 * M_PI / 180.0, sp = 0.01;
  pose.cov_pose.diagonal() << sr * sr, sr * sr, sr * sr, sp * sp, sp * sp, sp * sp;
  const Eigen::Matrix<double, 6, 6> Lp = pose.cov_pose.llt().matrixL();

  VoxelMapConfig carried_cfg, dropped_cfg;
  dropped_cfg.carry_pose_covariance = false;
  Nees out;
  for (int k = 0; k < draws; ++k) {
    // True pose = estimated ⊞ e: the sensor saw truth from the true pose, the map places the
    // points with the estimated one, so mapped = R_est R_trueᵀ (truth − p_true) + p_est.
    Eigen::Matrix<double, 6, 1> z;
    for (int i = 0; i < 6; ++i) z(i) = g(rng);
    const Eigen::Matrix<double, 6, 1> e = Lp * z;
    const Eigen::Matrix3d R_true = so3::Exp(Eigen::Vector3d(e.head<3>()));
    const Eigen::Vector3d p_true = e.tail<3>();
    std::vector<Eigen::Vector3d> scan;  // sensor frame, with sensor noise
    for (const auto& t : truth) {
      const Eigen::Vector3d p_S = R_true.transpose() * (t - p_true);
      const Eigen::Matrix3d L = lidar.covariance(p_S).llt().matrixL();
      scan.push_back(p_S + L * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    }
    VoxelMap carried(carried_cfg), dropped(dropped_cfg);  // fresh maps: one scan per plane
    carried.insert_scan(scan, lidar, pose);
    dropped.insert_scan(scan, lidar, pose);
    // The old map: pose term inside every point's covariance, no separate plane term.
    std::vector<MapPoint> old_points;
    for (const auto& p_S : scan) {
      MapPoint m = to_world(p_S, lidar.covariance(p_S), pose, PointSource::kLidar);
      m.cov_G += m.cov_pose_G;
      m.cov_pose_G.setZero();
      old_points.push_back(m);
    }
    const Plane old_plane = fit_plane(old_points.data(), old_points.size(), 1.0);
    PlaneMatch mc;
    const auto dp = dropped.export_planes();
    if (!old_plane.is_plane || dp.size() != 1u) {
      ADD_FAILURE() << "draw " << k << ": the wall is not one plane";
      continue;
    }
    if (!carried.find_plane(x, Eigen::Matrix3d::Zero(), mc)) continue;  // beyond the 3σ gate
    const double d = mc.normal.dot(x - mc.center);
    out.carried += d * d / mc.sigma_sq_m2;
    // The overconfident variants would not pass the gate: their σ² is computed directly.
    const Plane& pd = dp[0].plane;
    const double dd = pd.normal.dot(x - pd.center);
    out.dropped +=
        dd * dd /
        (point_to_plane_variance(pd.normal, pd.center, pd.covariance, x, Eigen::Matrix3d::Zero()) +
         pd.pose_variance_m2);
    const double d_old = old_plane.normal.dot(x - old_plane.center);
    out.per_point += d_old * d_old /
                     point_to_plane_variance(old_plane.normal, old_plane.center,
                                             old_plane.covariance, x, Eigen::Matrix3d::Zero());
    ++out.draws;
  }
  out.carried /= out.draws;
  out.dropped /= out.draws;
  out.per_point /= out.draws;
  return out;
}

TEST(PlanePoseCovariance, CarriedOnceIsConsistent) {
  const Nees n = run(5, 1000);
  std::printf(
      "mean NEES of the plane distance over %d draws: carried %.2f, dropped %.2f, "
      "per point / N %.2f\n",
      n.draws, n.carried, n.dropped, n.per_point);
  ASSERT_GT(n.draws, 900);
  EXPECT_GT(n.carried, 0.8);
  EXPECT_LT(n.carried, 1.25);
  // Measured 5.9 and 4.5: the sensor noise alone is far too confident, and so is the pose term
  // divided by N (1000 draws: a consistent σ gives 1 ± 0.05).
  EXPECT_GT(n.dropped, 3.0);
  EXPECT_GT(n.per_point, 3.0);
}

TEST(PlanePoseCovariance, PlaneCarriesTheMeanPoseTermAndFitsSensorNoiseOnly) {
  // One scan, exact points: the plane's pose_covariance is the mean of the points' J Σ_pose Jᵀ,
  // its Σ_{n,q} is the one of the sensor noise alone (same as a map with a zero pose covariance).
  const LidarNoiseModel lidar;
  std::vector<Eigen::Vector3d> scan;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.05, 0.45);
  for (int i = 0; i < 30; ++i) scan.emplace_back(4.0 + 0.001 * u(rng), u(rng), u(rng));
  ScanPose pose;
  pose.cov_pose.diagonal() << 1e-4, 2e-4, 3e-4, 1e-4, 1e-4, 4e-4;
  VoxelMap with_pose, without_pose;
  with_pose.insert_scan(scan, lidar, pose);
  without_pose.insert_scan(scan, lidar, ScanPose{});
  const auto pw = with_pose.export_planes();
  const auto p0 = without_pose.export_planes();
  ASSERT_EQ(pw.size(), 1u);
  ASSERT_EQ(p0.size(), 1u);
  EXPECT_TRUE(pw[0].plane.covariance.isApprox(p0[0].plane.covariance, 1e-9));
  EXPECT_TRUE(p0[0].plane.pose_covariance.isZero(0.0));
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (const auto& p_S : scan)
    mean += to_world(p_S, lidar.covariance(p_S), pose, PointSource::kLidar).cov_pose_G;
  mean /= static_cast<double>(scan.size());
  EXPECT_TRUE(pw[0].plane.pose_covariance.isApprox(mean, 1e-9));
  const Eigen::Vector3d& n = pw[0].plane.normal;
  EXPECT_NEAR(pw[0].plane.pose_variance_m2, n.dot(mean * n), 1e-12);
  EXPECT_GT(pw[0].plane.pose_variance_m2, 1e-4);  // ≈ the 1e-4 m² position variance along x
  // Whether the wall is planar no longer depends on the pose covariance: a pose 100× less certain
  // gives the same planes.
  ScanPose loose = pose;
  loose.cov_pose *= 100.0;
  VoxelMap with_loose;
  with_loose.insert_scan(scan, lidar, loose);
  ASSERT_EQ(with_loose.export_planes().size(), 1u);
  EXPECT_TRUE(with_loose.export_planes()[0].plane.normal.isApprox(pw[0].plane.normal, 1e-12));
}

TEST(PlanePoseCovariance, PlaneCarriesTheRigidErrorOfItsScan) {
  // A plane built from one scan moves with that scan's pose error e = (δθ, δp): the map is turned
  // by δφ = R δθ (a rotation of G) and its points by δq_i = −R[p_I,i]× δθ + δp. Monte Carlo over e
  // (the mapped points computed exactly, not linearised): the sample covariance of (δφ, mean δq_i)
  // matches the plane's pose_rotation_covariance, pose_rotation_position_covariance and
  // pose_covariance (whose mean over points equals the centroid's up to the spread term).
  const LidarNoiseModel lidar;
  ScanPose pose;
  pose.R_G_I = so3::Exp(Eigen::Vector3d(0.1, -0.2, 0.7));
  pose.p_G_I = Eigen::Vector3d(-3.0, -1.0, 0.5);
  // A patch inside one root voxel (centre (3.25, −0.75, 0.25)), 6 m from the sensor.
  const Eigen::Vector3d c(3.25, -0.75, 0.25);
  const Eigen::Vector3d a = Eigen::Vector3d(0.2, 1.0, 0.1).normalized();
  const Eigen::Vector3d b = a.cross(Eigen::Vector3d::UnitX()).normalized();
  std::vector<Eigen::Vector3d> scan;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (int i = 0; i < 30; ++i) {
    scan.push_back(pose.R_G_I.transpose() * (c + u(rng) * a + u(rng) * b - pose.p_G_I));
  }
  Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Random();  // correlated, SPD
  pose.cov_pose = 1e-6 * (B * B.transpose() + Eigen::Matrix<double, 6, 6>::Identity());
  VoxelMap map;
  map.insert_scan(scan, lidar, pose);
  const auto planes = map.export_planes();
  ASSERT_EQ(planes.size(), 1u);
  const Plane& pl = planes[0].plane;

  const Eigen::Matrix<double, 6, 6> L = pose.cov_pose.llt().matrixL();
  std::normal_distribution<double> g(0.0, 1.0);
  const int draws = 20000;
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < draws; ++k) {
    Eigen::Matrix<double, 6, 1> z;
    for (int i = 0; i < 6; ++i) z(i) = g(rng);
    const Eigen::Matrix<double, 6, 1> e = L * z;
    const Eigen::Matrix3d R_true = pose.R_G_I * so3::Exp(Eigen::Vector3d(e.head<3>()));
    Eigen::Matrix<double, 6, 1> x;
    x.head<3>() = so3::Log(Eigen::Matrix3d(R_true * pose.R_G_I.transpose()));
    x.tail<3>().setZero();
    for (const auto& p_I : scan) {
      x.tail<3>() += (R_true * p_I + pose.p_G_I + e.tail<3>()) - (pose.R_G_I * p_I + pose.p_G_I);
    }
    x.tail<3>() /= static_cast<double>(scan.size());
    S += x * x.transpose();
  }
  S /= draws;
  const double scale = S.diagonal().cwiseSqrt().maxCoeff();
  // 20 000 draws: sample covariances within ≈ 2 % of the largest σ² (tolerance 5 %).
  const double tol = 0.05 * scale * scale;
  EXPECT_LT((pl.pose_rotation_covariance - S.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), tol)
      << pl.pose_rotation_covariance << "\nvs\n"
      << S.topLeftCorner<3, 3>();
  EXPECT_LT((pl.pose_rotation_position_covariance - S.topRightCorner<3, 3>()).cwiseAbs().maxCoeff(),
            tol)
      << pl.pose_rotation_position_covariance << "\nvs\n"
      << S.topRightCorner<3, 3>();
  EXPECT_LT((pl.pose_covariance - S.bottomRightCorner<3, 3>()).cwiseAbs().maxCoeff(), tol)
      << pl.pose_covariance << "\nvs\n"
      << S.bottomRightCorner<3, 3>();
  // Exactly: Σ_φφ = R Σ_θθ Rᵀ.
  EXPECT_TRUE(pl.pose_rotation_covariance.isApprox(
      pose.R_G_I * pose.cov_pose.topLeftCorner<3, 3>() * pose.R_G_I.transpose(), 1e-9));
}

}  // namespace
}  // namespace fire_livwo
