// End-to-end use of the core as it stands: a robot drives a smooth 2-minute trajectory; its IMU
// (white noise + random-walk biases) is fused with sparse absolute position fixes (1 Hz, a
// total-station-like prism at a lever arm) by the 18-DoF iterated ESKF after static
// initialisation. Prints the error statistics and writes the estimate as a TUM trajectory.
//
//   imu_position_fusion [--out DIR] [--seed N] [--duration S]
#include <fire_livwo/core.hpp>
#include <fire_livwo/factors/position_factor.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fl = fire_livwo;
using fl::Mat3d;
using fl::Vec3d;

namespace {

const Vec3d kGravity(0.0, 0.0, -9.81);

// Stands still for 2 s (static initialisation), then drives at ~0.3 m/s with gentle turns.
struct Trajectory {
  double t_still = 2.0;
  double yaw(double t) const {
    const double s = std::max(0.0, t - t_still);
    return 0.25 * std::sin(0.1 * s) + 0.05 * s;
  }
  double yaw_rate(double t) const {
    if (t < t_still) return 0.0;
    const double s = t - t_still;
    return 0.025 * std::cos(0.1 * s) + 0.05;
  }
  // Speed ramps smoothly from 0 to 0.3 m/s.
  double speed(double t) const {
    const double s = std::max(0.0, t - t_still);
    return 0.3 * (1.0 - std::exp(-s / 2.0));
  }
  double accel(double t) const {
    const double s = std::max(0.0, t - t_still);
    return t < t_still ? 0.0 : 0.15 * std::exp(-s / 2.0);
  }
  Mat3d R(double t) const { return fl::so3::Exp(Vec3d(0.0, 0.0, yaw(t))); }
  Vec3d v(double t) const { return R(t) * Vec3d(speed(t), 0.0, 0.0); }
  // World acceleration of a body moving along its x axis: tangential + centripetal.
  Vec3d a(double t) const { return R(t) * Vec3d(accel(t), speed(t) * yaw_rate(t), 0.0); }
};

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = ".";
  unsigned seed = 1;
  double duration = 120.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--seed" && i + 1 < argc) {
      seed = static_cast<unsigned>(std::stoul(argv[++i]));
    } else if (a == "--duration" && i + 1 < argc) {
      duration = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--seed N] [--duration S]\n", argv[0]);
      return 2;
    }
  }
  if (!(duration > 5.0)) {
    std::fprintf(stderr, "error: --duration must be > 5 s, got %g\n", duration);
    return 2;
  }

  const Trajectory traj;
  const double rate = 200.0, dt = 1.0 / rate;
  fl::ImuNoise noise;
  noise.gyro_noise_density = 2.4e-4;  // BMI088-class
  noise.acc_noise_density = 1.9e-3;
  noise.gyro_bias_random_walk = 2e-5;
  noise.acc_bias_random_walk = 3e-4;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto randn3 = [&] { return Vec3d(n01(rng), n01(rng), n01(rng)); };
  Vec3d bg(0.003, -0.002, 0.001), ba(0.05, -0.03, 0.02);
  const Vec3d lever(0.2, 0.0, 0.5);  // prism above the IMU
  const double sigma_fix = 0.01;     // total-station σ [m]

  // Integrate the truth at 1 kHz to get the position (the closed form would need Fresnel integrals).
  std::vector<Vec3d> p_true;
  const double fine = 1e-3;
  Vec3d p = Vec3d::Zero();
  for (double t = 0.0; t <= duration + 1.0; t += fine) {
    p_true.push_back(p);
    p += 0.5 * (traj.v(t) + traj.v(t + fine)) * fine;
  }
  auto truth_p = [&](double t) { return p_true[static_cast<std::size_t>(std::lround(t / fine))]; };

  fl::ImuInitializer init;
  fl::ImuPropagator prop{fl::ImuProcessModel(noise)};
  fl::IteratedEskf<fl::NavState> filter(fl::NavState{}, fl::NavState::Covariance::Identity());
  bool ready = false;
  std::vector<std::pair<double, fl::NavState>> estimates;
  double sq_err = 0.0, max_err = 0.0;
  int n_err = 0, iterations = 0, updates = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k * dt <= duration; ++k) {
    const double t = k * dt;
    bg += noise.gyro_bias_random_walk * std::sqrt(dt) * randn3();
    ba += noise.acc_bias_random_walk * std::sqrt(dt) * randn3();
    fl::ImuSample s;
    s.t = t;
    s.gyro = Vec3d(0.0, 0.0, traj.yaw_rate(t)) + bg + noise.gyro_noise_density / std::sqrt(dt) * randn3();
    s.acc = traj.R(t).transpose() * (traj.a(t) - kGravity) + ba +
            noise.acc_noise_density / std::sqrt(dt) * randn3();
    if (!ready) {
      if (init.add(s) == fl::ImuInitStatus::kReady) {
        fl::NavState x0 = init.result().state();
        x0.get<fl::nav::p_G_I>() = truth_p(t);  // the start is surveyed
        fl::NavState::Covariance P0 = fl::NavState::Covariance::Zero();
        const double sig[6] = {0.01, 0.01, 0.01, 1e-3, 0.1, 1e-3};
        for (int c = 0; c < 6; ++c) P0.block<3, 3>(3 * c, 3 * c) = Mat3d::Identity() * sig[c] * sig[c];
        filter.reset(x0, P0);
        prop.reset(t, s);
        ready = true;
      }
      continue;
    }
    prop.add(s);
    if (k % static_cast<int>(rate) != 0) continue;  // 1 Hz fixes
    prop.propagate_to(filter, t);
    const Vec3d z = traj.R(t) * lever + truth_p(t) + sigma_fix * randn3();
    const auto res = filter.update(fl::IeskfOptions{},
                                   fl::PositionFactor(z, Mat3d::Identity() * sigma_fix * sigma_fix, lever));
    iterations += res.iterations;
    ++updates;
    const double e = (filter.state().get<fl::nav::p_G_I>() - truth_p(t)).norm();
    sq_err += e * e;
    max_err = std::max(max_err, e);
    ++n_err;
    estimates.emplace_back(t, filter.state());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!ready || n_err == 0) {
    std::fprintf(stderr, "error: the IMU never became static enough to initialise\n");
    return 1;
  }

  const std::string tum = out_dir + "/trajectory.tum";
  std::ofstream f(tum);
  if (!f) {
    std::fprintf(stderr, "error: cannot write %s\n", tum.c_str());
    return 1;
  }
  for (const auto& [t, x] : estimates) {
    const Eigen::Quaterniond q(x.get<fl::nav::R_G_I>());
    const Vec3d& pe = x.get<fl::nav::p_G_I>();
    char line[256];
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", t, pe.x(), pe.y(),
                  pe.z(), q.x(), q.y(), q.z(), q.w());
    f << line;
  }
  const fl::NavState& xf = filter.state();
  std::printf("fire_livwo %s — IMU + 1 Hz position-fix fusion (core demo)\n", fl::kVersionString);
  std::printf("  duration            %.1f s, %d updates, %.2f iterations/update\n", duration, updates,
              static_cast<double>(iterations) / updates);
  std::printf("  position RMSE       %.4f m (max %.4f m) at the fixes, σ_fix = %.3f m\n",
              std::sqrt(sq_err / n_err), max_err, sigma_fix);
  std::printf("  gyro bias error     %.2e rad/s\n", (xf.get<fl::nav::b_g>() - bg).norm());
  std::printf("  acc bias error      %.2e m/s²\n", (xf.get<fl::nav::b_a>() - ba).norm());
  std::printf("  wall time           %.3f s (%.0fx real time)\n", wall, duration / wall);
  std::printf("  trajectory          %s\n", tum.c_str());
  return 0;
}
