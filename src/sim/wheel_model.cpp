// Wheel odometry model (see wheel_model.hpp).
#include <fire_livwo/sim/wheel_model.hpp>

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
      rng_(scenario.seed, 4) {}

double WheelSimulator::slip_at(double s) const {
  double slip = 0.0;
  for (const auto& z : slip_) {
    if (s >= z.start_m && s <= z.end_m) slip = z.slip_ratio;
  }
  return slip;
}

WheelTwist WheelSimulator::measure(const TrajectoryState& x) {
  WheelTwist w;
  w.t = x.t;
  const Eigen::Vector3d v = true_wheel_velocity(x, R_I_W_, p_I_W_);
  const bool moving = std::abs(v.x()) > 1e-6;
  double lateral_sigma = 0.0;
  double slip = 0.0;
  if (!noiseless_) {
    for (const auto& z : slip_) {
      if (x.s >= z.start_m && x.s <= z.end_m) slip = z.slip_ratio, lateral_sigma = z.lateral_mps;
    }
  }
  const double scale = noiseless_ ? 1.0 : model_.scale;
  // A standing robot's encoders read exactly zero; noise only while the wheels turn.
  w.v_W.x() =
      scale * (1.0 + slip) * v.x() + (noiseless_ || !moving ? 0.0 : rng_.normal(speed_sigma_));
  w.v_W.y() = moving && lateral_sigma > 0.0 ? rng_.normal(lateral_sigma) : 0.0;
  w.v_W.z() = 0.0;
  if (model_.yaw_rate) {
    const double wz = (R_I_W_.transpose() * x.omega_I).z();
    w.yaw_rate = wz + (noiseless_ || !moving ? 0.0 : rng_.normal(yaw_sigma_));
  }
  return w;
}

}  // namespace fire_livwo
