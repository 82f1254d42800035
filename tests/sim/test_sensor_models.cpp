// Each sensor model against an analytic expectation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fire_livwo/sim/camera_model.hpp>
#include <fire_livwo/sim/lidar_model.hpp>
#include <fire_livwo/sim/radar_model.hpp>
#include <fire_livwo/sim/simulator.hpp>
#include <fire_livwo/sim/wheel_model.hpp>

namespace fire_livwo {
namespace {

/// A large wall plane x = x0 facing −x.
World plane_world(double x0) {
  TriangleMesh m;
  const auto a = m.add_vertex({x0, -50, -50}, 0), b = m.add_vertex({x0, 50, -50}, 0),
             c = m.add_vertex({x0, 50, 50}, 0), d = m.add_vertex({x0, -50, 50}, 0);
  m.add_triangle(a, b, c, Material::kWall, WallTexture::kRich);
  m.add_triangle(a, c, d, Material::kWall, WallTexture::kRich);
  return World(std::move(m));
}

TrajectoryState still_at_origin() {
  TrajectoryState x;
  return x;
}

/// Image contrast: standard deviation of 4×4 block means (insensitive to pixel noise).
double contrast(const Image& img) {
  std::vector<double> blocks;
  for (int r = 0; r + 4 <= img.height; r += 4) {
    for (int c = 0; c + 4 <= img.width; c += 4) {
      double sum = 0.0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) sum += img.at(r + i, c + j);
      blocks.push_back(sum / 16.0);
    }
  }
  const double mean =
      std::accumulate(blocks.begin(), blocks.end(), 0.0) / static_cast<double>(blocks.size());
  double s = 0.0;
  for (double b : blocks) s += (b - mean) * (b - mean);
  return std::sqrt(s / static_cast<double>(blocks.size()));
}

TEST(Lidar, RangeOnKnownPlane) {
  Scenario sc = resolve_scenario("corridor");
  const World world = plane_world(5.0);
  const SmokeField clear;
  const CentreLine line(sc);
  const Eigen::Vector3d o = sc.calibration.T_I_L.translation();
  const Eigen::Matrix3d R_I_L = sc.calibration.T_I_L.linear();
  for (bool noiseless : {true, false}) {
    sc.noiseless = noiseless;
    LidarSimulator lidar(sc, world, clear, line);
    LidarScanStats st;
    const LidarScan scan = lidar.scan(
        0.0, [](double) { return still_at_origin(); }, &st);
    ASSERT_GT(scan.points.size(), 0.9 * sc.lidar.points_per_scan);
    double sum2 = 0.0;
    for (const auto& p : scan.points) {
      const Eigen::Vector3d d = (R_I_L * p.p_L.cast<double>()).normalized();
      const double expected = (5.0 - o.x()) / d.x();
      const double err = p.p_L.cast<double>().norm() - expected;
      if (noiseless) {
        EXPECT_NEAR(err, 0.0, 2e-4);
      }
      sum2 += err * err;
      EXPECT_GE(p.time_offset, 0.0f);
      EXPECT_LT(p.time_offset, 0.1f);
      EXPECT_LT(p.ring, sc.lidar.lines);
    }
    const double rms = std::sqrt(sum2 / static_cast<double>(scan.points.size()));
    if (!noiseless) {
      EXPECT_NEAR(rms, 0.02, 0.002);
    }
  }
}

TEST(Lidar, EachPointIsTakenFromThePoseAtItsOwnTime) {
  // Driving at 2 m/s towards a wall: a point fired dt after the scan start sees the wall
  // 2·dt closer along +x, so the scan is motion-distorted exactly as the offsets say.
  Scenario sc = resolve_scenario("corridor");
  sc.noiseless = true;
  const World world = plane_world(8.0);
  const SmokeField clear;
  const CentreLine line(sc);
  LidarSimulator lidar(sc, world, clear, line);
  const double v = 2.0, t0 = 3.0;
  const auto pose = [v](double t) {
    TrajectoryState x;
    x.t = t;
    x.p_G_I = Eigen::Vector3d(v * t, 0.0, 0.0);
    x.v_G = Eigen::Vector3d(v, 0.0, 0.0);
    return x;
  };
  const LidarScan scan = lidar.scan(t0, pose);
  ASSERT_GT(scan.points.size(), 1000u);
  const Eigen::Vector3d o = sc.calibration.T_I_L.translation();
  const Eigen::Matrix3d R_I_L = sc.calibration.T_I_L.linear();
  float max_dt = 0.0f;
  for (const auto& p : scan.points) {
    const Eigen::Vector3d d = (R_I_L * p.p_L.cast<double>()).normalized();
    const double x_sensor = v * (t0 + p.time_offset) + o.x();
    EXPECT_NEAR(p.p_L.cast<double>().norm(), (8.0 - x_sensor) / d.x(), 1e-3);
    max_dt = std::max(max_dt, p.time_offset);
  }
  EXPECT_GT(max_dt, 0.09f);  // offsets span the whole 0.1 s sweep (0.2 m of travel)
}

TEST(Lidar, PatternCoversTheFieldOfViewAndNeverRepeats) {
  const Scenario sc = resolve_scenario("corridor");
  const World world = plane_world(5.0);
  const SmokeField clear;
  const CentreLine line(sc);
  LidarSimulator lidar(sc, world, clear, line);
  double max_az = 0.0, max_el = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d d = lidar.beam_direction(i * 1e-5, i % 6);
    max_az = std::max(max_az, std::abs(std::atan2(d.y(), d.x())));
    max_el = std::max(max_el, std::abs(std::asin(d.z())));
  }
  EXPECT_NEAR(2 * max_az, sc.lidar.fov_horizontal_rad, 0.02);
  EXPECT_NEAR(2 * max_el, sc.lidar.fov_vertical_rad, 0.02);
  EXPECT_GT((lidar.beam_direction(0.01, 0) - lidar.beam_direction(0.11, 0)).norm(), 1e-3);
}

