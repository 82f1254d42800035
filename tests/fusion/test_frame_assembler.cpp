// Frame assembly: a scan waits for IMU up to its end; every sample goes to exactly one frame;
// radar scans, images and wheel twists join the frame whose (t_begin, t_end] holds their stamp.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/frame_assembler.hpp>

#include <cmath>
#include <limits>
#include <vector>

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
  EXPECT_EQ(a.stats().wheel_twists, 2u);
  ASSERT_EQ(f.wheel.size(), 1u);  // none within (0, 0.1]; the first one after the end
  EXPECT_DOUBLE_EQ(f.wheel[0].t, 0.5);
  EXPECT_THROW(FrameAssembler(-1.0), std::invalid_argument);
}

TEST(FrameAssembler, EmptyScanEndsAtItsStart) {
  LidarScan s;
  s.t = 3.0;
  EXPECT_DOUBLE_EQ(FrameAssembler::scan_end(s), 3.0);
}

RadarScan radar_at(double t) {
  RadarScan r;
  r.t = t;
  r.points.resize(3);
  return r;
}

Image image_at(double t) {
  Image im;
  im.t = t;
  im.width = 2;
  im.height = 2;
  im.data.assign(4, 7);
  return im;
}

WheelTwist wheel_at(double t) {
  WheelTwist w;
  w.t = t;
  w.v_W.x() = t;  // tells twists apart
  return w;
}

/// The stamps of a frame's radar scans, images or wheel twists.
template <typename T>
std::vector<double> stamps(const std::vector<T>& v) {
  std::vector<double> t;
  for (const auto& x : v) t.push_back(x.t);
  return t;
}

/// IMU at 100 Hz over [from, to] (scan_at(t, 0.1) ends a little after t + 0.1: float offsets).
void add_imu(FrameAssembler& a, double from, double to) {
  for (int k = static_cast<int>(std::lround(from * 100)); k <= std::lround(to * 100); ++k) {
    a.add(imu_at(0.01 * k));
  }
}

TEST(FrameAssembler, OtherSensorsJoinTheFrameHoldingTheirStamp) {
  FrameAssembler a;
  Frame f;
  // Two scans [0, 0.1] and [0.1, 0.2]; each scan arrives before the data measured during it.
  a.add(scan_at(0.0, 0.1));
  a.add(radar_at(0.0));  // at the first scan's start: before every frame
  a.add(wheel_at(0.02));
  a.add(radar_at(0.05));
  a.add(image_at(0.05));
  a.add(wheel_at(0.08));
  const double end1 = FrameAssembler::scan_end(scan_at(0.0, 0.1));
  const double end2 = FrameAssembler::scan_end(scan_at(0.1, 0.1));
  a.add(radar_at(end1));  // on the boundary: (t_begin, t_end] holds it in the first frame
  a.add(scan_at(0.1, 0.1));
  a.add(wheel_at(0.12));
  a.add(radar_at(0.15));
  a.add(image_at(end2));  // on the second boundary
  add_imu(a, 0.0, 0.11);

  ASSERT_TRUE(a.next(f));
  EXPECT_DOUBLE_EQ(f.t_begin, 0.0);  // the first frame starts at its scan
  EXPECT_DOUBLE_EQ(f.t_end, end1);
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.05, end1}));
  EXPECT_EQ(stamps(f.images), (std::vector<double>{0.05}));
  EXPECT_EQ(f.images[0].data.size(), 4u);
  // 0.02 and 0.08 in the window, then the first twist after t_end, for interpolation.
  EXPECT_EQ(stamps(f.wheel), (std::vector<double>{0.02, 0.08, 0.12}));
  EXPECT_DOUBLE_EQ(f.wheel.back().v_W.x(), 0.12);
  EXPECT_EQ(a.stats().before_first_frame, 1u);
  EXPECT_FALSE(a.next(f));  // the second scan still waits for IMU

  add_imu(a, 0.12, 0.21);
  ASSERT_TRUE(a.next(f));
  EXPECT_DOUBLE_EQ(f.t_begin, end1);  // the previous frame's t_end
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.15}));
  EXPECT_EQ(stamps(f.images), (std::vector<double>{end2}));
  EXPECT_EQ(stamps(f.wheel), (std::vector<double>{0.12}));  // no twist after its end yet
  EXPECT_EQ(a.stats().radar_scans, 4u);
  EXPECT_EQ(a.stats().images, 2u);
  EXPECT_EQ(a.stats().wheel_twists, 3u);
  EXPECT_EQ(a.stats().late_radar_scans + a.stats().late_images + a.stats().late_wheel_twists, 0u);
}

