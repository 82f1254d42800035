// IMU: static initialisation, the process model's Jacobians against central differences,
// propagation against an analytic trajectory, and undistortion of a scan under known motion.
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/undistortion.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <limits>
#include <random>
#include <vector>

namespace fl = fire_livwo;
using fl::Mat3d;
using fl::NavState;
using fl::Vec3d;
namespace so3 = fl::so3;

namespace {

const Vec3d kGravity(0.0, 0.0, -9.81);

// Constant body angular rate ω and constant world acceleration a: closed-form trajectory.
struct AnalyticMotion {
  Mat3d R0 = so3::Exp(Vec3d(0.1, -0.2, 0.3));
  Vec3d p0 = Vec3d(1.0, 2.0, 0.5);
  Vec3d v0 = Vec3d(0.3, -0.1, 0.05);
  Vec3d omega = Vec3d(0.05, -0.1, 0.3);  // rad/s, body frame
  Vec3d a = Vec3d(0.2, 0.1, -0.05);      // m/s², world frame
  Vec3d a_wave = Vec3d::Zero();          // optional a_wave·sin(w t) on top [m/s²]
  double w = 0.8;                        // [rad/s]
  Vec3d bg = Vec3d::Zero();
  Vec3d ba = Vec3d::Zero();

  Mat3d R(double t) const { return R0 * so3::Exp(Vec3d(omega * t)); }
  Vec3d acc(double t) const { return a + a_wave * std::sin(w * t); }
  Vec3d p(double t) const {
    return p0 + v0 * t + 0.5 * a * t * t + a_wave * ((t - std::sin(w * t) / w) / w);
  }
  Vec3d v(double t) const { return v0 + a * t + a_wave * ((1.0 - std::cos(w * t)) / w); }
  fl::ImuSample sample(double t) const {
    fl::ImuSample s;
    s.t = t;
    s.gyro = omega + bg;
    s.acc = R(t).transpose() * (acc(t) - kGravity) + ba;
    return s;
  }
  NavState state(double t) const {
    NavState x;
    x.get<fl::nav::R_G_I>() = R(t);
    x.get<fl::nav::p_G_I>() = p(t);
    x.get<fl::nav::v_G>() = v(t);
    x.get<fl::nav::b_g>() = bg;
    x.get<fl::nav::b_a>() = ba;
    x.get<fl::nav::g_G>() = kGravity;
    return x;
  }
};

// Propagates the exact initial state through exact samples at `rate_hz` for `duration` s.
NavState propagate_analytic(const AnalyticMotion& m, double rate_hz, double duration,
                            fl::PoseTrack* track = nullptr) {
  fl::IteratedEskf<NavState> filter(m.state(0.0), NavState::Covariance::Identity() * 1e-6);
  fl::ImuPropagator prop;
  prop.reset(0.0, m.sample(0.0));
  const int n = static_cast<int>(std::lround(duration * rate_hz));
  for (int k = 1; k <= n + 1; ++k) prop.add(m.sample(k / rate_hz));
  const fl::PropagationReport rep = prop.propagate_to(filter, duration, track);
  EXPECT_EQ(rep.failed_steps, 0);
  EXPECT_FALSE(rep.gap_exceeded);
  return filter.state();
}

}  // namespace

TEST(ImuInitializer, RecoversGravityDirectionAndGyroBias) {
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  const Mat3d R_true = so3::Exp(Vec3d(0.2, -0.35, 1.0));  // tilted, arbitrary yaw
  const Vec3d bg(0.004, -0.002, 0.001);
  fl::ImuInitializer init;
  fl::ImuInitStatus st = fl::ImuInitStatus::kCollecting;
  for (int k = 0; k < 100; ++k) {
    fl::ImuSample s;
    s.t = 0.005 * k;
    s.gyro = bg + 1e-3 * Vec3d(n(rng), n(rng), n(rng));
    s.acc = R_true.transpose() * (-kGravity) + 0.02 * Vec3d(n(rng), n(rng), n(rng));
    st = init.add(s);
  }
  ASSERT_EQ(st, fl::ImuInitStatus::kReady);
  const fl::ImuInitialization& r = init.result();
  // Roll and pitch are observable: the body's view of "up" must match.
  EXPECT_LT((r.R_G_I.transpose() * Vec3d::UnitZ() - R_true.transpose() * Vec3d::UnitZ()).norm(),
            5e-3);
  EXPECT_LT((r.gyro_bias - bg).norm(), 5e-4);  // σ/√N ≈ 1e-4 per axis
  EXPECT_DOUBLE_EQ(r.acc_unit_scale, 1.0);
  EXPECT_NEAR(r.measured_gravity_m_s2, 9.81, 0.02);
  const NavState x = r.state();
  EXPECT_LT((x.get<fl::nav::g_G>() - kGravity).norm(), 1e-12);
}

