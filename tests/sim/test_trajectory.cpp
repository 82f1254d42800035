// The ground-truth trajectory's analytic derivatives and the exactness of the simulated IMU.
#include <gtest/gtest.h>

#include <cstdio>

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
  // The cruise speed is along the centre line; the heading-wander weave adds a few per cent.
  EXPECT_GT(vmax, 0.3);
  EXPECT_LT(vmax, 0.33);
  // Teleoperation-like heading wander: yaw rates up to 0.1–0.2 rad/s (the paper's platform).
  EXPECT_LE(wmax, 0.2);
  EXPECT_GT(wmax, 0.08);
  std::printf("mine: peak speed %.3f m/s, peak turn rate %.3f rad/s\n", vmax, wmax);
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
  sc.imu.gyro_scale.setZero();
  sc.imu.misalignment_rad.setZero();
  sc.imu.vibration_gyro_radps = 0.0;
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

TEST(Imu, VibrationIsSpeedDependentAndBandLimited) {
  Scenario sc = resolve_scenario("mine");
  sc.calibration.imu.acc_noise_density = 0.0;
  sc.calibration.imu.acc_bias_random_walk = 0.0;
  sc.imu.acc_bias0.setZero();
  sc.imu.acc_scale.setZero();
  sc.imu.misalignment_rad.setZero();
  const Trajectory traj(sc);
  ImuSimulator imu(sc);
  // Residual a_m − ideal: only the vibration is left. Standing (t < 2 s) and cruising.
  auto rms = [&](double t0, int n, double* lag1) {
    double s2 = 0.0, c1 = 0.0;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      const TrajectoryState x = traj.at(t0 + k / sc.imu.rate_hz);
      const Eigen::Vector3d r = imu.sample(x).acc - ideal_imu_sample(x, 9.81).acc;
      s2 += r.squaredNorm();
      c1 += r.dot(prev);
      prev = r;
    }
    if (lag1) *lag1 = c1 / s2;
    return std::sqrt(s2 / (3.0 * n));
  };
  double rho1 = 0.0;
  EXPECT_LT(rms(0.0, 300, nullptr), 1e-9);  // standing still: no vibration
  const double cruise = rms(100.0, 4000, &rho1);
  EXPECT_NEAR(cruise, sc.imu.vibration_acc_mps2, 0.1 * sc.imu.vibration_acc_mps2);
  // Band-limited at 25 Hz (200 Hz samples): lag-1 correlation ≈ cos(2π·25/200) ≈ 0.7, not 0.
  EXPECT_GT(rho1, 0.5);
  EXPECT_LT(rho1, 0.85);
}

TEST(Imu, ScaleFactorAndMisalignment) {
  Scenario sc = resolve_scenario("room");
  sc.calibration.imu = ImuNoise{};
  sc.calibration.imu.gyro_noise_density = 0.0;
  sc.calibration.imu.acc_noise_density = 0.0;
  sc.calibration.imu.gyro_bias_random_walk = 0.0;
  sc.calibration.imu.acc_bias_random_walk = 0.0;
  sc.imu.gyro_bias0.setZero();
  sc.imu.acc_bias0.setZero();
  sc.imu.vibration_acc_mps2 = sc.imu.vibration_gyro_radps = 0.0;
  sc.imu.misalignment_rad.setZero();
  const Trajectory traj(sc);
  ImuSimulator imu(sc);
  const TrajectoryState x = traj.at(0.5);  // standing: the specific force is gravity
  const ImuSample m = imu.sample(x);
  const ImuSample ideal = ideal_imu_sample(x, sc.calibration.gravity_mps2);
  EXPECT_NEAR(m.acc.z(), (1.0 + sc.imu.acc_scale.z()) * ideal.acc.z(), 1e-9);
  EXPECT_GT(std::abs(m.acc.z() - ideal.acc.z()), 0.01);  // 0.15 % of g
  sc.imu.acc_scale.setZero();
  sc.imu.misalignment_rad = Eigen::Vector3d(0.01, 0.0, 0.0);
  ImuSimulator tilted(sc);
  EXPECT_NEAR(tilted.sample(x).acc.y(), -0.01 * ideal.acc.z() + ideal.acc.y(), 1e-4);
}

}  // namespace
}  // namespace fire_livwo