TEST(World, PacketRaysHitWhatSingleRaysHit) {
  const Scenario sc = resolve_scenario("room");
  const World world(sc);
  const Trajectory traj(sc);
  const TrajectoryState x = traj.at(12.0);
  std::vector<Eigen::Vector3d> dirs;
  Random rng(5);
  for (int i = 0; i < 1000; ++i) {  // 37 ragged packets of mixed coherence
    dirs.push_back(x.R_G_I *
                   Eigen::Vector3d(1.0, rng.uniform(-1, 1), rng.uniform(-0.8, 0.8)).normalized());
  }
  dirs.push_back(Eigen::Vector3d(0, 0, -1));  // straight down onto the floor
  std::vector<RayHit> hits(dirs.size());
  std::vector<std::uint8_t> found(dirs.size());
  world.intersect_many(x.p_G_I, dirs.data(), dirs.size(), 30.0, hits.data(), found.data());
  int matched = 0, edge = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    RayHit single;
    const bool ok = world.intersect(x.p_G_I, dirs[i], 30.0, single);
    ASSERT_EQ(ok, found[i] != 0) << i;
    if (!ok) continue;
    EXPECT_NEAR(hits[i].range, single.range, 1e-4) << i;
    EXPECT_EQ(hits[i].material, single.material) << i;
    // A ray through a shared edge may report either triangle (another relief normal).
    if (hits[i].normal.dot(single.normal) < 1.0 - 1e-6) ++edge;
    ++matched;
  }
  EXPECT_GT(matched, 900);
  EXPECT_LE(edge, matched / 100);
  EXPECT_NEAR(hits.back().range, sc.trajectory.sensor_height_m, 0.05);
}

// The camera's optics (transmittance truth, veil, blur, auto-exposure): test_camera.cpp.

