// ModePolicy alone: fixed modes, the adaptive switching of §V-C-3, and no chattering at a noisy
// boundary.
#include <gtest/gtest.h>

#include <random>

#include <fire_livwo/fusion/mode_policy.hpp>

namespace fire_livwo {
namespace {

TEST(ModePolicy, FixedModesIgnoreTheDetectors) {
  ModePolicy lio{ModePolicyConfig{}};
  ObservabilityReadings r;
  r.o_g_threshold = 40.0;
  r.o_g = 1e6;
  r.o_v = 0.0;
  for (int i = 0; i < 20; ++i) {
    const ModeDecision d = lio.decide(r);
    EXPECT_EQ(d.mode, FusionMode::kLio);
    EXPECT_EQ(d.weights[ChannelKind::kLidar], 1.0);
    EXPECT_EQ(d.weights[ChannelKind::kWheel], 0.0);
    EXPECT_EQ(d.weights[ChannelKind::kCamera], 0.0);
  }
  EXPECT_TRUE(lio.decide(r).geometric_degenerate);  // still reported
}

/// The paper's adaptive policy (the radar only while D_V = 1) without hysteresis (one frame sets or
/// clears a flag).
ModePolicyConfig immediate_adaptive(bool switch_on_visual) {
  ModePolicyConfig c;
  c.mode = FusionMode::kAdaptive;
  c.switch_on_visual = switch_on_visual;
  c.radar_always = false;
  c.enter_frames = 1;
  c.leave_frames = 1;
  return c;
}

TEST(ModePolicy, AdaptiveFollowsThePaper) {
  EXPECT_TRUE(ModePolicyConfig{}.switch_on_visual);           // the default
  EXPECT_EQ(ModePolicyConfig{}.camera_weight_degraded, 0.0);  // "disable visual updates"
  ModePolicy p(immediate_adaptive(true));
  ObservabilityReadings r;
  r.o_g_threshold = 40.0;
  r.o_v = 0.9;
  r.o_g = 5.0;
  EXPECT_EQ(p.decide(r).mode, FusionMode::kLiv);
  r.o_v = 0.1;
  ModeDecision d = p.decide(r);
  EXPECT_EQ(d.mode, FusionMode::kLivr);
  EXPECT_TRUE(d.switched);
  EXPECT_EQ(d.weights[ChannelKind::kDoppler], 1.0);
  EXPECT_LT(d.weights[ChannelKind::kCamera], 1.0);
  r.o_g = 100.0;
  EXPECT_EQ(p.decide(r).mode, FusionMode::kLivrw);
  r.o_v = 0.9;
  EXPECT_EQ(p.decide(r).mode, FusionMode::kLivw);
}

TEST(ModePolicy, WithoutVisualSwitchingDvIsReportedButTheModeFollowsDgOnly) {
  ModePolicy p(immediate_adaptive(false));
  ObservabilityReadings r;
  r.o_g_threshold = 40.0;
  r.o_g = 5.0;
  r.o_v = 0.1;
  ModeDecision d = p.decide(r);
  EXPECT_TRUE(d.visual_degenerate);
  EXPECT_EQ(d.mode, FusionMode::kLiv);
  EXPECT_EQ(d.weights[ChannelKind::kCamera], 1.0);
  EXPECT_EQ(d.weights[ChannelKind::kDoppler], 0.0);
  r.o_g = 100.0;
  d = p.decide(r);
  EXPECT_TRUE(d.visual_degenerate);
  EXPECT_EQ(d.mode, FusionMode::kLivw);
}

TEST(ModePolicy, RadarAlwaysKeepsTheRadarOnInEveryAdaptiveMode) {
  EXPECT_TRUE(ModePolicyConfig{}.radar_always);  // the default (false: the paper's switching)
  ModePolicyConfig c = immediate_adaptive(true);
  c.radar_always = true;
  ModePolicy p(c);
  ObservabilityReadings r;
  r.o_g_threshold = 40.0;
  const struct {
    double o_v, o_g;
    FusionMode mode;
    double camera, wheel;
  } cases[] = {{0.9, 5.0, FusionMode::kLiv, 1.0, 0.0},
               {0.1, 5.0, FusionMode::kLivr, 0.0, 0.0},
               {0.1, 100.0, FusionMode::kLivrw, 0.0, 1.0},
               {0.9, 100.0, FusionMode::kLivw, 1.0, 1.0}};
  for (const auto& k : cases) {
    r.o_v = k.o_v, r.o_g = k.o_g;
    const ModeDecision d = p.decide(r);
    EXPECT_EQ(d.mode, k.mode) << "O_V " << k.o_v << ", O_G " << k.o_g;
    EXPECT_EQ(d.weights[ChannelKind::kRadar], 1.0) << to_string(d.mode);
    EXPECT_EQ(d.weights[ChannelKind::kDoppler], 1.0) << to_string(d.mode);
    EXPECT_EQ(d.weights[ChannelKind::kCamera], k.camera) << to_string(d.mode);
    EXPECT_EQ(d.weights[ChannelKind::kWheel], k.wheel) << to_string(d.mode);
  }
  // A fixed mode is not touched by the option.
  c.mode = FusionMode::kLiv;
  ModePolicy fixed(c);
  EXPECT_EQ(fixed.decide(r).weights[ChannelKind::kDoppler], 0.0);
}

TEST(ModePolicy, NoChatteringAtANoisyBoundary) {
  ModePolicyConfig c;
  c.mode = FusionMode::kAdaptive;
  ModePolicy p(c);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);  // O_G jitters ±3 around the threshold 40
  int switches = 0;
  for (int i = 0; i < 1000; ++i) {
    ObservabilityReadings r;
    r.o_g_threshold = 40.0;
    r.o_v = 0.9;
    r.o_g = 40.0 + noise(rng);
    switches += p.decide(r).switched ? 1 : 0;
  }
  EXPECT_LE(switches, 1);  // set once, never cleared inside the hysteresis band
  // Without hysteresis and with single-frame counts the same signal chatters.
  c.hysteresis = 0.0;
  c.enter_frames = 1;
  c.leave_frames = 1;
  ModePolicy q(c);
  std::mt19937 rng2(7);
  int raw = 0;
  for (int i = 0; i < 1000; ++i) {
    ObservabilityReadings r;
    r.o_g_threshold = 40.0;
    r.o_v = 0.9;
    r.o_g = 40.0 + noise(rng2);
    raw += q.decide(r).switched ? 1 : 0;
  }
  EXPECT_GT(raw, 100);
}

TEST(ModePolicy, MissingReadingsHoldTheFlags) {
  ModePolicyConfig c;
  c.mode = FusionMode::kAdaptive;
  c.enter_frames = 1;
  ModePolicy p(c);
  ObservabilityReadings r;
  r.o_g_threshold = 40.0;
  r.o_g = 100.0;
  EXPECT_TRUE(p.decide(r).geometric_degenerate);
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(p.decide(ObservabilityReadings{}).geometric_degenerate);
}

TEST(ModePolicy, NamesRoundTripAndBadNamesAreRefused) {
  for (FusionMode m :
       {FusionMode::kLio, FusionMode::kLiv, FusionMode::kLivr, FusionMode::kLivw,
        FusionMode::kLivrw, FusionMode::kRio, FusionMode::kAll, FusionMode::kAdaptive}) {
    EXPECT_EQ(parse_fusion_mode(to_string(m)), m);
  }
  EXPECT_EQ(parse_fusion_mode("liv"), FusionMode::kLiv);
  try {
    parse_fusion_mode("lvio");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lvio'"), std::string::npos);
  }
  ModePolicyConfig c;
  c.o_v_threshold = 1.5;
  EXPECT_THROW(ModePolicy{c}, std::invalid_argument);
}

}  // namespace
}  // namespace fire_livwo
