// Undistortion + iterated update recover a known pose on a synthetic static scene while the
// platform accelerates into a turn; leaving the motion distortion in the data does much worse.
#include <gtest/gtest.h>

#include <cstdio>

#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>

#include "fusion/synthetic_scene.hpp"

namespace fire_livwo {
namespace {

struct PoseError {
  double position_m = 0.0;
  double rotation_deg = 0.0;
  int ok_frames = 0;
  int frames = 0;
};

PoseError run_synthetic(bool stamp_offsets) {
  const test::Scene scene;
  const test::Motion motion;
  const Pose T_I_L{so3::Exp(Eigen::Vector3d(0.02, -0.01, 0.03)), Eigen::Vector3d(0.1, 0.02, 0.05)};
  LioConfig config;
  config.lidar.downsample_voxel_m = 0.2;
  config.lidar.max_update_points = 1500;
  LioOdometry lio(config, T_I_L);
  lio.set_initial_pose(motion.pose(0.0));
  FrameAssembler assembler;
  const double imu_rate = 400.0, scan_period = 0.1, t_final = 3.0;
  long k_imu = 0, k_scan = 0;
  PoseError err;
  LioFrame frame;
  LioFrameResult last;
  while (true) {  // merge both streams in stamp order
    const double t_imu = static_cast<double>(k_imu) / imu_rate;
    const double t_scan = static_cast<double>(k_scan) * scan_period;
    if (t_imu > t_final && t_scan + scan_period > t_final) break;
    if (t_imu <= t_scan || t_scan + scan_period > t_final) {
      assembler.add(motion.imu(t_imu));
      ++k_imu;
    } else {
      assembler.add(
          test::synthetic_scan(scene, motion, T_I_L, t_scan, 4000, scan_period, stamp_offsets));
      ++k_scan;
    }
    while (assembler.next(frame)) {
      const LioFrameResult r = lio.process(frame);
      ++err.frames;
      err.ok_frames += r.status == LioStatus::kOk;
      if (r.has_pose()) last = r;
    }
  }
  const Pose truth = motion.pose(last.t);
  err.position_m = (last.T_G_I.p - truth.p).norm();
  err.rotation_deg = so3::Log(Mat3d(truth.R.transpose() * last.T_G_I.R)).norm() * 180.0 / M_PI;
  std::printf("offsets %d: t %.2f s, %d/%d frames ok, error %.4f m, %.4f deg\n", stamp_offsets,
              last.t, err.ok_frames, err.frames, err.position_m, err.rotation_deg);
  return err;
}

TEST(LioSynthetic, UndistortionAndUpdateRecoverKnownPose) {
  const PoseError undistorted = run_synthetic(true);
  EXPECT_GE(undistorted.ok_frames, undistorted.frames - 12);  // all but the static window
  EXPECT_LT(undistorted.position_m, 0.01);
  EXPECT_LT(undistorted.rotation_deg, 0.1);

  const PoseError distorted = run_synthetic(false);
  EXPECT_GT(distorted.position_m + 0.05 * distorted.rotation_deg,
            3.0 * (undistorted.position_m + 0.05 * undistorted.rotation_deg));
}

}  // namespace
}  // namespace fire_livwo

namespace fire_livwo {
namespace {

// min_intensity drops weak echoes and counts them; a scan left empty gives no update.
TEST(LioSynthetic, IntensityFloorDropsAndCounts) {
  const test::Scene scene;
  const test::Motion motion;
  LioConfig config;
  config.lidar.min_intensity = 1.0;  // the synthetic scans carry intensity 0
  LioOdometry lio(config, Pose{});
  FrameAssembler assembler;
  for (int k = 0; k <= 400; ++k) assembler.add(motion.imu(k / 400.0));
  assembler.add(test::synthetic_scan(scene, motion, Pose{}, 0.6, 500, 0.1));
  LioFrame frame;
  ASSERT_TRUE(assembler.next(frame));
  const LioFrameResult r = lio.process(frame);
  EXPECT_EQ(r.status, LioStatus::kNoUpdate);
  EXPECT_EQ(r.reason, LioNoUpdateReason::kEmptyScan);
  EXPECT_GT(r.counts.points_in, 0u);
  EXPECT_EQ(r.counts.dropped_intensity, r.counts.points_in);
  EXPECT_FALSE(lio.map().stats().points > 0);
}

}  // namespace
}  // namespace fire_livwo