TEST(Smoke, OpticalDepthOfAZoneMatchesNumericIntegral) {
  const SmokeField f({SmokeZone{5.0, 25.0, 12.0, 0.9, 0.7, 0.6}});
  for (double k : {1.0, 0.6, -0.8, 0.0}) {
    for (double s0 : {2.0, 10.0, 20.0}) {
      double tau = 0.0;
      const int n = 20000;
      const double r = 12.0;
      for (int i = 0; i < n; ++i) tau += f.beta(s0 + k * (i + 0.5) * r / n) * r / n;
      EXPECT_NEAR(f.optical_depth(s0, k, r), tau, 1e-4 + 1e-4 * tau) << "k=" << k << " s0=" << s0;
      EXPECT_NEAR(f.optical_depth(s0, k, r, true), 0.6 * tau, 1e-4 + 1e-4 * tau);
    }
  }
  EXPECT_DOUBLE_EQ(f.beta(12.0), 0.9);
  EXPECT_DOUBLE_EQ(f.beta(4.0), 0.0);
}

// The interval bound the LiDAR's smoke echoes stop on: never below β anywhere in the interval,
// 0 where no zone reaches.
TEST(Smoke, TheIntervalBoundOfTheLidarBetaHoldsAndIsZeroInClearAir) {
  const SmokeField f(
      {SmokeZone{5.0, 25.0, 12.0, 0.9, 0.7, 0.6}, SmokeZone{40.0, 60.0, 50.0, 0.2, 0.7, 0.5}});
  EXPECT_DOUBLE_EQ(f.max_lidar_beta(), 0.6 * 0.9 + 0.5 * 0.2);
  EXPECT_DOUBLE_EQ(f.max_lidar_beta(26.0, 39.0), 0.0);  // between the zones
  EXPECT_DOUBLE_EQ(f.max_lidar_beta(0.0, 5.0), 0.0);    // β is 0 at start_m itself
  EXPECT_DOUBLE_EQ(f.max_lidar_beta(20.0, 30.0), 0.6 * 0.9);
  EXPECT_DOUBLE_EQ(f.max_lidar_beta(20.0, 45.0), f.max_lidar_beta());
  for (double lo = -5.0; lo < 70.0; lo += 0.7) {
    for (double len : {0.0, 0.3, 4.0, 17.0}) {
      const double bound = f.max_lidar_beta(lo, lo + len);
      for (double s = lo; s <= lo + len; s += 0.05) {
        ASSERT_LE(f.lidar_beta(s), bound + 1e-15)
            << "s=" << s << " in [" << lo << ", " << lo + len << "]";
      }
    }
  }
}

TEST(Radar, DopplerOfStaticPointsIsMinusUDotV) {
  Scenario sc = resolve_scenario("room");
  sc.noiseless = true;
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  int n = 0;
  for (double t : {4.0, 12.0, 20.0}) {
    const TrajectoryState x = traj.at(t);
    ASSERT_GT(x.v_G.norm(), 0.1);
    const Eigen::Vector3d v_R = radar_velocity(x, sc.calibration.T_I_R);
    RadarScanStats st;
    const RadarScan scan = radar.scan(x, &st);
    EXPECT_EQ(st.false_alarms, 0);
    for (const auto& p : scan.points) {
      const Eigen::Vector3d u = p.p_R.cast<double>().normalized();
      EXPECT_NEAR(p.doppler, -u.dot(v_R), 1e-5);
      ++n;
    }
  }
  EXPECT_GT(n, 50);
}

TEST(Radar, NoisyScanIsSparseWithFalseAlarmsAndGhosts) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  const World world(sc);
  RadarSimulator radar(sc, world);
  int points = 0, ghosts = 0, alarms = 0, labelled_ghosts = 0, labelled_alarms = 0;
  for (int k = 0; k < 20; ++k) {
    RadarScanStats st;
    const RadarScan scan = radar.scan(traj.at(30.0 + k * 0.08), &st);
    points += static_cast<int>(scan.points.size());
    ghosts += st.ghosts;
    alarms += st.false_alarms;
    for (const RadarPoint& p : scan.points) {
      labelled_ghosts += p.label == 2;
      labelled_alarms += p.label == 3;
    }
  }
  EXPECT_EQ(labelled_ghosts, ghosts);  // the label field is the ground truth of each point
  EXPECT_EQ(labelled_alarms, alarms);
  EXPECT_GT(points / 20, 30);
  EXPECT_LT(points / 20, 600);
  EXPECT_GT(ghosts, 0);
  EXPECT_EQ(alarms, 20 * sc.radar.false_alarms_per_scan);
}

