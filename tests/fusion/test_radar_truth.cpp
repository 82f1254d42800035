// The radar point-to-plane channel against the simulator, where the truth is known: the map is
// built from the LiDAR at the true poses, and every frame's static radar points are associated at
// the true pose. A radar model that disagrees with the simulated sensor (frames, timing, the
// angle noise, ghosts passing as static) shows as whitened residuals that are biased or wider
// than 1, and as a pose step away from the truth when the channel alone is solved there.
#include <gtest/gtest.h>

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lidar_channel.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/fusion/radar_point_channel.hpp>
#include <fire_livwo/map/point_plane_association.hpp>
#include <fire_livwo/sim/point_label.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "fusion/lio_test_utils.hpp"
#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

// Diagnostic overrides (for experiments, never set in CI): FIRE_LIVWO_RADAR_TRUTH_SCENARIO (a
// scenario file), _FRAMES (how many frames, 0: all).
std::string scenario_path() {
  const char* env = std::getenv("FIRE_LIVWO_RADAR_TRUTH_SCENARIO");
  return env != nullptr ? env
                        : std::string(FIRE_LIVWO_SOURCE_DIR) + "/tests/fusion/data/lio_tunnel.yaml";
}
int frame_limit() {
  const char* env = std::getenv("FIRE_LIVWO_RADAR_TRUTH_FRAMES");
  return env != nullptr ? std::atoi(env) : 150;
}

struct Moments {
  double n = 0, sum = 0, sq = 0;
  void add(double z) { ++n, sum += z, sq += z * z; }
  double mean() const { return n > 0 ? sum / n : 0.0; }
  double rms() const { return n > 0 ? std::sqrt(sq / n) : 0.0; }
};

