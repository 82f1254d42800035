// LiDAR–inertial–wheel odometry (LiwOdometry, `--mode livw`) on the wheel_corridor clip: 12 m of
// feature-rich tunnel, then a smooth corridor. The wheel channel must keep the estimate as good
// as LIO's and consistent, use the twists, and estimate the wheel scale (the simulated encoders
// read 2 % high) within its σ.
#include "lio_test_utils.hpp"

#include <fire_livwo/eval/interpolate.hpp>
#include <fire_livwo/sim/scenario.hpp>

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_paths.hpp"

namespace fl = fire_livwo;

namespace {

std::string corridor_path() {
  return std::string(FIRE_LIVWO_SOURCE_DIR) + "/tests/fusion/data/wheel_corridor.yaml";
}

}  // namespace

TEST(LiwClip, WheelCorridorConsistentWithOnlineScale) {
  const fl::Scenario sc = fl::load_scenario_file(corridor_path());
  fl::LioConfig config = fl::test::config_for(sc);
  config.policy.mode = fl::FusionMode::kLivw;
  const fl::Calibration& cal = sc.calibration;
  fl::LiwOdometry odo(config, fl::test::pose_of(cal.T_I_L),
                      fl::WheelMounting{cal.R_I_W, cal.p_I_W, cal.wheel_scale});
  const auto run = fl::test::run_odometry_clip(odo, sc, true, [](std::size_t, fl::LioFrame&) {});

  EXPECT_GT(run.metrics.distance_m, 40.0);
  EXPECT_LT(run.metrics.avg_err_m, 0.05) << "AvgErr";
  std::size_t scored = 0, within = 0, wheel_used = 0;
  double nees = 0.0;
  const int p0 = fl::LiwState::offset<fl::nav::p_G_I>();
  for (const auto& r : run.frames) {
    if (r.status != fl::LioStatus::kOk) continue;
    const auto g = fl::interpolate_pose(run.truth, r.t);
    if (!g) continue;
    const Eigen::Vector3d e = r.T_G_I.p - g->p_G_I;
    const Eigen::Matrix3d P = r.covariance.block<3, 3>(p0, p0);
    ++scored;
    within += (e.cwiseAbs().array() <= 3.0 * P.diagonal().cwiseSqrt().array()).all() ? 1 : 0;
    nees += e.dot(P.ldlt().solve(e));
    wheel_used += r.channel(fl::ChannelKind::kWheel).matched;
  }
  ASSERT_GT(scored, 400u);
  const double n = static_cast<double>(scored);
  EXPECT_GE(static_cast<double>(within) / n, 0.9) << "error within 3 sigma";
  EXPECT_LT(nees / n, 3.0) << "mean position NEES";
  EXPECT_GE(static_cast<double>(wheel_used) / n, 0.95) << "frames with a wheel update";
  EXPECT_EQ(odo.wheel_stats().non_finite, 0u);

  // The scale: the scenario's encoders read 1.02 × the true speed, the calibration says 1.0.
  const auto& last = run.frames.back();
  const double s = last.state.get<fl::nav::s_W>()(0);
  const int s0 = fl::LiwState::offset<fl::nav::s_W>();
  const double sigma = std::sqrt(last.covariance(s0, s0));
  EXPECT_NEAR(s, sc.wheel.scale, 0.005);
  EXPECT_LT(std::abs(s - sc.wheel.scale), 3.0 * sigma + 1e-4) << "σ_s " << sigma;
  EXPECT_LT(sigma, 0.01);  // observed: the prior was 0.03
}
