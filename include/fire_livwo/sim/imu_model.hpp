#pragma once
/// @file IMU model: exact specific force and angular rate from the trajectory, seen through
/// per-axis scale-factor errors and a small axes misalignment, plus speed-dependent band-limited
/// vibration (a resonance of the chassis driven by the floor), white noise and bias random walk
/// (continuous-time densities discretised at the sample rate).

#include <array>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/trajectory.hpp>

namespace fire_livwo {

/// Draws IMU samples in time order; ω_m = (I + S_g)·M·ω + v_g + b_g + n_g,
/// a_m = (I + S_a)·M·R_G_Iᵀ(a_G − g_G) + v_a + b_a + n_a, g_G = (0, 0, −g), with S diagonal scale
/// errors, M = Exp(misalignment), v the vibration (∝ speed / cruise speed). Biases follow random
/// walks. The noiseless flag removes all of these.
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
  /// One step of the vibration resonator (AR(2) at vibration_hz, Q ≈ 4), unit variance.
  Eigen::Vector3d vibration_step(std::array<Eigen::Vector3d, 2>& state);

  ImuNoise noise_;
  ImuModel model_;
  double cruise_mps_;
  Eigen::Matrix3d M_;
  double ar1_ = 0.0, ar2_ = 0.0, ar_gain_ = 0.0;
  std::array<Eigen::Vector3d, 2> vib_acc_{}, vib_gyro_{};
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
