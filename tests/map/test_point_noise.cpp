// Point covariance models and their propagation into G, against Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <fire_livwo/map/point_noise.hpp>

namespace fire_livwo {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Matrix3d sample_cov(const std::vector<Eigen::Vector3d>& s) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& x : s) m += x;
  m /= static_cast<double>(s.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& x : s) c += (x - m) * (x - m).transpose();
  return c / static_cast<double>(s.size() - 1);
}

// Relative error in the metric of the model: max |eig(P^-1/2 S P^-1/2) - 1|.
double whitened_error(const Eigen::Matrix3d& model, const Eigen::Matrix3d& sample) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(model);
  const Eigen::Matrix3d w = es.operatorInverseSqrt();
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(w * sample * w).eigenvalues();
  return (ev.array() - 1.0).abs().maxCoeff();
}

TEST(PointNoise, RadarCovarianceMatchesSphericalMonteCarlo) {
  RadarNoiseModel radar;
  radar.range_sigma_m = 0.05;
  radar.azimuth_sigma_deg = 0.5;
  radar.elevation_sigma_deg = 1.0;
  const double r = 8.0, az = 0.6, el = -0.3;
  const Eigen::Vector3d p(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                          r * std::sin(el));
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> s;
  for (int i = 0; i < 20000; ++i) {
    const double rr = r + radar.range_sigma_m * g(rng);
    const double a = az + radar.azimuth_sigma_deg * kDeg * g(rng);
    const double e = el + radar.elevation_sigma_deg * kDeg * g(rng);
    s.emplace_back(rr * std::cos(e) * std::cos(a), rr * std::cos(e) * std::sin(a),
                   rr * std::sin(e));
  }
  EXPECT_LT(whitened_error(radar.covariance(p), sample_cov(s)), 0.06);
}

TEST(PointNoise, LidarCovarianceIsRangeAlongBeamBearingAcross) {
  LidarNoiseModel lidar;                     // 0.02 m, 0.05 deg
  const Eigen::Vector3d p(3.0, -4.0, 12.0);  // r = 13
  const Eigen::Matrix3d C = lidar.covariance(p);
  const Eigen::Vector3d u = p.normalized();
  EXPECT_NEAR(u.dot(C * u), 0.02 * 0.02, 1e-12);
  const Eigen::Vector3d t = u.cross(Eigen::Vector3d::UnitX()).normalized();
  EXPECT_NEAR(t.dot(C * t), std::pow(13.0 * 0.05 * kDeg, 2), 1e-12);
  EXPECT_NEAR((C * u - u * (0.02 * 0.02)).norm(), 0.0, 1e-12);
  // Radar defaults are much larger than LiDAR ones across the beam at the same range.
  RadarNoiseModel radar;
  const Eigen::Matrix3d Cr = radar.covariance(p);
  EXPECT_GT(t.dot(Cr * t), 100.0 * t.dot(C * t));
}

TEST(PointNoise, PosePropagationMatchesMonteCarlo) {
  ScanPose pose;
  pose.R_G_I = so3::Exp(Eigen::Vector3d(0.3, -0.2, 1.1));
  pose.p_G_I = Eigen::Vector3d(-20.0, 5.0, 1.0);
  pose.R_I_S = so3::Exp(Eigen::Vector3d(0.0, 0.1, -0.05));
  pose.p_I_S = Eigen::Vector3d(0.2, 0.0, 0.3);
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Random() * 0.01;
  pose.cov_pose = A * A.transpose() + Eigen::Matrix<double, 6, 6>::Identity() * 1e-5;
  const Eigen::Vector3d p_S(6.0, 2.0, -1.0);
  const Eigen::Matrix3d cov_S = Eigen::Vector3d(4e-4, 1e-4, 9e-4).asDiagonal();
  const MapPoint m = to_world(p_S, cov_S, pose, PointSource::kRadar);
  EXPECT_EQ(m.source, PointSource::kRadar);
  EXPECT_TRUE(m.p_G.isApprox(pose.R_G_I * (pose.R_I_S * p_S + pose.p_I_S) + pose.p_G_I));

  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Matrix<double, 6, 6> Lp = pose.cov_pose.llt().matrixL();
  const Eigen::Matrix3d Ls = cov_S.llt().matrixL();
  std::vector<Eigen::Vector3d> s;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Matrix<double, 6, 1> z6;
    for (int k = 0; k < 6; ++k) z6(k) = g(rng);
    const Eigen::Matrix<double, 6, 1> e = Lp * z6;
    const Eigen::Vector3d z3(g(rng), g(rng), g(rng));
    const Eigen::Vector3d ps = p_S + Ls * z3;
    const Eigen::Matrix3d R = pose.R_G_I * so3::Exp(Eigen::Vector3d(e.head<3>()));  // R ⊞ δθ
    s.push_back(R * (pose.R_I_S * ps + pose.p_I_S) + pose.p_G_I + e.tail<3>());
  }
  EXPECT_LT(whitened_error(m.total_covariance(), sample_cov(s)), 0.06);
  // The two parts are kept apart: cov_G is the sensor noise alone, cov_pose_G the pose term.
  const Eigen::Matrix3d R_G_S = pose.R_G_I * pose.R_I_S;
  EXPECT_TRUE(m.cov_G.isApprox(R_G_S * cov_S * R_G_S.transpose(), 1e-12));
  EXPECT_GT(m.cov_pose_G.trace(), 0.0);
  // Ignoring the pose term would be far off (the test can fail).
  EXPECT_GT(whitened_error(m.cov_G, sample_cov(s)), 0.5);
}

}  // namespace
}  // namespace fire_livwo