TEST(FrameAssembler, LateMessagesGoToTheNextFrameAndAreCounted) {
  FrameAssembler a;
  Frame f;
  a.add(scan_at(0.0, 0.1));
  add_imu(a, 0.0, 0.11);
  ASSERT_TRUE(a.next(f));
  EXPECT_TRUE(f.radar.empty());
  // Measured during the first frame, but it has left.
  a.add(radar_at(0.09));
  a.add(image_at(0.1));
  a.add(wheel_at(0.07));
  a.add(radar_at(0.13));  // on time for the second frame
  a.add(scan_at(0.1, 0.1));
  add_imu(a, 0.12, 0.21);
  ASSERT_TRUE(a.next(f));
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.09, 0.13}));
  EXPECT_EQ(stamps(f.images), (std::vector<double>{0.1}));
  EXPECT_EQ(stamps(f.wheel), (std::vector<double>{0.07}));
  EXPECT_EQ(a.stats().late_radar_scans, 1u);
  EXPECT_EQ(a.stats().late_images, 1u);
  EXPECT_EQ(a.stats().late_wheel_twists, 1u);
}

TEST(FrameAssembler, NonFiniteOrBackwardStampsAreDroppedAndCounted) {
  FrameAssembler a;
  Frame f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  a.add(scan_at(0.0, 0.1));
  a.add(radar_at(0.06));
  a.add(radar_at(nan));
  a.add(radar_at(0.04));  // before the previous radar scan
  a.add(image_at(inf));
  a.add(image_at(0.03));
  a.add(image_at(0.02));
  a.add(wheel_at(-inf));
  a.add(wheel_at(0.05));
  a.add(wheel_at(0.05));  // a repeated stamp is not backwards
  a.add(wheel_at(nan));
  add_imu(a, 0.0, 0.11);
  ASSERT_TRUE(a.next(f));
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.06}));
  EXPECT_EQ(stamps(f.images), (std::vector<double>{0.03}));
  EXPECT_EQ(stamps(f.wheel), (std::vector<double>{0.05, 0.05}));
  EXPECT_EQ(a.stats().dropped_radar_scans, 2u);
  EXPECT_EQ(a.stats().dropped_images, 2u);
  EXPECT_EQ(a.stats().dropped_wheel_twists, 2u);
  EXPECT_EQ(a.stats().radar_scans, 1u);
  EXPECT_EQ(a.stats().images, 1u);
  EXPECT_EQ(a.stats().wheel_twists, 2u);
}

TEST(FrameAssembler, NanScanTakesNoOtherSensorData) {
  FrameAssembler a;
  Frame f;
  a.add(radar_at(0.05));
  a.add(scan_at(std::numeric_limits<double>::quiet_NaN(), 0.1));
  ASSERT_TRUE(a.next(f));  // released at once
  EXPECT_TRUE(f.radar.empty());
  EXPECT_TRUE(f.wheel.empty());
  a.add(scan_at(0.0, 0.1));
  add_imu(a, 0.0, 0.11);
  ASSERT_TRUE(a.next(f));  // the first finite frame: its window starts at its scan
  EXPECT_DOUBLE_EQ(f.t_begin, 0.0);
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.05}));
}

