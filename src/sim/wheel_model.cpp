// Wheel odometry model (see wheel_model.hpp).
#include <fire_livwo/sim/wheel_model.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {

Eigen::Vector3d true_wheel_velocity(const TrajectoryState& x, const Eigen::Matrix3d& R_I_W,
                                    const Eigen::Vector3d& p_I_W) {
  return R_I_W.transpose() * (x.R_G_I.transpose() * x.v_G + x.omega_I.cross(p_I_W));
}

WheelSimulator::WheelSimulator(const Scenario& scenario)
    : model_(scenario.wheel),
      slip_(scenario.slip),
      R_I_W_(scenario.calibration.R_I_W),
      p_I_W_(scenario.calibration.p_I_W),
      speed_sigma_(scenario.calibration.noise.wheel_speed_mps),
      yaw_sigma_(scenario.calibration.noise.wheel_yaw_rate_radps),
      noiseless_(scenario.noiseless),
      rng_(scenario.seed, 4) {
  // Slip bursts: Poisson-like positions along the path, drawn once from the seed.
  Random place(scenario.seed, 104);
  const double L = scenario.path_length_m();
  if (!noiseless_ && model_.slip_bursts_per_100m > 0.0) {
    const double mean_gap = 100.0 / model_.slip_bursts_per_100m;
    for (double s = -std::log(1.0 - place.uniform()) * mean_gap; s < L;
         s += -std::log(1.0 - place.uniform()) * mean_gap) {
      bursts_.push_back(s);
    }
  }
  if (!noiseless_) {
    track_wave_ =
        SmoothWave(model_.effective_track_variation_pct / 100.0, 20.0, scenario.seed, 105);
  }
}

double WheelSimulator::slip_at(double s) const {
  double slip = 0.0;
  for (double b : bursts_) {
    if (s >= b && s <= b + model_.slip_burst_length_m) slip = model_.slip_burst_ratio;
  }
  for (const auto& z : slip_) {
    if (s >= z.start_m && s <= z.end_m) slip = z.slip_ratio;
  }
  return slip;
}

double WheelSimulator::effective_track_m(double s) const {
  const double mult =
      noiseless_ ? model_.driver_track_multiplier : model_.effective_track_multiplier;
  return model_.track_m * mult * (1.0 + track_wave_.d(s));
}

WheelTwist WheelSimulator::measure(double stamp,
                                   const std::function<TrajectoryState(double)>& pose) {
  double delay = 0.0;
  if (!noiseless_) delay = std::max(0.0, model_.latency_s + rng_.normal(model_.stamp_jitter_s));
  WheelTwist w = measure(pose(std::max(0.0, stamp - delay)));
  w.t = stamp;
  return w;
}

WheelTwist WheelSimulator::measure(const TrajectoryState& x) {
  WheelTwist w;
  w.t = x.t;
  const Eigen::Vector3d v = true_wheel_velocity(x, R_I_W_, p_I_W_);
  const bool moving = std::abs(v.x()) > 1e-6;
  double lateral_sigma = 0.0;
  double slip = 0.0;
  if (!noiseless_) {
    slip = slip_at(x.s);
    for (const auto& z : slip_) {
      if (x.s >= z.start_m && x.s <= z.end_m) lateral_sigma = z.lateral_mps;
    }
  }
  const double scale = noiseless_ ? 1.0 : model_.scale;
  // Skid steering: the sides differ by ω_z·B_eff; both over-read by the slip and the scale.
  const double wz = (R_I_W_.transpose() * x.omega_I).z();
  const double half = 0.5 * effective_track_m(x.s) * wz;
  const double k = scale * (1.0 + slip);
  const double v_right = k * (v.x() + half), v_left = k * (v.x() - half);
  // A standing robot's encoders read exactly zero; noise only while the wheels turn.
  w.v_W.x() = 0.5 * (v_right + v_left) + (noiseless_ || !moving ? 0.0 : rng_.normal(speed_sigma_));
  w.v_W.y() = moving && lateral_sigma > 0.0 ? rng_.normal(lateral_sigma) : 0.0;
  w.v_W.z() = 0.0;
  if (model_.yaw_rate) {
    const double driver_track = model_.driver_track_multiplier * model_.track_m;
    w.yaw_rate =
        (v_right - v_left) / driver_track + (noiseless_ || !moving ? 0.0 : rng_.normal(yaw_sigma_));
  }
  return w;
}

}  // namespace fire_livwo
