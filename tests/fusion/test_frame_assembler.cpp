// Frame assembly: a scan waits for IMU up to its end; every sample goes to exactly one frame.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/frame_assembler.hpp>

namespace fire_livwo {
namespace {

LidarScan scan_at(double t, double span) {
  LidarScan s;
  s.t = t;
  for (int i = 0; i <= 10; ++i) {
    LidarPoint p;
    p.p_L = Eigen::Vector3f(1.0f, 0.0f, 0.0f);
    p.time_offset = static_cast<float>(span * i / 10.0);
    s.points.push_back(p);
  }
  return s;
}

ImuSample imu_at(double t) {
  ImuSample s;
  s.t = t;
  return s;
}

TEST(FrameAssembler, ScanWaitsForCoveringImu) {
  FrameAssembler a;
  LioFrame f;
  for (int k = 0; k <= 10; ++k) a.add(imu_at(0.01 * k));  // 0 .. 0.10 s
  a.add(scan_at(0.10, 0.1));                              // ends at 0.20 s
  EXPECT_FALSE(a.next(f));
  for (int k = 11; k <= 19; ++k) a.add(imu_at(0.01 * k));
  EXPECT_FALSE(a.next(f));  // 0.19 < 0.20
  a.add(imu_at(0.205));
  a.add(imu_at(0.215));
  ASSERT_TRUE(a.next(f));
  EXPECT_TRUE(f.imu_covers_end);
  EXPECT_NEAR(f.t_end, 0.20, 1e-6);
  EXPECT_EQ(f.imu.size(), 21u);  // 0 .. 0.19 and the first sample after the end
  EXPECT_DOUBLE_EQ(f.imu.back().t, 0.205);
  EXPECT_FALSE(a.next(f));
  a.add(scan_at(0.2, 0.1));
  a.finish();
  ASSERT_TRUE(a.next(f));  // released at the end of the stream, not covered
  EXPECT_FALSE(f.imu_covers_end);
  EXPECT_EQ(f.imu.size(), 1u);  // the 0.215 s sample
  EXPECT_EQ(a.stats().frames, 2u);
  EXPECT_EQ(a.stats().uncovered, 1u);
}

TEST(FrameAssembler, StalledImuReleasesScans) {
  FrameAssembler a(0.5);
  LioFrame f;
  a.add(imu_at(0.0));
  a.add(scan_at(0.0, 0.1));
  Measurement wheel = WheelTwist{};
  std::get<WheelTwist>(wheel).t = 0.5;
  a.add(std::move(wheel));
  EXPECT_FALSE(a.next(f));
  Measurement later = WheelTwist{};
  std::get<WheelTwist>(later).t = 0.7;
  a.add(std::move(later));
  ASSERT_TRUE(a.next(f));
  EXPECT_FALSE(f.imu_covers_end);
  EXPECT_EQ(a.stats().other, 2u);
  EXPECT_THROW(FrameAssembler(-1.0), std::invalid_argument);
}

TEST(FrameAssembler, EmptyScanEndsAtItsStart) {
  LidarScan s;
  s.t = 3.0;
  EXPECT_DOUBLE_EQ(FrameAssembler::scan_end(s), 3.0);
}

}  // namespace
}  // namespace fire_livwo