TEST(FrameAssembler, MissingSensorsGiveEmptyListsAndAReusedFrameIsOverwritten) {
  FrameAssembler a;
  Frame f;
  a.add(scan_at(0.0, 0.1));
  a.add(radar_at(0.05));
  a.add(image_at(0.05));
  a.add(wheel_at(0.05));
  add_imu(a, 0.0, 0.11);
  ASSERT_TRUE(a.next(f));
  EXPECT_EQ(f.radar.size(), 1u);
  // Only IMU and LiDAR from here on: the same Frame object must not keep the old data.
  a.add(scan_at(0.1, 0.1));
  add_imu(a, 0.12, 0.21);
  ASSERT_TRUE(a.next(f));
  EXPECT_TRUE(f.radar.empty());
  EXPECT_TRUE(f.images.empty());
  EXPECT_TRUE(f.wheel.empty());
  EXPECT_TRUE(f.imu_covers_end);

  // Without LiDAR, radar data waits (no frame) and is released with the next scan.
  FrameAssembler b;
  for (int k = 1; k <= 5; ++k) b.add(radar_at(0.1 * k));
  EXPECT_FALSE(b.next(f));
  EXPECT_EQ(b.pending_scans(), 0u);
  b.add(scan_at(0.35, 0.1));
  b.finish();
  ASSERT_TRUE(b.next(f));
  EXPECT_FALSE(f.imu_covers_end);  // no IMU at all
  EXPECT_TRUE(f.imu.empty());
  EXPECT_EQ(stamps(f.radar), (std::vector<double>{0.4}));
  EXPECT_EQ(b.stats().before_first_frame, 3u);  // 0.1, 0.2 and 0.3 precede the first scan
}

TEST(FrameAssembler, MeasurementVariantDispatchesToEverySensor) {
  FrameAssembler a;
  Frame f;
  a.add(Measurement(scan_at(0.0, 0.1)));
  a.add(Measurement(radar_at(0.03)));
  a.add(Measurement(image_at(0.04)));
  a.add(Measurement(wheel_at(0.05)));
  for (int k = 0; k <= 11; ++k) a.add(Measurement(imu_at(0.01 * k)));
  ASSERT_TRUE(a.next(f));
  EXPECT_EQ(f.imu.size(), 12u);
  EXPECT_EQ(f.radar.size(), 1u);
  EXPECT_EQ(f.images.size(), 1u);
  EXPECT_EQ(f.wheel.size(), 1u);
  EXPECT_EQ(a.stats().scans, 1u);
  EXPECT_EQ(a.stats().imu_samples, 12u);
}

}  // namespace
}  // namespace fire_livwo

namespace fire_livwo {
namespace {

TEST(FrameAssembler, RadarClockMakesOneFramePerRadarScan) {
  FrameAssembler a(1.0, FrameClock::kRadar);
  for (int k = 0; k <= 40; ++k) a.add(imu_at(0.01 * k));  // 0 .. 0.40 s
  a.add(scan_at(0.05, 0.1));                              // a LiDAR scan: not a frame here
  a.add(radar_at(0.10));
  a.add(radar_at(0.20));
  a.add(radar_at(0.20));  // same stamp: joins the 0.20 frame
  a.add(radar_at(0.15));  // before the previous one: dropped
  a.add(radar_at(0.30));
  Frame f;
  std::vector<Frame> frames;
  while (a.next(f)) frames.push_back(f);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_DOUBLE_EQ(frames[0].t_end, 0.10);
  ASSERT_EQ(frames[0].radar.size(), 1u);  // the first frame holds its own scan
  EXPECT_DOUBLE_EQ(frames[0].scan.t, 0.10);
  EXPECT_TRUE(frames[0].scan.points.empty());
  EXPECT_TRUE(frames[0].imu_covers_end);
  EXPECT_DOUBLE_EQ(frames[1].t_begin, 0.10);
  EXPECT_DOUBLE_EQ(frames[1].t_end, 0.20);
  EXPECT_EQ(frames[1].radar.size(), 2u);
  EXPECT_EQ(frames[2].radar.size(), 1u);
  EXPECT_DOUBLE_EQ(frames[2].radar[0].t, 0.30);
  EXPECT_EQ(a.stats().ignored_lidar_scans, 1u);
  EXPECT_EQ(a.stats().dropped_radar_scans, 1u);
  EXPECT_EQ(a.stats().scans, 3u);
  EXPECT_EQ(a.stats().before_first_frame, 0u);
  EXPECT_EQ(a.clock(), FrameClock::kRadar);
}

TEST(FrameAssembler, RadarClockWaitsForTheImu) {
  FrameAssembler a(1.0, FrameClock::kRadar);
  a.add(imu_at(0.0));
  a.add(radar_at(0.10));
  Frame f;
  EXPECT_FALSE(a.next(f));  // no IMU at or after 0.10 yet
  a.add(imu_at(0.11));
  ASSERT_TRUE(a.next(f));
  EXPECT_EQ(f.imu.size(), 2u);
}

}  // namespace
}  // namespace fire_livwo
