// LIO on the feature-rich, smoke-free test tunnel: drift < 0.5 % of distance, bounded AvgErr.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "fusion/lio_test_utils.hpp"

namespace fire_livwo {
namespace {

TEST(LioClip, FeatureRichTunnelDriftBelowHalfPercent) {
  const Scenario sc = load_scenario_file(test::clip_path());
  const auto t0 = std::chrono::steady_clock::now();
  const test::ClipRun run = test::run_clip(sc, test::config_for(sc));
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const OdometryMetrics& m = run.metrics;
  int ok = 0, no_update = 0;
  double frame_ms = 0.0;
  for (const LioFrameResult& r : run.frames) {
    ok += r.status == LioStatus::kOk;
    no_update += r.status == LioStatus::kNoUpdate;
    frame_ms += r.timing.total_ms;
  }
  std::printf(
      "clip: %zu frames (%d ok, %d no-update), distance %.2f m, AvgErr %.4f m, ATE %.4f m, "
      "drift %.3f %%, mean frame %.2f ms, wall %.1f s\n",
      run.frames.size(), ok, no_update, m.distance_m, m.avg_err_m, m.ate_rmse_m, m.drift_pct,
      frame_ms / static_cast<double>(run.frames.size()), wall_s);
  ASSERT_GT(m.distance_m, 25.0);
  EXPECT_EQ(no_update, 0);
  EXPECT_GT(ok, static_cast<int>(run.frames.size()) - 25);  // all but the initialisation
  EXPECT_LT(m.drift_pct, 0.5);
  EXPECT_LT(m.avg_err_m, 0.10);
  EXPECT_LT(m.ate_rmse_m, 0.10);
  // The first control point lies at t = 0, inside the static initialisation window.
  EXPECT_GE(m.control_points_used + 1, m.control_points_total);
}

}  // namespace
}  // namespace fire_livwo