TEST(ImuInitializer, DetectsGUnitsMotionAndBadUnits) {
  fl::ImuInitializerOptions opt;
  opt.window_samples = 20;
  {
    fl::ImuInitializer init(opt);
    for (int k = 0; k < 20; ++k) init.add({0.01 * k, Vec3d::Zero(), Vec3d(0.0, 0.0, 1.0)});  // in g
    ASSERT_EQ(init.status(), fl::ImuInitStatus::kReady);
    EXPECT_DOUBLE_EQ(init.result().acc_unit_scale, 9.81);
  }
  {
    fl::ImuInitializer init(opt);
    for (int k = 0; k < 20; ++k) {
      init.add({0.01 * k, Vec3d(0.0, 0.0, (k % 2) ? 0.5 : -0.5), Vec3d(0.0, 0.0, 9.81)});
    }
    EXPECT_EQ(init.status(), fl::ImuInitStatus::kMoving);
    // Standing still afterwards: the window slides and becomes ready.
    for (int k = 20; k < 40; ++k) init.add({0.01 * k, Vec3d::Zero(), Vec3d(0.0, 0.0, 9.81)});
    EXPECT_EQ(init.status(), fl::ImuInitStatus::kReady);
  }
  {
    fl::ImuInitializer init(opt);
    for (int k = 0; k < 20; ++k) init.add({0.01 * k, Vec3d::Zero(), Vec3d(0.0, 0.0, 4.0)});
    EXPECT_EQ(init.status(), fl::ImuInitStatus::kBadUnits);
  }
  {
    fl::ImuInitializer init(opt);
    init.add({0.0, Vec3d::Zero(), Vec3d(0.0, 0.0, 9.81)});
    init.add({-0.01, Vec3d::Zero(), Vec3d(0.0, 0.0, 9.81)});  // backwards
    init.add({0.01, Vec3d::Constant(std::numeric_limits<double>::quiet_NaN()), Vec3d::Zero()});
    EXPECT_EQ(init.skipped_samples(), 2);
  }
  opt.window_samples = 1;
  EXPECT_THROW(fl::ImuInitializer{opt}, std::invalid_argument);
}

