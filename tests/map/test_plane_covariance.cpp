// The propagated plane covariance Σ_{n,q} against the sample covariance of refits over many noise
// draws (VoxelMap's eigenvector-derivative propagation, plane.hpp).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include <fire_livwo/map/plane.hpp>
#include <fire_livwo/map/plane_match.hpp>
#include <fire_livwo/map/point_noise.hpp>

namespace fire_livwo {
namespace {

struct Scenario {
  std::vector<MapPoint> truth;  // noise-free points with their covariance
  Eigen::Vector3d normal;
  Eigen::Matrix<double, 2, 3> tangent;  // rows: orthonormal basis of the plane
};

// Points on a tilted plane seen by a sensor at `sensor_G`, covariances from `noise`.
template <typename Noise>
Scenario make_scenario(const Noise& noise, double half_extent_m, int n_points,
                       const Eigen::Vector3d& sensor_G, unsigned seed) {
  Scenario s;
  const Eigen::Matrix3d R = so3::Exp(Eigen::Vector3d(0.4, -0.3, 0.8));
  s.normal = R.col(2);
  s.tangent.row(0) = R.col(0).transpose();
  s.tangent.row(1) = R.col(1).transpose();
  const Eigen::Vector3d c(1.3, -0.7, 2.1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-half_extent_m, half_extent_m);
  ScanPose pose;
  pose.p_G_I = sensor_G;
  for (int i = 0; i < n_points; ++i) {
    const Eigen::Vector3d p = c + u(rng) * R.col(0) + 0.7 * u(rng) * R.col(1);
    const Eigen::Vector3d p_S = p - sensor_G;
    s.truth.push_back(to_world(p_S, noise.covariance(p_S), pose, Noise::kSource));
  }
  return s;
}

struct MonteCarlo {
  Eigen::Matrix<double, 5, 5> model;   // T Σ Tᵀ in (tangent normal error, centre) coordinates
  Eigen::Matrix<double, 5, 5> sample;  // sample covariance of the same coordinates over refits
  double normal_along_n_model;         // n0ᵀ Σ_nn n0 (should be ~0: the normal error is tangent)
  double dist_var_model;               // J Σ Jᵀ for a fixed off-centre point
  double dist_var_sample;              // sample variance of d = n·(x − q) for that point
};

MonteCarlo run(const Scenario& s, int draws, unsigned seed) {
  MonteCarlo mc;
  const Plane nominal = fit_plane(s.truth.data(), s.truth.size(), 1.0);
  EXPECT_TRUE(nominal.is_plane);
  Eigen::Matrix<double, 5, 6> T = Eigen::Matrix<double, 5, 6>::Zero();
  T.topLeftCorner<2, 3>() = s.tangent;
  T.bottomRightCorner<3, 3>().setIdentity();
  mc.model = T * nominal.covariance * T.transpose();
  mc.normal_along_n_model = s.normal.dot(nominal.covariance.topLeftCorner<3, 3>() * s.normal);
  const Eigen::Vector3d x =
      nominal.center + 0.8 * nominal.radius_m * nominal.axis_max + 0.1 * s.normal;
  Eigen::Matrix<double, 6, 1> J;
  J << x - nominal.center, -nominal.normal;
  mc.dist_var_model = J.dot(nominal.covariance * J);

  std::vector<Eigen::Matrix3d> L;
  for (const auto& p : s.truth) L.push_back(p.cov_G.llt().matrixL());
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<MapPoint> noisy = s.truth;
  std::vector<Eigen::Matrix<double, 5, 1>> samples;
  std::vector<double> dists;
  for (int k = 0; k < draws; ++k) {
    for (std::size_t i = 0; i < noisy.size(); ++i) {
      noisy[i].p_G = s.truth[i].p_G + L[i] * Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    const Plane f = fit_plane(noisy.data(), noisy.size(), 1.0);
    // Same sign as the nominal fit: Σ_nq is the covariance of *that* normal with q (flipping
    // n flips the cross block).
    const Eigen::Vector3d n =
        f.normal.dot(nominal.normal) < 0 ? Eigen::Vector3d(-f.normal) : f.normal;
    Eigen::Matrix<double, 5, 1> y;
    y << s.tangent * n, f.center;
    samples.push_back(y);
    dists.push_back(n.dot(x - f.center));
  }
  Eigen::Matrix<double, 5, 1> mean = Eigen::Matrix<double, 5, 1>::Zero();
  for (const auto& y : samples) mean += y;
  mean /= draws;
  mc.sample.setZero();
  for (const auto& y : samples) mc.sample += (y - mean) * (y - mean).transpose();
  mc.sample /= draws - 1;
  double dm = 0.0;
  for (double d : dists) dm += d;
  dm /= draws;
  mc.dist_var_sample = 0.0;
  for (double d : dists) mc.dist_var_sample += (d - dm) * (d - dm);
  mc.dist_var_sample /= draws - 1;
  return mc;
}

// Eigenvalues of model^-1/2 · sample · model^-1/2: all 1 when the two agree.
Eigen::Matrix<double, 5, 1> whitened_eigenvalues(const MonteCarlo& mc) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>> es(mc.model);
  const Eigen::Matrix<double, 5, 5> w = es.operatorInverseSqrt();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 5, 5>>(w * mc.sample * w)
      .eigenvalues();
}

void expect_agreement(const MonteCarlo& mc, double tol) {
  const Eigen::Matrix<double, 5, 1> ev = whitened_eigenvalues(mc);
  for (int i = 0; i < 5; ++i) {
    EXPECT_GT(ev(i), 1.0 - tol) << "whitened eigenvalues " << ev.transpose();
    EXPECT_LT(ev(i), 1.0 + tol) << "whitened eigenvalues " << ev.transpose();
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(mc.sample(i, i) / mc.model(i, i), 1.0, tol) << "diagonal entry " << i;
  }
  const double tangent_var = mc.model.topLeftCorner<2, 2>().trace();
  EXPECT_LT(mc.normal_along_n_model, 1e-9 * tangent_var);
  EXPECT_NEAR(mc.dist_var_sample / mc.dist_var_model, 1.0, tol);
}

TEST(PlaneCovariance, LidarPatchMatchesMonteCarlo) {
  LidarNoiseModel lidar;
  lidar.range_sigma_m = 0.02;
  lidar.bearing_sigma_deg = 0.1;
  const Scenario s = make_scenario(lidar, 0.25, 40, Eigen::Vector3d(-2.0, 1.0, 5.0), 1);
  const MonteCarlo mc = run(s, 4000, 2);
  expect_agreement(mc, 0.12);
}

TEST(PlaneCovariance, RadarPatchMatchesMonteCarlo) {
  RadarNoiseModel radar;  // much larger, strongly anisotropic covariances
  const Scenario s = make_scenario(radar, 2.0, 150, Eigen::Vector3d(-3.0, 2.0, 6.0), 3);
  const MonteCarlo mc = run(s, 4000, 4);
  expect_agreement(mc, 0.15);
}

TEST(PlaneCovariance, WrongPropagationWouldBeDetected) {
  // Sanity check of the test itself: halving the covariance is caught by the same criterion.
  LidarNoiseModel lidar;
  const Scenario s = make_scenario(lidar, 0.25, 40, Eigen::Vector3d(-2.0, 1.0, 5.0), 5);
  MonteCarlo mc = run(s, 2000, 6);
  mc.model *= 0.5;
  EXPECT_GT(whitened_eigenvalues(mc).maxCoeff(), 1.5);
}

TEST(PlaneCovariance, CollinearPointsAreNotAPlane) {
  std::vector<MapPoint> pts(10);
  for (int i = 0; i < 10; ++i) {
    pts[static_cast<std::size_t>(i)].p_G = Eigen::Vector3d(0.01 * i, 0.02 * i, -0.03 * i);
    pts[static_cast<std::size_t>(i)].cov_G = Eigen::Matrix3d::Identity() * 1e-4;
  }
  const Plane p = fit_plane(pts.data(), pts.size(), 0.01);
  EXPECT_FALSE(p.is_plane);
  EXPECT_TRUE(p.covariance.isZero());
  EXPECT_FALSE(fit_plane(pts.data(), 2, 0.01).is_plane);
}

// One LiDAR ring crossing the floor at grazing incidence: range noise along the rays makes the
// points span the ray direction, and the fitted normal tilts by the elevation angle. The
// noise-resolved second-axis test rejects it; a real floor patch passes.
TEST(PlaneCovariance, SingleGrazingRingIsNotAPlane) {
  LidarNoiseModel lidar;
  lidar.range_sigma_m = 0.015;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, lidar.range_sigma_m);
  const Eigen::Vector3d sensor(0.0, 0.0, 1.5);  // floor z = 0, ring at ~6 m
  std::vector<MapPoint> ring, patch;
  ScanPose pose;
  pose.p_G_I = sensor;
  const double el = -std::atan2(1.5, 6.0);
  for (int i = 0; i < 20; ++i) {
    const double az = (-2.0 + 0.2 * i) * detail::kDegToRad;
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const double r = 1.5 / -d.z();
    const Eigen::Vector3d p_S = (r + g(rng)) * d;
    ring.push_back(to_world(p_S, lidar.covariance(p_S), pose, PointSource::kLidar));
  }
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(1.5 + u(rng), u(rng), 0.0);  // floor patch seen from above
    const Eigen::Vector3d p_S = p - sensor;
    const Eigen::Vector3d d = p_S.normalized();
    const Eigen::Vector3d noisy = p_S + g(rng) * d;
    patch.push_back(to_world(noisy, lidar.covariance(noisy), pose, PointSource::kLidar));
  }
  const Plane loose = fit_plane(ring.data(), ring.size(), 0.0025);
  ASSERT_TRUE(loose.is_plane);                 // the eigenvalue tests alone accept the ring...
  EXPECT_GT(std::abs(loose.normal.x()), 0.1);  // ... with a normal tilted by ~ the elevation
  EXPECT_FALSE(fit_plane(ring.data(), ring.size(), 0.0025, 4.0).is_plane);
  const Plane floor = fit_plane(patch.data(), patch.size(), 0.0025, 4.0);
  ASSERT_TRUE(floor.is_plane);
  EXPECT_GT(std::abs(floor.normal.z()), 0.999);
}

}  // namespace
}  // namespace fire_livwo
