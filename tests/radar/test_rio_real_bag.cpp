// The radar–inertial odometry (RioOdometry: IMU + Doppler + radar geometry) through the whole
// real TI mmWave radar + IMU bag (../shared/data/real/ti_mmwave_radar_imu, 40 s handheld, no
// ground truth), configured as `fire_livwo run --mode rio --radar-config
// config/radar/ti_mmwave_rospkg.yaml` does: it never diverges (speed below 3 m/s, covariance
// finite and positive definite at every frame, never lost), its Doppler NIS stays inside the
// 95 % bound on at least 90 % of the moving scans, and it comes to rest when the platform does.
#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/radar_odometry.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/io/radar_config_io.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include <filesystem>
#include <iostream>
#include <string>
#include <variant>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

const std::string kDir = std::string(FIRE_LIVWO_SHARED_DIR) + "/data/real/ti_mmwave_radar_imu";
const std::string kBag = kDir + "/demo_ti_mmwave_rospkg_format.bag";
const std::string kConfig =
    std::string(FIRE_LIVWO_SOURCE_DIR) + "/config/radar/ti_mmwave_rospkg.yaml";

constexpr double kChi2Dof3P95 = 7.814727903251178;

TEST(RioRealBag, RunsTheWholeBagConsistently) {
  if (!std::filesystem::exists(kBag)) GTEST_SKIP() << "no " << kBag;
  const RadarConfig rc = load_radar_config(kConfig);
  ASSERT_TRUE(rc.has_extrinsic);
  LioConfig c;
  c.imu_noise = rc.imu;
  c.radar.filter = rc.filter;
  c.radar.ego_velocity = rc.ego_velocity;
  c.radar.use_power = !rc.fields.power.empty();
  c.radar.doppler_sigma_mps = rc.doppler_sigma_mps;
  c.radar.time_offset_s = rc.time_offset_s;
  c.policy.mode = FusionMode::kRio;
  RioOdometry odo(c, RadarMounting{rc.T_I_R.linear(), rc.T_I_R.translation()});

  RadarBagReader reader(kBag, rc.bag);
  FrameAssembler assembler(1.0, FrameClock::kRadar);
  Frame frame;
  std::size_t frames = 0, lost = 0, not_pd = 0, moving = 0, moving_in_bound = 0;
  double max_speed = 0.0, first_t = 0.0, last_t = 0.0, last_speed = 0.0;
  const auto process = [&] {
    while (assembler.next(frame)) {
      const auto r = odo.process(frame);
      if (!odo.initialised() || r.status == LioStatus::kInitialising) continue;
      if (frames++ == 0) first_t = r.t;
      last_t = r.t;
      last_speed = r.state.get<nav::v_G>().norm();
      max_speed = std::max(max_speed, last_speed);
      if (r.tracking == TrackingState::kLost) ++lost;
      const Eigen::LLT<NavState::Covariance> llt(r.covariance);
      if (!r.covariance.allFinite() || llt.info() != Eigen::Success) ++not_pd;
      for (const auto& s : odo.doppler().last_nis()) {
        if (s.zero_velocity) continue;
        ++moving;
        moving_in_bound += s.nis <= kChi2Dof3P95 ? 1 : 0;
      }
    }
  };
  RadarBagItem item;
  RadarScan scan;
  while (reader.next(item)) {
    if (const auto* imu = std::get_if<ImuSample>(&item)) {
      assembler.add(*imu);
    } else {
      decode_radar_cloud(std::get<PointCloudMessage>(item), rc.fields, scan);
      assembler.add(scan);
    }
    process();
  }
  assembler.finish();
  process();

  const double in_bound = static_cast<double>(moving_in_bound) / static_cast<double>(moving);
  std::cout << "[ figures  ] " << frames << " frames over " << last_t - first_t << " s, max speed "
            << max_speed << " m/s, Doppler NIS inside chi2(3, 95%) on " << 100.0 * in_bound
            << " % of " << moving << " moving scans, radar geometry on "
            << odo.radar_points().stats().frames_used << " frames\n";
  EXPECT_GE(frames, 400u);
  EXPECT_GT(last_t - first_t, 39.0);
  EXPECT_EQ(lost, 0u);
  EXPECT_EQ(not_pd, 0u);
  EXPECT_LT(max_speed, 3.0);
  EXPECT_GE(moving, 180u);
  EXPECT_GE(in_bound, 0.90);
  EXPECT_LT(last_speed, 0.05);  // at rest for the last 7 s
  EXPECT_EQ(odo.doppler().stats().scans_without_ego, 0u);
}

}  // namespace
}  // namespace fire_livwo
