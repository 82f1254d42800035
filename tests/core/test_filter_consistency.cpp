// Filter consistency: Monte Carlo NEES of the 18-DoF navigation state on a synthetic trajectory
// with IMU propagation (noise and random-walk biases as the model assumes) and 10 Hz position
// fixes. The ensemble-average NEES must lie inside its 95 % chi-square bounds.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/factors/position_factor.hpp>
#include <fire_livwo/testing/consistency.hpp>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace fl = fire_livwo;
using fl::Mat3d;
using fl::NavState;
using fl::Vec3d;
namespace so3 = fl::so3;

namespace {

const Vec3d kGravity(0.0, 0.0, -9.81);

// Constant body rate plus a smooth world acceleration: closed-form truth.
struct Trajectory {
  Mat3d R0 = so3::Exp(Vec3d(0.05, -0.03, 0.4));
  Vec3d omega = Vec3d(0.02, -0.03, 0.15);
  Mat3d R(double t) const { return R0 * so3::Exp(Vec3d(omega * t)); }
  Vec3d a(double t) const {
    return Vec3d(0.4 * std::cos(0.5 * t), 0.3 * std::sin(0.7 * t), 0.05 * std::sin(1.1 * t));
  }
  Vec3d v(double t) const {
    return Vec3d(0.8 * std::sin(0.5 * t), 0.3 / 0.7 * (1.0 - std::cos(0.7 * t)),
                 0.05 / 1.1 * (1.0 - std::cos(1.1 * t))) + Vec3d(0.5, 0.0, 0.0);
  }
  Vec3d p(double t) const {
    return Vec3d(0.8 / 0.5 * (1.0 - std::cos(0.5 * t)),
                 0.3 / 0.7 * (t - std::sin(0.7 * t) / 0.7),
                 0.05 / 1.1 * (t - std::sin(1.1 * t) / 1.1)) + Vec3d(0.5 * t, 0.0, 0.0);
  }
};

struct RunOutcome {
  std::vector<double> nees;           // at each checkpoint
  std::vector<double> nees_position;  // 3-DoF position block
};

RunOutcome run_once(unsigned seed, const fl::ImuNoise& noise, const NavState::Covariance& P0,
                    int checkpoints, double duration) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  auto randn3 = [&] { return Vec3d(n(rng), n(rng), n(rng)); };
  const Trajectory traj;
  const double rate = 200.0, dt = 1.0 / rate;
  const double sigma_fix = 0.05;

  // True initial state with biases drawn from the prior; the estimate is truth ⊞ δ, δ ~ N(0, P0).
  const Eigen::LLT<NavState::Covariance> llt(P0);
  NavState::Tangent w;
  for (int i = 0; i < NavState::kDof; ++i) w(i) = n(rng);
  const NavState::Tangent b0 = llt.matrixL() * w;
  NavState truth;
  truth.get<fl::nav::R_G_I>() = traj.R(0.0);
  truth.get<fl::nav::p_G_I>() = traj.p(0.0);
  truth.get<fl::nav::v_G>() = traj.v(0.0);
  truth.get<fl::nav::b_g>() = b0.segment<3>(9);
  truth.get<fl::nav::b_a>() = b0.segment<3>(12);
  truth.get<fl::nav::g_G>() = kGravity;
  for (int i = 0; i < NavState::kDof; ++i) w(i) = n(rng);
  const NavState x0 = truth.plus(NavState::Tangent(llt.matrixL() * w));

  fl::IteratedEskf<NavState> filter(x0, P0);
  fl::ImuPropagator prop{fl::ImuProcessModel(noise)};
  Vec3d bg = truth.get<fl::nav::b_g>(), ba = truth.get<fl::nav::b_a>();
  auto imu_at = [&](double t) {
    fl::ImuSample s;
    s.t = t;
    s.gyro = traj.omega + bg + noise.gyro_noise_density / std::sqrt(dt) * randn3();
    s.acc = traj.R(t).transpose() * (traj.a(t) - kGravity) + ba +
            noise.acc_noise_density / std::sqrt(dt) * randn3();
    return s;
  };
  prop.reset(0.0, imu_at(0.0));

