// IMU model (see imu_model.hpp).
#include <fire_livwo/sim/imu_model.hpp>

#include <algorithm>
#include <cmath>

#include <fire_livwo/core/so3.hpp>

namespace fire_livwo {

ImuSample ideal_imu_sample(const TrajectoryState& x, double gravity) {
  ImuSample s;
  s.t = x.t;
  s.gyro = x.omega_I;
  s.acc = x.R_G_I.transpose() * (x.a_G - Eigen::Vector3d(0.0, 0.0, -gravity));
  return s;
}

ImuSimulator::ImuSimulator(const Scenario& scenario)
    : noise_(scenario.calibration.imu),
      model_(scenario.imu),
      cruise_mps_(scenario.trajectory.speed_mps),
      M_(so3::Exp(scenario.imu.misalignment_rad)),
      rate_hz_(scenario.imu.rate_hz),
      gravity_(scenario.calibration.gravity_mps2),
      noiseless_(scenario.noiseless),
      rng_(scenario.seed, 1),
      bg_(scenario.noiseless ? Eigen::Vector3d::Zero() : scenario.imu.gyro_bias0),
      ba_(scenario.noiseless ? Eigen::Vector3d::Zero() : scenario.imu.acc_bias0) {
  // Resonator x_k = a1 x_{k−1} + a2 x_{k−2} + e_k with poles r·e^{±iω₀Δt}; r from Q ≈ 4
  // (bandwidth f₀/Q). Its stationary variance γ₀ = σ_e²(1 − a2)/((1 + a2)((1 − a2)² − a1²)).
  const double w0 = 2.0 * M_PI * model_.vibration_hz / model_.rate_hz;
  const double r = std::exp(-0.5 * w0 / 4.0);
  ar1_ = 2.0 * r * std::cos(w0);
  ar2_ = -r * r;
  const double var = (1.0 - ar2_) / ((1.0 + ar2_) * ((1.0 - ar2_) * (1.0 - ar2_) - ar1_ * ar1_));
  ar_gain_ = 1.0 / std::sqrt(var);
  for (auto* st : {&vib_acc_, &vib_gyro_}) (*st)[0].setZero(), (*st)[1].setZero();
}

Eigen::Vector3d ImuSimulator::vibration_step(std::array<Eigen::Vector3d, 2>& st) {
  Eigen::Vector3d e(rng_.normal(), rng_.normal(), rng_.normal());
  const Eigen::Vector3d x = ar1_ * st[0] + ar2_ * st[1] + ar_gain_ * e;
  st[1] = st[0];
  st[0] = x;
  return x;
}

ImuSample ImuSimulator::sample(const TrajectoryState& x) {
  ImuSample s = ideal_imu_sample(x, gravity_);
  if (noiseless_) return s;
  if (last_t_ >= 0.0) {
    const double dt = x.t - last_t_;
    const double sbg = noise_.gyro_bias_random_walk * std::sqrt(dt);
    const double sba = noise_.acc_bias_random_walk * std::sqrt(dt);
    for (int i = 0; i < 3; ++i) {
      bg_[i] += rng_.normal(sbg);
      ba_[i] += rng_.normal(sba);
    }
  }
  last_t_ = x.t;
  // Sensor axes: scale-factor errors and misalignment act on the true signals.
  s.gyro = (Eigen::Vector3d::Ones() + model_.gyro_scale).asDiagonal() * (M_ * s.gyro);
  s.acc = (Eigen::Vector3d::Ones() + model_.acc_scale).asDiagonal() * (M_ * s.acc);
  // Vibration: the chassis resonance, driven harder the faster the robot drives.
  const double drive = std::min(2.0, x.v_G.norm() / std::max(cruise_mps_, 1e-3));
  const Eigen::Vector3d va = vibration_step(vib_acc_), vg = vibration_step(vib_gyro_);
  s.acc += drive * model_.vibration_acc_mps2 * va;
  s.gyro += drive * model_.vibration_gyro_radps * vg;
  // Discrete white noise: σ_d = σ_c·√rate.
  const double sg = noise_.gyro_noise_density * std::sqrt(rate_hz_);
  const double sa = noise_.acc_noise_density * std::sqrt(rate_hz_);
  for (int i = 0; i < 3; ++i) {
    s.gyro[i] += bg_[i] + rng_.normal(sg);
    s.acc[i] += ba_[i] + rng_.normal(sa);
  }
  return s;
}

}  // namespace fire_livwo
