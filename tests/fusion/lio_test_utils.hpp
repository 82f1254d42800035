#pragma once
// Shared helpers of the fusion tests: run LIO on a simulated scenario and score it.
#include <algorithm>
#include <string>
#include <vector>

#include <fire_livwo/eval/odometry_metrics.hpp>
#include <fire_livwo/fusion/frame_assembler.hpp>
#include <fire_livwo/fusion/lio_odometry.hpp>
#include <fire_livwo/fusion/liw_odometry.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace test {

/// The LIO test clip (tests/fusion/data/lio_tunnel.yaml).
inline std::string clip_path() {
  return std::string(FIRE_LIVWO_SOURCE_DIR) + "/tests/fusion/data/lio_tunnel.yaml";
}

/// LIO configuration from a scenario's calibration.
inline LioConfig config_for(const Scenario& sc) {
  LioConfig c;
  c.imu_noise = sc.calibration.imu;
  c.initializer.gravity_m_s2 = sc.calibration.gravity_mps2;
  c.lidar.noise.range_sigma_m = sc.calibration.noise.lidar_range_m;
  c.lidar.noise.bearing_sigma_deg = sc.calibration.noise.lidar_bearing_rad * 180.0 / M_PI;
  return c;
}

/// The true pose track over [t0, t1] (± 20 ms, 400 Hz knots): what the truth tests undistort
/// and time their measurements with.
inline PoseTrack truth_track(const Trajectory& traj, double t0, double t1) {
  PoseTrack track;
  for (double t = t0 - 0.02; t <= t1 + 0.02; t += 0.0025) {
    const TrajectoryState s = traj.at(std::max(0.0, t));
    TrackKnot k;
    k.t = t;
    k.R_G_I = s.R_G_I, k.p_G_I = s.p_G_I, k.v_G = s.v_G, k.omega_I = s.omega_I, k.acc_G = s.a_G;
    track.push_back(k);
  }
  return track;
}

/// Pose of an Isometry.
inline Pose pose_of(const Eigen::Isometry3d& T) { return Pose{T.linear(), T.translation()}; }

/// What a clip run produced.
template <class State>
struct ClipRunOf {
  std::vector<OdometryFrameResult<State>> frames;
  StampedTrajectory estimate;
  StampedTrajectory truth;
  OdometryMetrics metrics;
  double path_length_m = 0.0;
};
/// A LIO clip run.
using ClipRun = ClipRunOf<NavState>;

/// Runs an odometry over a scenario (IMU + LiDAR, the wheel when `wheel`, the camera when
/// `camera`); `tamper(frame_index, frame)` may alter frames.
template <class Odo, class Tamper>
auto run_odometry_clip(Odo& lio, const Scenario& sc, bool wheel, Tamper&& tamper,
                       bool camera = false) {
  SimulatorOptions opt;
  opt.radar = false;
  opt.camera = camera;
  opt.wheel = wheel;
  Simulator sim(sc, opt);
  const TrajectoryState x0 = sim.trajectory().at(0.0);
  lio.set_initial_pose(Pose{x0.R_G_I, x0.p_G_I});
  FrameAssembler assembler;
  ClipRunOf<std::decay_t<decltype(lio.filter().state())>> run;
  Measurement m;
  LioFrame frame;
  std::size_t index = 0;
  auto drain = [&] {
    while (assembler.next(frame)) {
      tamper(index++, frame);
      auto r = lio.process(frame);
      if (r.has_pose() && (run.estimate.empty() || r.t > run.estimate.back().t)) {
        StampedPose p;
        p.t = r.t;
        p.p_G_I = r.T_G_I.p;
        p.q_G_I = Eigen::Quaterniond(r.T_G_I.R);
        run.estimate.push_back(p);
      }
      run.frames.push_back(r);
    }
  };
  while (sim.next(m)) {
    assembler.add(std::move(m));
    drain();
  }
  assembler.finish();
  drain();
  const double dt = 0.05;
  for (double t = 0.0; t <= sim.trajectory().duration(); t += dt) {
    const TrajectoryState x = sim.trajectory().at(t);
    StampedPose p;
    p.t = t;
    p.p_G_I = x.p_G_I;
    p.q_G_I = Eigen::Quaterniond(x.R_G_I);
    run.truth.push_back(p);
  }
  std::vector<ControlPointRef> cps;
  for (const ControlPoint& c : sim.control_points()) cps.push_back({c.id, c.t, c.p_G});
  run.metrics = evaluate_odometry(run.estimate, run.truth, cps);
  run.path_length_m = sc.path_length_m();
  return run;
}

/// Runs LIO (IMU + LiDAR only) over a scenario; `tamper(frame_index, frame)` may alter frames.
template <class Tamper>
ClipRun run_clip(const Scenario& sc, const LioConfig& config, Tamper&& tamper) {
  LioOdometry lio(config, pose_of(sc.calibration.T_I_L));
  return run_odometry_clip(lio, sc, false, tamper);
}

/// Runs LIO over a scenario unchanged.
inline ClipRun run_clip(const Scenario& sc, const LioConfig& config) {
  return run_clip(sc, config, [](std::size_t, LioFrame&) {});
}

}  // namespace test
}  // namespace fire_livwo