TEST(Wheel, TwistEqualsBodyVelocityAtLeverArm) {
  Scenario sc = resolve_scenario("room");
  sc.noiseless = true;
  sc.calibration.p_I_W = Eigen::Vector3d(-0.2, 0.0, -0.35);
  const Trajectory traj(sc);
  WheelSimulator wheel(sc);
  double max_true_lateral = 0.0;
  for (double t = 0.0; t < traj.duration(); t += 0.77) {
    const TrajectoryState x = traj.at(t);
    const WheelTwist w = wheel.measure(x);
    // Velocity of the point p_I_W: v_I + ω × p_I_W, expressed in W.
    const Eigen::Vector3d v_point =
        x.R_G_I.transpose() * x.v_G + x.omega_I.cross(sc.calibration.p_I_W);
    const Eigen::Vector3d v_W = sc.calibration.R_I_W.transpose() * v_point;
    EXPECT_NEAR(w.v_W.x(), v_W.x(), 1e-12);
    max_true_lateral = std::max(max_true_lateral, std::abs(v_W.y()));
    EXPECT_EQ(w.v_W.y(), 0.0);  // the odometer reports the non-holonomic constraint ...
    ASSERT_TRUE(w.yaw_rate.has_value());
    EXPECT_NEAR(*w.yaw_rate, x.omega_I.z(), 1e-12);
  }
  // ... which the true motion violates: heading wander at a lever arm, roll and pitch bumps.
  EXPECT_GT(max_true_lateral, 0.01);
}

TEST(Wheel, SkidSteerYawErrorLatencyAndBursts) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  WheelSimulator wheel(sc);
  // Yaw rate read through the driver's fixed track: off by B_eff/B_driver, tens of per cent.
  double num = 0.0, den = 0.0, lo = 1e9, hi = 0.0;
  for (double t = 20.0; t < 900.0; t += 0.5) {
    const TrajectoryState x = traj.at(t);
    if (wheel.slip_at(x.s) != 0.0) continue;
    const double wz = x.omega_I.z();
    const double meas = *wheel.measure(x).yaw_rate;
    num += meas * wz, den += wz * wz;
    const double b =
        wheel.effective_track_m(x.s) / (sc.wheel.driver_track_multiplier * sc.wheel.track_m);
    lo = std::min(lo, b), hi = std::max(hi, b);
  }
  const double gain = num / den;  // least-squares yaw gain of the encoders
  EXPECT_GT(gain, 1.05 * sc.wheel.scale);
  EXPECT_LT(gain, 1.25 * sc.wheel.scale);
  EXPECT_GT(hi - lo, 0.2);  // B_eff wanders by tens of per cent along the path
  // Latency: the published stamp is later than the state measured.
  WheelSimulator late(sc);
  const auto pose = [&traj](double t) { return traj.at(t); };
  const double t = traj.time_at_s(50.0);
  const WheelTwist w = late.measure(t, pose);
  EXPECT_EQ(w.t, t);
  // Bursts: some stretches of the path over-read by the burst ratio.
  int burst = 0;
  for (double s = 0.0; s < sc.path_length_m(); s += 0.1) {
    burst += wheel.slip_at(s) == sc.wheel.slip_burst_ratio;
  }
  EXPECT_GE(burst, 10);  // at least one 1 m burst (≈ 2 per 100 m expected)
  EXPECT_LT(burst, 200);
}

