// LIV (LivOdometry, `run --mode base`) against LIO on the same simulated clip (liv_tunnel.yaml):
// both meet LIO's accuracy bounds (LIV is worse, and not consistent yet: see below); the camera
// channel reads O_V on every image (a clear tunnel), refuses none as bad input and updates.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/liv_odometry.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "fusion/liv_test_utils.hpp"
#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

struct Scores {
  OdometryMetrics metrics;
  double nees_mean = 0.0;  // position NEES (3 DoF) over the frames with a pose
  std::size_t frames = 0, camera_updates = 0, o_v_frames = 0;
  double o_v_min = 1.0, o_v_max = 0.0, patches_mean = 0.0, wall_s = 0.0;
  std::map<std::string, int> reasons;  // why the camera added nothing, by frames
};

// Runs `odo` over the scenario (IMU + LiDAR, the camera when `camera`) and scores it.
template <class Odo>
Scores run(Odo& odo, const Scenario& sc, bool camera) {
  const auto t0 = std::chrono::steady_clock::now();
  SimulatorOptions opt;
  opt.radar = false;
  opt.wheel = false;
  opt.camera = camera;
  Simulator sim(sc, opt);
  const TrajectoryState x0 = sim.trajectory().at(0.0);
  odo.set_initial_pose(Pose{x0.R_G_I, x0.p_G_I});
  FrameAssembler assembler;
  StampedTrajectory estimate, truth;
  Scores s;
  double nees = 0.0, patches = 0.0;
  std::size_t nees_n = 0;
  Measurement m;
  LioFrame frame;
  const auto drain = [&] {
    while (assembler.next(frame)) {
      const auto r = odo.process(frame);
      ++s.frames;
      const ChannelReport& cam = r.channel(ChannelKind::kCamera);
      if (std::isfinite(cam.observability)) {
        ++s.o_v_frames;
        s.o_v_min = std::min(s.o_v_min, cam.observability);
        s.o_v_max = std::max(s.o_v_max, cam.observability);
      }
      if (cam.matched > 0) ++s.camera_updates, patches += cam.matched;
      if (!cam.reason.empty()) {
        std::string key = cam.reason.substr(0, cam.reason.find_first_of(":("));
        ++s.reasons[key];
      }
      if (!r.has_pose() || (!estimate.empty() && r.t <= estimate.back().t)) continue;
      estimate.push_back(StampedPose{r.t, r.T_G_I.p, Eigen::Quaterniond(r.T_G_I.R)});
      const Eigen::Vector3d e = r.T_G_I.p - sim.trajectory().at(r.t).p_G_I;
      constexpr int p0 = std::decay_t<decltype(r.state)>::template offset<nav::p_G_I>();
      const Eigen::Matrix3d P = r.covariance.template block<3, 3>(p0, p0);
      if (r.status == LioStatus::kOk) nees += e.dot(P.ldlt().solve(e)), ++nees_n;
    }
  };
  while (sim.next(m)) {
    assembler.add(std::move(m));
    drain();
  }
  assembler.finish();
  drain();
  for (double t = 0.0; t <= sim.trajectory().duration(); t += 0.05) {
    const TrajectoryState x = sim.trajectory().at(t);
    truth.push_back(StampedPose{t, x.p_G_I, Eigen::Quaterniond(x.R_G_I)});
  }
  std::vector<ControlPointRef> cps;
  for (const ControlPoint& c : sim.control_points()) cps.push_back({c.id, c.t, c.p_G});
  s.metrics = evaluate_odometry(estimate, truth, cps);
  s.nees_mean = nees_n > 0 ? nees / static_cast<double>(nees_n) : 0.0;
  s.patches_mean = s.camera_updates > 0 ? patches / static_cast<double>(s.camera_updates) : 0.0;
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void print(const char* name, const Scores& s) {
  std::printf(
      "%s: %zu frames, distance %.2f m, AvgErr %.4f m, ATE %.4f m, drift %.3f %%, NEES %.2f, "
      "camera updates %zu (%.0f patches), O_V %.3f..%.3f over %zu frames, wall %.1f s\n",
      name, s.frames, s.metrics.distance_m, s.metrics.avg_err_m, s.metrics.ate_rmse_m,
      s.metrics.drift_pct, s.nees_mean, s.camera_updates, s.patches_mean, s.o_v_min, s.o_v_max,
      s.o_v_frames, s.wall_s);
  for (const auto& [why, n] : s.reasons) std::printf("  %4d frames: %s\n", n, why.c_str());
}

TEST(LivClip, MeetsTheLioAccuracyBoundsAndReadsEveryImage) {
  const Scenario sc =
      load_scenario_file(std::string(FIRE_LIVWO_SOURCE_DIR) + "/tests/fusion/data/liv_tunnel.yaml");
  const LioConfig config = test::config_for(sc);
  LioOdometry lio(config, test::pose_of(sc.calibration.T_I_L));
  const Scores a = run(lio, sc, false);
  const CameraRig rig = test::camera_rig_of(sc);
  LioConfig liv_config = config;
  liv_config.policy.mode = FusionMode::kLiv;
  LivOdometry liv(liv_config, CameraChannelConfig{}, rig);
  const Scores b = run(liv, sc, true);
  print("lio", a);
  print("liv", b);
  std::printf("liv - lio: AvgErr %+.4f m, ATE %+.4f m, NEES %+.2f\n",
              b.metrics.avg_err_m - a.metrics.avg_err_m,
              b.metrics.ate_rmse_m - a.metrics.ate_rmse_m, b.nees_mean - a.nees_mean);
  // Accuracy: the bounds LIO meets, LIV too (measured: LIO AvgErr 6.0 mm, ATE 3.5 mm, drift
  // 0.13 %; LIV 4.3 mm, 4.2 mm, 0.05 % with the visual map's pose error in the camera's
  // information, camera.map_error; 12.8 mm without it, 36.5 mm and NEES 86 while the camera's
  // information still shrank the covariance, CameraChannelConfig::update_covariance).
  for (const Scores* s : {&a, &b}) {
    ASSERT_GT(s->metrics.distance_m, 10.0);
    EXPECT_LT(s->metrics.drift_pct, 1.0);
    EXPECT_LT(s->metrics.avg_err_m, 0.10);
    EXPECT_LT(s->metrics.ate_rmse_m, 0.10);
  }
  EXPECT_LT(a.nees_mean, 3.0);
  // LIV: the covariance stays the LiDAR posterior (update_covariance false) and covers the error
  // (NEES 0.09 measured). The gate still refuses 121 of 165 visual corrections (docs/vision.md).
  // The camera must not make LIO worse: LIV's AvgErr at most LIO's + 1 mm (4.3 against 6.0 mm).
  EXPECT_LT(b.metrics.avg_err_m, a.metrics.avg_err_m + 0.001);
  EXPECT_LT(b.nees_mean, 3.0);
  // The camera channel ran on every image: O_V read, a clear tunnel, nothing refused as bad.
  EXPECT_EQ(a.o_v_frames, 0u);
  EXPECT_GT(b.o_v_frames, b.frames * 8 / 10);
  EXPECT_GT(b.camera_updates, 0u);
  EXPECT_GT(b.patches_mean, 20.0);
  // Clear: no false D_V (threshold 0.4). The camera channel's local airlight (docs/detect.md)
  // reads the clear tunnel lower than the global one did (measured min 0.537, was > 0.6).
  EXPECT_GT(b.o_v_min, 0.45);
  EXPECT_LE(b.o_v_max, 1.0);
  EXPECT_EQ(liv.camera().stats().bad_images, 0u);
  EXPECT_GT(liv.camera().map_stats().points_created, 100u);
  // The coloured map: every 5th accepted image colours the scan at the posterior. The simulated
  // camera is mono, so every cell is grey; the lamp-lit coal and rock give a spread of levels.
  const ColourMap& cm = liv.camera().colour_map();
  EXPECT_GT(cm.stats().images, b.frames / 10);
  EXPECT_GT(cm.size(), 2000u);
  double sum = 0.0, sum_sq = 0.0;
  std::size_t grey = 0;
  for (const ColouredPoint& p : cm.points()) {
    ASSERT_TRUE(p.p_G.allFinite());
    grey += p.r == p.g && p.g == p.b;
    sum += p.r;
    sum_sq += static_cast<double>(p.r) * p.r;
  }
  const double n = static_cast<double>(cm.size());
  EXPECT_EQ(grey, cm.size());
  EXPECT_GT(std::sqrt(sum_sq / n - (sum / n) * (sum / n)), 5.0);
}

}  // namespace
}  // namespace fire_livwo
