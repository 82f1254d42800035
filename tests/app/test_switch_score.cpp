// The switch scores of `fire_livwo run` (src/app/switch_score.cpp) on synthetic runs and truths
// with hand-placed boundaries: D_V against the true transmittance, D_G against the ideal
// geometry's eq. (21), each through the policy's threshold and hysteresis band.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "switch_score.hpp"

namespace fire_livwo::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// 0.1 m per frame and per truth sample over 0–100 m (t = s).
struct Synthetic {
  FigureRun run;
  std::vector<ConditionSample> truth;
};

/// A frame and a truth sample at every s, each filled in by its function (t = s set before).
template <typename FrameFn, typename TruthFn>
Synthetic sweep(FrameFn&& frame, TruthFn&& sample) {
  Synthetic x;
  for (int i = 0; i <= 1000; ++i) {
    const double s = 0.1 * i;
    FigureFrame f;
    f.t = f.s = s;
    frame(s, f);
    x.run.frames.push_back(f);
    ConditionSample c;
    c.t = c.s = s;
    sample(s, c);
    x.truth.push_back(c);
  }
  return x;
}

/// Truth degraded on [on_true, off_true), the detector's flag on [on_det, off_det).
Synthetic geometric(double on_true, double off_true, double on_det, double off_det) {
  return sweep(
      [&](double s, FigureFrame& f) {
        f.o_g = 50.0;
        f.o_g_threshold = 130.0;
        f.d_g = (s >= on_det && s < off_det) ? 1 : 0;
      },
      [&](double s, ConditionSample& c) {
        // Inside: far above the threshold; just outside, in the hysteresis band (still
        // degenerate until it falls below 130·0.8 = 104); clearly conditioned further out.
        c.ideal_s_p = (s >= on_true && s < off_true)          ? 5000.0
                      : (s >= off_true && s < off_true + 2.0) ? 110.0
                                                              : 20.0;
        c.ideal_s_r = 60.0;
      });
}

TEST(SwitchScore, GeometricBoundariesAgainstTheIdealScoresThroughTheBand) {
  // Truth: ≥ 130 from 30 m, in the band (110) to 62 m, below it after: degenerate 30–62 m.
  const Synthetic x = geometric(30.0, 60.0, 31.5, 66.0);
  const auto score = geometric_boundary_score(x.run, x.truth, 0.2);
  ASSERT_TRUE(score.has_value());
  ASSERT_EQ(score->truth.size(), 1u);
  EXPECT_NEAR(score->truth[0].s_start, 30.0, 0.11);
  EXPECT_NEAR(score->truth[0].s_end, 62.0, 0.11);
  ASSERT_EQ(score->boundaries.size(), 2u);
  EXPECT_NEAR(score->boundaries[0].offset_m, 1.5, 0.11);
  EXPECT_TRUE(score->boundaries[0].within);
  EXPECT_NEAR(score->boundaries[1].offset_m, 4.0, 0.11);
  EXPECT_FALSE(score->boundaries[1].within);  // 4 m late: beyond ±3 m
  EXPECT_EQ(score->within, 1);
  EXPECT_EQ(score->spurious, 1);  // the late leave is near no true leave
  EXPECT_FALSE(score->met());
  // On time at both ends: met.
  const auto good = geometric_boundary_score(geometric(30.0, 60.0, 29.0, 63.0).run, x.truth, 0.2);
  ASSERT_TRUE(good.has_value());
  EXPECT_TRUE(good->met());
}

TEST(SwitchScore, GeometricScoreNeedsIdealScoresAndAnOgThreshold) {
  Synthetic x = geometric(30.0, 60.0, 30.0, 60.0);
  EXPECT_TRUE(geometric_boundary_score(x.run, x.truth, 0.2).has_value());
  // An older conditions.csv (no ideal scores): no truth, no score.
  std::vector<ConditionSample> old = x.truth;
  for (ConditionSample& c : old) c.ideal_s_p = c.ideal_s_r = kNaN;
  EXPECT_FALSE(geometric_boundary_score(x.run, old, 0.2).has_value());
  // A run that never evaluated O_G (e.g. no geometric channel): no score.
  FigureRun blind = x.run;
  for (FigureFrame& f : blind.frames) f.o_g = kNaN;
  EXPECT_FALSE(geometric_boundary_score(blind, x.truth, 0.2).has_value());
  EXPECT_FALSE(geometric_boundary_score(x.run, {}, 0.2).has_value());
}

TEST(SwitchScore, VisualBoundariesAgainstTheTrueTransmittance) {
  // True transmittance 0.9, 0.2 on 20–40 m, 0.45 (inside the band 0.4–0.48) to 45 m; D_V on
  // 21–47 m and once more, spuriously, at 70–72 m.
  const Synthetic x = sweep(
      [](double s, FigureFrame& f) {
        f.o_v = 0.5;
        f.d_v = ((s >= 21.0 && s < 47.0) || (s >= 70.0 && s < 72.0)) ? 1 : 0;
      },
      [](double s, ConditionSample& c) {
        c.camera_mean_transmittance = (s >= 20.0 && s < 40.0)   ? 0.2
                                      : (s >= 40.0 && s < 45.0) ? 0.45
                                                                : 0.9;
      });
  const auto score = visual_boundary_score(x.run, x.truth, 0.4, 0.2);
  ASSERT_TRUE(score.has_value());
  ASSERT_EQ(score->boundaries.size(), 2u);
  EXPECT_NEAR(score->boundaries[0].offset_m, 1.0, 0.11);  // on at 21 for 20
  EXPECT_NEAR(score->boundaries[1].offset_m, 2.0, 0.11);  // off at 47 for 45
  EXPECT_EQ(score->within, 2);
  EXPECT_EQ(score->spurious, 2);  // the episode at 70–72 m: its enter and its leave
  EXPECT_FALSE(score->met());
}

}  // namespace
}  // namespace fire_livwo::app