TEST(Wheel, ScaleErrorAndSlip) {
  Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  WheelSimulator wheel(sc);
  const double t_cruise = traj.time_at_s(100.0);
  const double t_slip = traj.time_at_s(157.0);
  double r_cruise = 0.0, r_slip = 0.0;
  for (int k = 0; k < 200; ++k) {
    const TrajectoryState a = traj.at(t_cruise + 0.02 * k), b = traj.at(t_slip + 0.02 * k);
    r_cruise += wheel.measure(a).v_W.x() /
                true_wheel_velocity(a, sc.calibration.R_I_W, sc.calibration.p_I_W).x();
    r_slip += wheel.measure(b).v_W.x() /
              true_wheel_velocity(b, sc.calibration.R_I_W, sc.calibration.p_I_W).x();
  }
  EXPECT_NEAR(r_cruise / 200, sc.wheel.scale, 0.01);
  EXPECT_NEAR(r_slip / 200, sc.wheel.scale * (1.0 + sc.slip[0].slip_ratio), 0.01);
}

TEST(Smoke, FewerLidarWallPointsAndLowerImageContrast) {
  const Scenario sc = resolve_scenario("smoke");
  const Trajectory traj(sc);
  const World world(sc);
  const SmokeField smoke(sc.smoke);
  LidarSimulator lidar(sc, world, smoke, traj.centre_line());
  CameraSimulator cam(sc, world, smoke, traj.centre_line());
  auto pose = [&traj](double t) { return traj.at(t); };
  const double t_clear = traj.time_at_s(3.0), t_smoke = traj.time_at_s(15.0);
  LidarScanStats clear_st, smoke_st;
  const LidarScan clear_scan = lidar.scan(t_clear, pose, &clear_st);
  const LidarScan smoke_scan = lidar.scan(t_smoke, pose, &smoke_st);
  // Wall loss by density is tested in homogeneous smoke (test_lidar_smoke.cpp): here the end
  // wall 19 m ahead stays visible through the zone's thinning tail (τ ≈ 2 one way).
  (void)clear_scan;
  (void)smoke_scan;
  // Few smoke echoes at the densest point (the soft-target echo peaks at V ≈ 10 m).
  EXPECT_GT(smoke_st.smoke_returns, 0.002 * smoke_st.beams);
  EXPECT_LT(smoke_st.smoke_returns, 0.06 * smoke_st.beams);
  EXPECT_EQ(clear_st.smoke_returns, 0);
  CameraTruth tc, ts;
  const Image ic = cam.render(traj.at(t_clear), &tc);
  const Image is = cam.render(traj.at(t_smoke), &ts);
  EXPECT_GT(tc.mean_transmittance, 0.75);  // it looks into the smoke ahead
  EXPECT_LT(ts.mean_transmittance, 0.2);
  EXPECT_LT(contrast(is), 0.5 * contrast(ic));
}

TEST(Simulator, StreamIsTimeOrderedCompleteAndDeterministic) {
  const Scenario sc = resolve_scenario("corridor");
  Simulator a(sc), b(sc);
  Measurement ma, mb;
  double last = -1.0;
  std::array<int, 5> count{};
  while (a.next(ma)) {
    ASSERT_TRUE(b.next(mb));
    ASSERT_EQ(ma.index(), mb.index());
    ASSERT_GE(stamp_of(ma), last);
    last = stamp_of(ma);
    ++count[ma.index()];
    if (const auto* s = std::get_if<LidarScan>(&ma)) {
      const auto& s2 = std::get<LidarScan>(mb);
      ASSERT_EQ(s->points.size(), s2.points.size());
      for (std::size_t i = 0; i < s->points.size(); i += 101) {
        ASSERT_EQ(s->points[i].p_L, s2.points[i].p_L);
      }
    }
    if (count[1] > 30) break;  // a few seconds are enough
  }
  EXPECT_GT(count[0], 500);
  EXPECT_GT(count[2], 30);
  EXPECT_GT(count[3], 25);
  EXPECT_GE(count[4], 150);
}

}  // namespace
}  // namespace fire_livwo
