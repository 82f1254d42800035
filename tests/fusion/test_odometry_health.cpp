// Tracking health and consistency on the simulated clip: the odometry notices when the scans stop
// explaining the map, stops writing the map while lost, recovers, and its position covariance
// covers its error (NEES).
#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Cholesky>
#include <random>

#include <fire_livwo/eval/interpolate.hpp>

#include "fusion/lio_test_utils.hpp"

namespace fire_livwo {
namespace {

/// Runs the odometry over the clip; `tamper(i, frame)` alters frames, `observe(i, result, odo)`
/// sees every result with the odometry.
template <class Tamper, class Observe>
void run_observed(const Scenario& sc, const LioConfig& config, Tamper&& tamper, Observe&& observe) {
  SimulatorOptions opt;
  opt.radar = false;
  opt.camera = false;
  opt.wheel = false;
  Simulator sim(sc, opt);
  LioOdometry lio(config, test::pose_of(sc.calibration.T_I_L));
  const TrajectoryState x0 = sim.trajectory().at(0.0);
  lio.set_initial_pose(Pose{x0.R_G_I, x0.p_G_I});
  FrameAssembler assembler;
  Measurement m;
  LioFrame frame;
  std::size_t index = 0;
  const auto drain = [&] {
    while (assembler.next(frame)) {
      tamper(index, frame);
      const LioFrameResult r = lio.process(frame);
      observe(index, r, lio, sim);
      ++index;
    }
  };
  while (sim.next(m)) {
    assembler.add(std::move(m));
    drain();
  }
  assembler.finish();
  drain();
}

constexpr std::size_t kGarbageBegin = 150, kGarbageEnd = 185;

TEST(OdometryHealth, LostWhileScansContradictTheMapNoMapWritesThenRecovers) {
  const Scenario sc = load_scenario_file(test::clip_path());
  LioConfig config = test::config_for(sc);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-8.0f, 8.0f);
  std::size_t lost_frames = 0, lost_writes = 0, points_while_lost_changed = 0;
  std::size_t points_before = 0;
  bool was_lost = false;
  int entered_lost_at = -1;
  std::size_t recovered_run = 0, longest_recovered_run = 0;  // non-lost frames after the garbage
  run_observed(
      sc, config,
      [&](std::size_t i, LioFrame& f) {
        if (i < kGarbageBegin || i >= kGarbageEnd) return;
        for (LidarPoint& p : f.scan.points) p.p_L = Eigen::Vector3f(u(rng), u(rng), u(rng));
      },
      [&](std::size_t i, const LioFrameResult& r, const LioOdometry& lio, const Simulator&) {
        const std::size_t points = lio.map().stats().points;
        if (r.tracking == TrackingState::kLost) {
          ++lost_frames;
          if (entered_lost_at < 0) entered_lost_at = static_cast<int>(i);
          lost_writes += r.map_written ? 1 : 0;
          if (was_lost && points != points_before) ++points_while_lost_changed;
        }
        was_lost = r.tracking == TrackingState::kLost;
        points_before = points;
        if (i >= kGarbageEnd) {
          recovered_run = was_lost ? 0 : recovered_run + 1;
          longest_recovered_run = std::max(longest_recovered_run, recovered_run);
        }
      });
  EXPECT_GT(lost_frames, 10u);
  // Lost after lost_after_frames garbage frames, not before the garbage started.
  EXPECT_GE(entered_lost_at, static_cast<int>(kGarbageBegin));
  EXPECT_LE(entered_lost_at,
            static_cast<int>(kGarbageBegin) + config.tracking.lost_after_frames + 1);
  EXPECT_EQ(lost_writes, 0u);
  EXPECT_EQ(points_while_lost_changed, 0u);
  // Recovered on the real scans: 60 frames (6 s) in a row not lost after the garbage. Not the
  // final state: since the roof-bolt plates lie flat on the arch (1 cm, issue 8), the clip's LIO
  // also degrades over its last ≈ 5 s and ends lost (frames ≈ 290–345), a separate finding.
  EXPECT_GE(longest_recovered_run, 60u);
}

// The clip's position NEES. A consistent filter gives a mean of 3 and ≥ 90 % of the frames within
// 3σ. Measured with the map's position and heading error inherited by the pose
// (LidarChannelConfig::map_error_correlated): mean ≈ 0.35, 100 % within 3σ — conservative, the σ
// carries the prior's 10 mrad heading over the whole run. With the map's error independent of the
// prior (Woodbury) the mean is ≈ 18 and ≈ 38 % are within 3σ; with the map's error per point ≈ 700.
TEST(OdometryHealth, PositionNeesOnTheClip) {
  const Scenario sc = load_scenario_file(test::clip_path());
  double nees_sum = 0.0;
  std::size_t n = 0, within = 0;
  run_observed(
      sc, test::config_for(sc), [](std::size_t, LioFrame&) {},
      [&](std::size_t, const LioFrameResult& r, const LioOdometry&, const Simulator& sim) {
        if (!r.updated()) return;
        const Vec3d e = r.T_G_I.p - sim.trajectory().at(r.t).p_G_I;
        const Eigen::Matrix3d P = r.covariance.block<3, 3>(NavState::offset<nav::p_G_I>(),
                                                           NavState::offset<nav::p_G_I>());
        const double nees = e.dot(P.ldlt().solve(e));
        nees_sum += nees;
        within += (e.cwiseAbs().array() <= 3.0 * P.diagonal().cwiseSqrt().array()).all();
        ++n;
      });
  ASSERT_GT(n, 200u);
  const double mean = nees_sum / static_cast<double>(n);
  const double frac = static_cast<double>(within) / static_cast<double>(n);
  std::printf("clip NEES: mean %.2f over %zu frames, error within 3 sigma on %.1f %%\n", mean, n,
              100.0 * frac);
  EXPECT_LT(mean, 3.0);   // not overconfident on average ...
  EXPECT_GT(frac, 0.9);   // ... nor on most frames
  EXPECT_GT(mean, 0.05);  // and not uselessly inflated (σ < 4.5× the error RMS)
}

}  // namespace
}  // namespace fire_livwo