TEST(RadarTruth, PointToPlaneResidualsAtTheTruthAreConsistent) {
  const Scenario sc = load_scenario_file(scenario_path());
  const LioConfig config = test::config_for(sc);
  LidarChannel<NavState> lidar(config.lidar, test::pose_of(sc.calibration.T_I_L));
  RadarChannelConfig rc;
  rc.noise.range_sigma_m = sc.calibration.noise.radar_range_m;
  rc.noise.azimuth_sigma_deg = sc.calibration.noise.radar_azimuth_rad * 180.0 / M_PI;
  rc.noise.elevation_sigma_deg = sc.calibration.noise.radar_elevation_rad * 180.0 / M_PI;
  rc.validate();
  const RadarMounting mount{sc.calibration.T_I_R.linear(), sc.calibration.T_I_R.translation()};
  auto fe = std::make_shared<RadarFrameProcessor>(rc);
  RadarPointChannel<NavState> radar(fe, mount);
  radar.set_weight(1.0);
  VoxelMap map(config.map);
  SimulatorOptions opt;
  opt.camera = false;
  opt.wheel = false;
  Simulator sim(sc, opt);
  FrameAssembler assembler;
  Measurement m;
  LioFrame frame;
  int frames = 0;
  const int limit = frame_limit();
  std::array<Moments, 4> by_label{};  // whitened distance per PointLabel
  Moments all;
  int gated_out = 0, offered = 0;
  Eigen::Matrix<double, 6, 1> step_sum = Eigen::Matrix<double, 6, 1>::Zero(), step_sq = step_sum;
  int steps = 0;
  Moments nees;  // of the radar-only step against the channel's own information
  PointPlaneAssociationOptions assoc;
  assoc.variance_floor_m2 = rc.residual_variance_floor_m2;
  assoc.include_plane_pose_term = true;
  const Eigen::Matrix<double, 6, 6> P0 = Eigen::Matrix<double, 6, 6>::Zero();
  const auto drain = [&] {
    while (assembler.next(frame) && (limit <= 0 || frames < limit)) {
      ++frames;
      const TrajectoryState s = sim.trajectory().at(frame.t_end);
      NavState x;
      x.get<nav::R_G_I>() = s.R_G_I;
      x.get<nav::p_G_I>() = s.p_G_I;
      x.get<nav::v_G>() = s.v_G;
      Eigen::Matrix<double, NavState::kDof, NavState::kDof> P =
          Eigen::Matrix<double, NavState::kDof, NavState::kDof>::Identity() * 1e-10;
      const PoseTrack track = test::truth_track(sim.trajectory(), frame.t_begin, frame.t_end);
      ChannelContext<NavState> ctx;
      ctx.frame = &frame;
      ctx.track = &track;
      ctx.x = &x;
      ctx.P = &P;
      ctx.P_pose = P.block<6, 6>(0, 0);
      ctx.map = &map;
      ChannelReport rl, rr;
      lidar.prepare(ctx, rl);
      if (frames > 10 && radar.prepare(ctx, rr)) {
        for (const ProcessedRadarScan& scan : fe->process(frame, track)) {
          const EgoVelocityResult& ego = scan.output.ego;
          if (!ego.usable()) continue;
          const Mat3d R_end_R = scan.T_end_t.R * mount.R_I_R;
          const auto& pts = scan.output.scan.points;
          for (std::size_t i = 0; i < pts.size(); ++i) {
            if (i >= ego.inlier.size() || !ego.inlier[i]) continue;
            const Vec3d p_R = pts[i].p_R.cast<double>();
            const Vec3d p_I = scan.T_end_t * (mount.R_I_R * p_R + mount.p_I_R);
            const Mat3d cov_I = R_end_R * rc.noise.covariance(p_R) * R_end_R.transpose();
            ++offered;
            PointPlaneAssociation out;
            if (!associate_point_to_plane(map, p_I, cov_I, s.R_G_I, s.p_G_I, P0, assoc, out)) {
              ++gated_out;
              continue;
            }
            const double z = out.distance_m / out.sigma_m;
            all.add(z);
            by_label[std::min<std::size_t>(pts[i].label, 3)].add(z);
          }
        }
        InformationAccumulator<NavState> acc;
        radar.accumulate(x, 0, acc);
        radar.finish(x, rr);
        if (radar.contributed()) {
          const Eigen::Matrix<double, 6, 6> H = acc.information().block<6, 6>(0, 0);
          const Eigen::Matrix<double, 6, 1> g = acc.gradient().head<6>();
          const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(
              H + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity());
          Eigen::Matrix<double, 6, 1> d = ldlt.solve(g);
          d.head<3>() *= 1e3;  // mrad
          d.tail<3>() *= 1e3;  // mm
          step_sum += d, step_sq += d.cwiseAbs2(), ++steps;
          // What the channel claims about its own solution: dᵀ H d is χ²(6) when H is honest
          // (frames where the projection kept every direction).
          const Eigen::Matrix<double, 6, 1> d_si = ldlt.solve(g);
          if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(H).eigenvalues()(0) >
              1.0) {
            nees.add(d_si.dot(H * d_si));
          }
        }
      }
      lidar.insert(map, x, P.block<6, 6>(0, 0));
    }
  };
  while (sim.next(m) && (limit <= 0 || frames < limit)) {
    assembler.add(std::move(m));
    drain();
  }
  const char* names[] = {"surface", "smoke", "ghost", "false alarm"};
  std::printf("%d frames, %d static radar points offered, %d without a plane\n", frames, offered,
              gated_out);
  std::printf("all        n %6.0f  mean z %+.3f  rms z %.3f\n", all.n, all.mean(), all.rms());
  for (int k = 0; k < 4; ++k) {
    std::printf("%-11s n %6.0f  mean z %+.3f  rms z %.3f\n", names[k], by_label[k].n,
                by_label[k].mean(), by_label[k].rms());
  }
  const Eigen::Matrix<double, 6, 1> mean = step_sum / std::max(steps, 1);
  const Eigen::Matrix<double, 6, 1> rms = (step_sq / std::max(steps, 1)).cwiseSqrt();
  std::printf(
      "radar-only step at the truth over %d frames: mean rot [%.2f %.2f %.2f] mrad, "
      "pos [%.1f %.1f %.1f] mm\n",
      steps, mean(0), mean(1), mean(2), mean(3), mean(4), mean(5));
  std::printf(
      "                                   rms  rot [%.2f %.2f %.2f] mrad, "
      "pos [%.1f %.1f %.1f] mm\n",
      rms(0), rms(1), rms(2), rms(3), rms(4), rms(5));
  std::printf(
      "its NEES against the channel's information: mean %.1f over %.0f full-rank "
      "frames (6 if honest)\n",
      nees.mean(), nees.n);
  if (std::getenv("FIRE_LIVWO_RADAR_TRUTH_SCENARIO") != nullptr) return;  // an experiment
  // Measured (lio_tunnel, 150 frames): 24 854 surface rows, mean z -0.004, rms z 0.743; 920
  // ghosts passing as static, rms z 1.05; step mean rot [0.03 -0.49 0.78] mrad, pos [4.2 2.5
  // -1.6] mm over rms [0.31 1.94 1.55] mrad, [10.6 13.3 14.4] mm. On mine.yaml (1 100 frames,
  // s = 0–33 m with Tunnel1's smoke): surface rms z 0.62, mean -0.006; the step's NEES against
  // the channel's own information 1.2 over its 145 full-rank frames (conservative).
  const Moments& surface = by_label[static_cast<int>(PointLabel::kSurface)];
  ASSERT_GT(surface.n, 5000);
  EXPECT_LT(std::abs(surface.mean()), 0.1);  // unbiased
  EXPECT_GT(surface.rms(), 0.4);             // σ not grossly inflated ...
  EXPECT_LT(surface.rms(), 1.2);             // ... nor optimistic
  EXPECT_LT(all.rms(), 1.2);                 // ghosts and false alarms included
  ASSERT_GT(steps, 100);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(mean(a)), 2.0) << "rotation axis " << a;       // mrad
    EXPECT_LT(std::abs(mean(3 + a)), 10.0) << "position axis " << a;  // mm
  }
}

}  // namespace
}  // namespace fire_livwo
