// The ground-truth trajectory's analytic derivatives and the exactness of the simulated IMU.
#include <gtest/gtest.h>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/sim/imu_model.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>

namespace fire_livwo {
namespace {

Scenario noiseless_room() {
  Scenario sc = resolve_scenario("room");
  sc.noiseless = true;
  return sc;
}

TEST(Trajectory, AnalyticDerivativesMatchFiniteDifferences) {
  const Trajectory traj(noiseless_room());
  const double h = 1e-4;
  int checked = 0;
  for (double t = 0.5; t < traj.duration() - 0.5; t += 1.7) {
    const TrajectoryState x = traj.at(t);
    const TrajectoryState xp = traj.at(t + h), xm = traj.at(t - h);
    EXPECT_LT((x.v_G - (xp.p_G_I - xm.p_G_I) / (2 * h)).norm(), 1e-6) << "t=" << t;
    EXPECT_LT((x.a_G - (xp.v_G - xm.v_G) / (2 * h)).norm(), 1e-5) << "t=" << t;
    const Eigen::Vector3d w = so3::Log(Eigen::Matrix3d(xm.R_G_I.transpose() * xp.R_G_I)) / (2 * h);
    EXPECT_LT((x.omega_I - w).norm(), 1e-6) << "t=" << t;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(Trajectory, SpeedAndTurnRateWithinPaperLimits) {
  const Scenario mine = resolve_scenario("mine");
  const Trajectory traj(mine);
  double vmax = 0.0, wmax = 0.0;
  for (double t = 0.0; t < traj.duration(); t += 0.5) {
    const TrajectoryState x = traj.at(t);
    vmax = std::max(vmax, x.v_G.norm());
    wmax = std::max(wmax, x.omega_I.norm());
  }
  EXPECT_NEAR(vmax, 0.3, 0.01);
  EXPECT_LE(wmax, 0.2);
  EXPECT_GT(wmax, 0.001);  // there are bends
  // The robot really travels the path length.
  EXPECT_NEAR(traj.at(traj.duration()).s, traj.centre_line().length(), 1e-6);
}

TEST(Imu, NoiselessIntegrationReproducesTrajectory) {
  const Scenario sc = noiseless_room();
  const Trajectory traj(sc);
  ImuSimulator imu(sc);
  const double dt = 1.0 / sc.imu.rate_hz;
  const Eigen::Vector3d g(0, 0, -sc.calibration.gravity_mps2);
  TrajectoryState x0 = traj.at(0.0);
  Eigen::Matrix3d R = x0.R_G_I;
  Eigen::Vector3d p = x0.p_G_I, v = x0.v_G;
  ImuSample prev = imu.sample(x0);
  const int n = static_cast<int>(traj.duration() / dt);
  for (int k = 1; k <= n; ++k) {
    const ImuSample cur = imu.sample(traj.at(k * dt));
    // Trapezoidal strapdown integration.
    const Eigen::Matrix3d R1 = R * so3::Exp(Eigen::Vector3d(0.5 * (prev.gyro + cur.gyro) * dt));
    const Eigen::Vector3d a0 = R * prev.acc + g;
    const Eigen::Vector3d a1 = R1 * cur.acc + g;
    p += v * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    R = R1;
    prev = cur;
  }
  const TrajectoryState xe = traj.at(n * dt);
  EXPECT_GT((xe.p_G_I - x0.p_G_I).norm(), 5.0);  // it did move
  EXPECT_LT((p - xe.p_G_I).norm(), 0.01) << "after " << n * dt << " s";
  EXPECT_LT((v - xe.v_G).norm(), 1e-3);
  EXPECT_LT(so3::Log(Eigen::Matrix3d(R.transpose() * xe.R_G_I)).norm(), 1e-4);
}

TEST(Imu, NoiseHasConfiguredDensity) {
  Scenario sc = resolve_scenario("room");
  sc.imu.gyro_bias0.setZero();
  sc.calibration.imu.gyro_bias_random_walk = 0.0;
  const Trajectory traj(sc);
  ImuSimulator imu(sc);
  double sum2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const TrajectoryState x = traj.at(k / sc.imu.rate_hz);
    sum2 += (imu.sample(x).gyro - x.omega_I).squaredNorm();
  }
  const double expected = sc.calibration.imu.gyro_noise_density * std::sqrt(sc.imu.rate_hz);
  EXPECT_NEAR(std::sqrt(sum2 / (3.0 * n)), expected, 0.05 * expected);
}

}  // namespace
}  // namespace fire_livwo
