// The tracking / degraded / lost state machine alone.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/tracking_monitor.hpp>

namespace fire_livwo {
namespace {

FrameVerdict good(bool degenerate = false) { return FrameVerdict{true, degenerate, false, ""}; }
FrameVerdict bad() { return FrameVerdict{false, false, false, "too-few-matches"}; }

TEST(TrackingMonitor, LostAfterKBadFramesAndRecoversAfterM) {
  TrackingConfig c;
  c.lost_after_frames = 5;
  c.recover_after_frames = 3;
  TrackingMonitor m(c);
  EXPECT_EQ(m.update(good()), TrackingState::kTracking);
  for (int i = 0; i < 4; ++i) EXPECT_NE(m.update(bad()), TrackingState::kLost);
  EXPECT_EQ(m.update(bad()), TrackingState::kLost);
  EXPECT_TRUE(m.entered_lost());
  EXPECT_NE(m.lost_reason().find("5 frames"), std::string::npos);
  EXPECT_NE(m.lost_reason().find("too-few-matches"), std::string::npos);
  EXPECT_EQ(m.update(good()), TrackingState::kLost);
  EXPECT_FALSE(m.entered_lost());
  EXPECT_EQ(m.update(good()), TrackingState::kLost);
  EXPECT_EQ(m.update(good(true)), TrackingState::kDegraded);
  EXPECT_EQ(m.times_lost(), 1);
  EXPECT_EQ(m.recoveries(), 1);
}

TEST(TrackingMonitor, AnIsolatedBadFrameKeepsTheState) {
  TrackingMonitor m;
  m.update(good(true));
  EXPECT_EQ(m.update(bad()), TrackingState::kDegraded);
  EXPECT_EQ(m.update(good()), TrackingState::kTracking);
}

TEST(TrackingMonitor, DivergenceIsLostAtOnceAndBlocksRecovery) {
  TrackingMonitor m;
  EXPECT_EQ(m.update(FrameVerdict{true, false, true, ""}), TrackingState::kLost);
  EXPECT_NE(m.lost_reason().find("diverged"), std::string::npos);
  for (int i = 0; i < 10; ++i)
    EXPECT_EQ(m.update(FrameVerdict{true, false, true, ""}), TrackingState::kLost);
}

TEST(TrackingMonitor, ConfigErrorsNameTheKey) {
  TrackingConfig c;
  c.lost_after_frames = 0;
  try {
    TrackingMonitor m(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lost_after_frames = 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace fire_livwo