  RunOutcome out;
  const int steps = static_cast<int>(std::lround(duration * rate));
  const int per_fix = 20;  // 10 Hz
  const int per_checkpoint = steps / checkpoints;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    bg += noise.gyro_bias_random_walk * std::sqrt(dt) * randn3();
    ba += noise.acc_bias_random_walk * std::sqrt(dt) * randn3();
    prop.add(imu_at(t));
    if (k % per_fix != 0) continue;
    prop.propagate_to(filter, t);
    const Vec3d z = traj.p(t) + sigma_fix * randn3();
    const fl::PositionFactor fix(z, Mat3d::Identity() * sigma_fix * sigma_fix);
    const auto res = filter.update(fl::IeskfOptions{}, fix);
    EXPECT_TRUE(res.updated);
    if (k % per_checkpoint == 0) {
      NavState x_true;
      x_true.get<fl::nav::R_G_I>() = traj.R(t);
      x_true.get<fl::nav::p_G_I>() = traj.p(t);
      x_true.get<fl::nav::v_G>() = traj.v(t);
      x_true.get<fl::nav::b_g>() = bg;
      x_true.get<fl::nav::b_a>() = ba;
      x_true.get<fl::nav::g_G>() = kGravity;
      const NavState::Tangent e = x_true.minus(filter.state());
      out.nees.push_back(fl::testing::nees(e, filter.covariance()));
      out.nees_position.push_back(fl::testing::nees(Vec3d(e.segment<3>(3)),
                                                    Mat3d(filter.covariance().block<3, 3>(3, 3))));
    }
  }
  return out;
}

}  // namespace

TEST(FilterConsistency, MonteCarloNeesInsideChiSquareBounds) {
  constexpr int kRuns = 50;
  constexpr int kCheckpoints = 10;
  const fl::ImuNoise noise;  // defaults: 1e-3 rad/s/√Hz, 1e-2 m/s²/√Hz, 1e-5, 1e-4
  NavState::Covariance P0 = NavState::Covariance::Zero();
  const double sig[6] = {0.02, 0.1, 0.05, 2e-3, 2e-2, 1e-2};  // R, p, v, b_g, b_a, g
  for (int c = 0; c < 6; ++c) P0.block<3, 3>(3 * c, 3 * c) = Mat3d::Identity() * sig[c] * sig[c];

  std::vector<double> avg(kCheckpoints, 0.0), avg_pos(kCheckpoints, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    const RunOutcome o = run_once(1000u + static_cast<unsigned>(run), noise, P0, kCheckpoints, 20.0);
    ASSERT_EQ(static_cast<int>(o.nees.size()), kCheckpoints);
    for (int c = 0; c < kCheckpoints; ++c) {
      avg[static_cast<std::size_t>(c)] += o.nees[static_cast<std::size_t>(c)] / kRuns;
      avg_pos[static_cast<std::size_t>(c)] += o.nees_position[static_cast<std::size_t>(c)] / kRuns;
    }
  }
  const fl::testing::NeesBounds full = fl::testing::average_nees_bounds(NavState::kDof, kRuns);
  const fl::testing::NeesBounds pos = fl::testing::average_nees_bounds(3, kRuns);
  int inside = 0, inside_pos = 0;
  for (int c = 0; c < kCheckpoints; ++c) {
    const double a = avg[static_cast<std::size_t>(c)], ap = avg_pos[static_cast<std::size_t>(c)];
    inside += (a >= full.lower && a <= full.upper);
    inside_pos += (ap >= pos.lower && ap <= pos.upper);
    std::printf("checkpoint %2d: NEES %.2f in [%.2f, %.2f], position NEES %.2f in [%.2f, %.2f]\n", c,
                a, full.lower, full.upper, ap, pos.lower, pos.upper);
  }
  // 95 % bounds: with a consistent filter about one checkpoint in twenty falls outside.
  EXPECT_GE(inside, kCheckpoints - 1);
  EXPECT_GE(inside_pos, kCheckpoints - 1);
}

TEST(Consistency, ChiSquareQuantilesMatchTables) {
  // Reference values (Abramowitz & Stegun / scipy.stats.chi2.ppf).
  EXPECT_NEAR(fl::testing::chi_square_quantile(900, 0.025), 818.0, 1.0);
  EXPECT_NEAR(fl::testing::chi_square_quantile(900, 0.975), 985.8, 1.0);
  EXPECT_NEAR(fl::testing::chi_square_quantile(100, 0.95), 124.342, 0.1);
  EXPECT_NEAR(fl::testing::normal_quantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(fl::testing::normal_quantile(0.001), -3.090232306, 1e-8);
}