// F of the process model against central differences of the model itself:
// F·δ ≈ f(x ⊞ δ) ⊟ f(x).
TEST(ImuProcessModel, TransitionJacobianMatchesCentralDifferences) {
  std::mt19937 rng(4);
  const fl::ImuProcessModel model;
  for (int trial = 0; trial < 10; ++trial) {
    NavState x = fl::testing::random_state<NavState>(rng, 1.0);
    x.get<fl::nav::g_G>() = kGravity;
    const fl::ImuInput u{Vec3d(0.3, -0.5, 1.1), Vec3d(0.5, -0.2, 9.6), Vec3d(0.35, -0.45, 1.0),
                         Vec3d(0.6, -0.1, 9.9)};
    const double dt = 0.02;
    NavState fx = x;
    NavState::Covariance F, Q;
    ASSERT_TRUE(model.propagate(fx, u, dt, F, Q));
    NavState::Covariance Fn;
    const double h = 1e-6;
    for (int i = 0; i < NavState::kDof; ++i) {
      NavState::Tangent e = NavState::Tangent::Zero();
      e(i) = h;
      NavState xp = x.plus(e), xm = x.plus(-e);
      NavState::Covariance dummyF, dummyQ;
      model.propagate(xp, u, dt, dummyF, dummyQ);
      model.propagate(xm, u, dt, dummyF, dummyQ);
      Fn.col(i) = (xp.minus(fx) - xm.minus(fx)) / (2 * h);
    }
    EXPECT_LT((F - Fn).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial << "\n" << (F - Fn);
    EXPECT_LT((Q - Q.transpose()).norm(), 1e-18);
  }
}

struct PropagationErrors {
  double p, v, r;
};
PropagationErrors propagation_errors(const AnalyticMotion& m, double rate_hz, double T) {
  const NavState x = propagate_analytic(m, rate_hz, T);
  const NavState truth = m.state(T);
  return {
      (x.get<fl::nav::p_G_I>() - truth.get<fl::nav::p_G_I>()).norm(),
      (x.get<fl::nav::v_G>() - truth.get<fl::nav::v_G>()).norm(),
      so3::Log<double>(truth.get<fl::nav::R_G_I>().transpose() * x.get<fl::nav::R_G_I>()).norm()};
}

// Constant body rate and constant world acceleration: the trapezoid on the world acceleration
// integrates this motion exactly, so 10 s at 200 Hz reproduce it to round-off.
TEST(ImuPropagation, ReproducesConstantRateAndAcceleration) {
  const AnalyticMotion m;
  const PropagationErrors e = propagation_errors(m, 200.0, 10.0);
  EXPECT_LT(e.p, 1e-9) << e.p;
  EXPECT_LT(e.v, 1e-10) << e.v;
  EXPECT_LT(e.r, 1e-10) << e.r;
}

// With a time-varying acceleration the scheme is second order: sub-millimetre after 10 s at
// 200 Hz, and halving Δt divides the error by about four.
TEST(ImuPropagation, IsSecondOrderForVaryingAcceleration) {
  AnalyticMotion m;
  m.a_wave = Vec3d(0.5, -0.4, 0.1);
  const PropagationErrors e200 = propagation_errors(m, 200.0, 10.0);
  const PropagationErrors e400 = propagation_errors(m, 400.0, 10.0);
  EXPECT_LT(e200.p, 1e-3) << e200.p;
  EXPECT_LT(e200.v, 2e-4) << e200.v;
  EXPECT_LT(e200.r, 1e-10) << e200.r;
  const double ratio = e200.p / e400.p;
  EXPECT_GT(ratio, 3.0) << e200.p << " " << e400.p;
  EXPECT_LT(ratio, 5.0) << e200.p << " " << e400.p;
}

TEST(ImuPropagation, RejectsBackwardStampsAndReportsGaps) {
  const AnalyticMotion m;
  fl::IteratedEskf<NavState> filter(m.state(0.0), NavState::Covariance::Identity() * 1e-6);
  fl::ImuPropagator prop(fl::ImuProcessModel{}, 0.02);
  prop.reset(0.0, m.sample(0.0));
  EXPECT_TRUE(prop.add(m.sample(0.005)));
  EXPECT_FALSE(prop.add(m.sample(0.004)));  // goes backwards
  EXPECT_FALSE(prop.add(m.sample(0.005)));  // duplicate stamp
  fl::ImuSample nan = m.sample(0.006);
  nan.acc(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(prop.add(nan));
  EXPECT_EQ(prop.rejected_samples(), 3);
  EXPECT_TRUE(prop.add(m.sample(0.1)));  // 95 ms gap
  const auto rep = prop.propagate_to(filter, 0.1);
  EXPECT_TRUE(rep.gap_exceeded);
  EXPECT_EQ(rep.steps, 2);
  EXPECT_TRUE(filter.state().all_finite());
  EXPECT_TRUE(prop.propagate_to(filter, 0.05).target_in_past);
}

// A static scene scanned during 0.1 s of known motion: undistortion through the propagated
// track brings every point into the scan-end LiDAR frame to well below 1 mm.
TEST(Undistortion, RecoversTheStaticSceneUnderKnownMotion) {
  AnalyticMotion m;
  m.omega = Vec3d(0.1, -0.2, 0.8);  // fast turn: ~4.6° over the scan
  m.v0 = Vec3d(1.5, 0.2, 0.0);
  fl::Pose T_I_L;
  T_I_L.R = so3::Exp(Vec3d(0.0, 0.05, 0.02));
  T_I_L.p = Vec3d(0.1, -0.02, 0.08);

  const double t_start = 0.0, t_end = 0.1;
  fl::PoseTrack track;
  propagate_analytic(m, 200.0, t_end, &track);

  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> ut(t_start, t_end);
  std::vector<Vec3d> scene;
  std::vector<double> times;
  for (int i = 0; i < 2000; ++i) {
    scene.push_back(Vec3d(15.0 * u(rng), 15.0 * u(rng), 3.0 * u(rng)) + Vec3d(20.0, 0.0, 0.0));
    times.push_back(ut(rng));
  }
  std::sort(times.begin(), times.end());

  auto T_G_L = [&](double t) {
    fl::Pose T_G_I{m.R(t), m.p(t)};
    return T_G_I * T_I_L;
  };
  const fl::Pose T_Lend_G = T_G_L(t_end).inverse();
  fl::Undistorter undistort(track, t_end, T_I_L);
  double worst = 0.0, raw_worst = 0.0;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const Vec3d p_L = T_G_L(times[i]).inverse() * scene[i];  // what the LiDAR measured at t_i
    const Vec3d expected = T_Lend_G * scene[i];
    worst = std::max(worst, (undistort(p_L, times[i]) - expected).norm());
    raw_worst = std::max(raw_worst, (p_L - expected).norm());
  }
  EXPECT_GT(raw_worst, 0.5);  // the distortion is real (metres at 35 m range)
  EXPECT_LT(worst, 1e-3) << worst;
}

// ---------------------------------------------------------------------------------------------
// Refused steps: the filter time stays where the state is.

namespace {
// A finite but absurd reading (a corrupted sample that passes add()): propagating with it
// overflows the covariance, so predict() refuses the step.
fl::ImuSample corrupted(const AnalyticMotion& m, double t) {
  fl::ImuSample s = m.sample(t);
  s.acc = Vec3d(1e200, -1e200, 1e200);
  return s;
}
double state_error(const NavState& x, const NavState& truth) {
  return x.minus(truth).head<9>().cwiseAbs().maxCoeff();
}
}  // namespace

// The corrupted sample's step is refused and the sample dropped; the next interval is bridged
// from the last good sample, so the constant motion is still reproduced exactly at the target.
TEST(ImuPropagation, RefusedStepIsDroppedAndBridged) {
  const AnalyticMotion m;
  fl::IteratedEskf<NavState> filter(m.state(0.0), NavState::Covariance::Identity() * 1e-6);
  fl::ImuPropagator prop;
  prop.reset(0.0, m.sample(0.0));
  ASSERT_TRUE(prop.add(m.sample(0.005)));
  ASSERT_TRUE(prop.add(corrupted(m, 0.010)));
  ASSERT_TRUE(prop.add(m.sample(0.015)));
  ASSERT_TRUE(prop.add(m.sample(0.020)));
  fl::PoseTrack track;
  const fl::PropagationReport rep = prop.propagate_to(filter, 0.020, &track);
  EXPECT_EQ(rep.failed_steps, 1);
  EXPECT_EQ(rep.last_failure, fl::PredictStatus::kNonFiniteResult);
  EXPECT_EQ(rep.steps, 3);
  EXPECT_TRUE(rep.reached_target);
  EXPECT_EQ(rep.t_reached, 0.020);
  EXPECT_EQ(prop.time(), 0.020);
  EXPECT_NEAR(rep.max_step_s, 0.010, 1e-15);  // the bridged interval 0.005 → 0.015
  EXPECT_LT(state_error(filter.state(), m.state(0.020)), 1e-10);
  EXPECT_TRUE(filter.covariance().allFinite());
  // No knot for the refused step: 0, 0.005, 0.015 and the final one at 0.020.
  ASSERT_EQ(track.knots().size(), 4u);
  EXPECT_EQ(track.knots()[1].t, 0.005);
  EXPECT_EQ(track.knots()[2].t, 0.015);
  EXPECT_EQ(track.knots()[3].t, 0.020);
  EXPECT_LT((track.pose_at(0.010).p - m.p(0.010)).norm(), 1e-10);
}

// A refused last step leaves time() before the target and the state at time(); a later call
// continues from there. (The target lies between a good and a corrupted sample, so the final
// partial step interpolates the corrupted reading and is refused.)
TEST(ImuPropagation, RefusedLastStepKeepsTheTime) {
  const AnalyticMotion m;
  fl::IteratedEskf<NavState> filter(m.state(0.0), NavState::Covariance::Identity() * 1e-6);
  fl::ImuPropagator prop;
  prop.reset(0.0, m.sample(0.0));
  prop.add(m.sample(0.005));
  prop.add(corrupted(m, 0.010));
  fl::IteratedEskf<NavState> probe(m.state(0.0), NavState::Covariance::Identity() * 1e-6);
  {
    fl::ImuPropagator p2;
    p2.reset(0.0, m.sample(0.0));
    p2.add(m.sample(0.005));
    p2.propagate_to(probe, 0.005);
  }
  fl::PoseTrack track;
  const fl::PropagationReport rep = prop.propagate_to(filter, 0.0075, &track);
  EXPECT_EQ(rep.steps, 1);
  EXPECT_EQ(rep.failed_steps, 1);
  EXPECT_FALSE(rep.reached_target);
  EXPECT_EQ(rep.t_reached, 0.005);
  EXPECT_EQ(prop.time(), 0.005);
  EXPECT_EQ(track.knots().back().t, 0.005);
  EXPECT_LT(state_error(filter.state(), m.state(0.005)), 1e-12);
  EXPECT_EQ(filter.state().minus(probe.state()).norm(), 0.0);
  EXPECT_EQ((filter.covariance() - probe.covariance()).norm(), 0.0);
  // A sample older than the buffered one is still refused by add() (stamps only increase).
  EXPECT_FALSE(prop.add(m.sample(0.008)));

  prop.add(m.sample(0.015));
  const fl::PropagationReport rep2 = prop.propagate_to(filter, 0.015);
  EXPECT_EQ(rep2.failed_steps, 1);  // the corrupted sample, now dropped
  EXPECT_EQ(rep2.steps, 1);         // bridged 0.005 → 0.015
  EXPECT_TRUE(rep2.reached_target);
  EXPECT_EQ(prop.time(), 0.015);
  EXPECT_LT(state_error(filter.state(), m.state(0.015)), 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Angular rate and velocity at any time from the pose track.

// Constant body rate, constant world acceleration and a gyro bias that the state knows: the
// track returns the bias-corrected rate ω and v(t) at any stamp, consistent with pose_at().
TEST(PoseTrack, RateAndVelocityAtAnyTime) {
  AnalyticMotion m;
  m.omega = Vec3d(0.2, -0.4, 0.9);
  m.bg = Vec3d(0.01, -0.02, 0.005);
  m.ba = Vec3d(0.05, 0.02, -0.03);
  fl::PoseTrack track;
  propagate_analytic(m, 200.0, 0.1, &track);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> ut(0.0, 0.1);
  std::vector<double> times{0.0, 0.005, 0.0475, 0.1};
  for (int i = 0; i < 50; ++i) times.push_back(ut(rng));
  for (const double t : times) {
    EXPECT_LT((track.angular_rate_at(t) - m.omega).norm(), 1e-12) << "t=" << t;
    EXPECT_LT((track.velocity_at(t) - m.v(t)).norm(), 1e-10) << "t=" << t;
    // ω̂ = ω_m − b_g: another bias shifts the rate by the difference (∂ω̂/∂b_g = −I).
    const Vec3d db(1e-3, -2e-3, 3e-3);
    EXPECT_LT((track.angular_rate_at(t, m.bg + db) - (m.omega - db)).norm(), 1e-12);
    // Consistent with the pose: v = dp/dt and [ω]× = Rᵀ dR/dt (central differences inside
    // a step).
    const double h = 1e-6;
    const fl::Pose a = track.pose_at(t - h), b = track.pose_at(t + h);
    if (track.segment(t - h) == track.segment(t + h)) {
      EXPECT_LT((track.velocity_at(t) - (b.p - a.p) / (2 * h)).norm(), 1e-7) << "t=" << t;
      EXPECT_LT(
          (track.angular_rate_at(t) - so3::Log<double>(a.R.transpose() * b.R) / (2 * h)).norm(),
          1e-7)
          << "t=" << t;
    }
  }
  // The last knot carries the motion at the end: a stamp at the scan end sees the rate, not 0.
  EXPECT_LT((track.knots().back().omega_I - m.omega).norm(), 1e-12);
  EXPECT_LT((track.knots().back().b_g - m.bg).norm(), 0.0 + 1e-15);
}
