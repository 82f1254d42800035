// Bad input never crashes LIO nor corrupts its state: empty, NaN-only, too sparse scans and
// scans with zero-range points; scans going back in time; IMU samples going back in time, an
// IMU gap, a scan the IMU does not cover. The clip still ends within its drift bound.
#include <gtest/gtest.h>

#include <limits>

#include "fusion/lio_test_utils.hpp"

namespace fire_livwo {
namespace {

constexpr std::size_t kEmpty = 100, kNan = 110, kSparse = 120, kMixed = 130, kBackwards = 140,
                      kImuBack = 150, kImuGap = 160, kUncovered = 170;

TEST(LioBadInput, RejectedFramesLeaveTheStateSound) {
  const Scenario sc = load_scenario_file(test::clip_path());
  std::size_t mixed_nan = 0, mixed_zero = 0;
  const test::ClipRun run =
      test::run_clip(sc, test::config_for(sc), [&](std::size_t i, LioFrame& f) {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        if (i == kEmpty) f.scan.points.clear();
        if (i == kNan) {
          for (auto& p : f.scan.points) p.p_L.x() = nan;
        }
        if (i == kSparse) f.scan.points.resize(10);
        if (i == kMixed) {
          for (std::size_t k = 0; k < f.scan.points.size(); k += 7, ++mixed_nan) {
            f.scan.points[k].p_L.y() = nan;
          }
          for (std::size_t k = 3; k < f.scan.points.size(); k += 7, ++mixed_zero) {
            f.scan.points[k].p_L.setZero();
          }
        }
        if (i == kBackwards) {  // a scan from 2 s ago
          f.scan.t -= 2.0;
          f.t_end -= 2.0;
        }
        if (i == kImuBack) {  // a sample whose stamp goes back in time
          ImuSample s = f.imu.front();
          s.t -= 0.5;
          f.imu.insert(f.imu.begin() + 2, s);
        }
        if (i == kImuGap) {  // a 0.1 s IMU dropout in the middle of the frame
          f.imu.erase(
              f.imu.begin() + 1,
              f.imu.begin() + 1 +
                  std::min<std::ptrdiff_t>(20, static_cast<std::ptrdiff_t>(f.imu.size()) - 2));
        }
        if (i == kUncovered) f.imu_covers_end = false;
      });
  ASSERT_GT(run.frames.size(), kUncovered + 10);
  const auto& fr = run.frames;

  EXPECT_EQ(fr[kEmpty].status, LioStatus::kNoUpdate);
  EXPECT_EQ(fr[kEmpty].reason, LioNoUpdateReason::kEmptyScan);
  EXPECT_EQ(fr[kEmpty].counts.points_in, 0u);

  EXPECT_EQ(fr[kNan].status, LioStatus::kNoUpdate);
  EXPECT_EQ(fr[kNan].reason, LioNoUpdateReason::kEmptyScan);
  EXPECT_GT(fr[kNan].counts.points_in, 0u);
  EXPECT_EQ(fr[kNan].counts.dropped_non_finite, fr[kNan].counts.points_in);

  EXPECT_EQ(fr[kSparse].status, LioStatus::kNoUpdate);
  EXPECT_EQ(fr[kSparse].reason, LioNoUpdateReason::kTooSparse);

  EXPECT_EQ(fr[kMixed].status, LioStatus::kOk);
  EXPECT_GE(fr[kMixed].counts.dropped_non_finite, mixed_nan);
  EXPECT_GE(fr[kMixed].counts.dropped_range, mixed_zero);

  // Refused frames change nothing, not even the filter time.
  for (const std::size_t i : {kBackwards, kUncovered}) {
    EXPECT_EQ(fr[i].status, LioStatus::kNoUpdate) << i;
    EXPECT_EQ(fr[i].t, fr[i - 1].t) << i;
    EXPECT_EQ(fr[i].state.minus(fr[i - 1].state).norm(), 0.0) << i;
    EXPECT_EQ((fr[i].covariance - fr[i - 1].covariance).norm(), 0.0) << i;
  }
  EXPECT_EQ(fr[kBackwards].reason, LioNoUpdateReason::kStampBackwards);
  EXPECT_EQ(fr[kUncovered].reason, LioNoUpdateReason::kImuMissing);

  EXPECT_EQ(fr[kImuBack].status, LioStatus::kOk);
  EXPECT_EQ(fr[kImuBack].imu_rejected, 1);
  EXPECT_EQ(fr[kImuGap].status, LioStatus::kOk);
  EXPECT_TRUE(fr[kImuGap].imu_gap);

  // Predicted-only frames grow the covariance; the next LiDAR update shrinks it again.
  const auto pos_var = [](const LioFrameResult& r) {
    return r.covariance.block<3, 3>(3, 3).trace();
  };
  EXPECT_GT(pos_var(fr[kEmpty]), pos_var(fr[kEmpty - 1]));
  for (const LioFrameResult& r : fr) {
    EXPECT_TRUE(r.state.all_finite());
    EXPECT_TRUE(r.covariance.allFinite());
  }
  EXPECT_LT(run.metrics.drift_pct, 0.5);
  EXPECT_LT(run.metrics.avg_err_m, 0.10);
}

TEST(LioBadInput, ConfigErrorsNameKeyAndValue) {
  LioConfig c;
  c.lidar.downsample_voxel_m = -1.0;
  try {
    c.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LidarChannelConfig.downsample_voxel_m = -1"),
              std::string::npos)
        << e.what();
  }
  LioConfig d;
  d.map.voxel_size_m = 0.0;
  EXPECT_THROW(LioOdometry(d, Pose{}), std::invalid_argument);
  LioConfig e;
  e.lidar.max_range_m = e.lidar.min_range_m;
  EXPECT_THROW(e.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace fire_livwo
