#pragma once
/// @file IMU model: exact specific force and angular rate from the trajectory, plus white noise
/// and bias random walk (continuous-time densities discretised at the sample rate).

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>

namespace fire_livwo {

/// Draws IMU samples in time order; ω_m = ω + b_g + n_g, a_m = R_G_Iᵀ(a_G − g_G) + b_a + n_a,
/// g_G = (0, 0, −g). Biases follow random walks. The noiseless flag removes noise and biases.
class ImuSimulator {
 public:
  /// Uses the scenario's IMU model, noise densities and seed.
  explicit ImuSimulator(const Scenario& scenario);
  /// The sample at time t from the true state `x` (call with increasing t).
  ImuSample sample(const TrajectoryState& x);
  /// Current true gyro bias [rad/s].
  [[nodiscard]] const Eigen::Vector3d& gyro_bias() const { return bg_; }
  /// Current true accelerometer bias [m/s²].
  [[nodiscard]] const Eigen::Vector3d& acc_bias() const { return ba_; }

 private:
  ImuNoise noise_;
  double rate_hz_;
  double gravity_;
  bool noiseless_;
  Random rng_;
  Eigen::Vector3d bg_, ba_;
  double last_t_ = -1.0;
};

/// The ideal (noise- and bias-free) IMU sample of a true state, gravity magnitude g.
ImuSample ideal_imu_sample(const TrajectoryState& x, double gravity);

}  // namespace fire_livwo
