// IMU model (see imu_model.hpp).
#include <fire_livwo/sim/imu_model.hpp>

#include <cmath>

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
      rate_hz_(scenario.imu.rate_hz),
      gravity_(scenario.calibration.gravity_mps2),
      noiseless_(scenario.noiseless),
      rng_(scenario.seed, 1),
      bg_(scenario.noiseless ? Eigen::Vector3d::Zero() : scenario.imu.gyro_bias0),
      ba_(scenario.noiseless ? Eigen::Vector3d::Zero() : scenario.imu.acc_bias0) {}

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
