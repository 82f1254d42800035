// The wheel channel (paper eq. (12)) alone: twist selection (interpolated to the frame end, the
// newest at its own stamp, stale, non-finite), the innovation gate against a slip burst, the
// skid-steer lateral inflation, the augmented components it owns, and bad configuration.
#include <fire_livwo/fusion/liw_odometry.hpp>
#include <fire_livwo/fusion/wheel_channel.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace fl = fire_livwo;

namespace {

using State = fl::LiwState;
using Channel = fl::WheelChannel<State>;

// A straight run at 1 m/s along G's x, heading x, over [0, 0.1] s.
struct Fixture {
  fl::PoseTrack track;
  State x;
  Eigen::Matrix<double, State::kDof, State::kDof> P;
  fl::Frame frame;
  Fixture() {
    fl::TrackKnot k;
    k.t = 0.0;
    k.v_G = fl::Vec3d(1.0, 0.0, 0.0);
    track.push_back(k);
    k.t = 0.1;
    k.p_G_I = fl::Vec3d(0.1, 0.0, 0.0);
    track.push_back(k);
    x.get<fl::nav::p_G_I>() = fl::Vec3d(0.1, 0.0, 0.0);
    x.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
    x.get<fl::nav::s_W>()(0) = 1.0;
    P = Eigen::Matrix<double, State::kDof, State::kDof>::Identity() * 1e-4;
    frame.t_begin = 0.0;
    frame.t_end = 0.1;
  }
  fl::ChannelContext<State> context() const {
    fl::ChannelContext<State> ctx;
    ctx.frame = &frame;
    ctx.track = &track;
    ctx.x = &x;
    ctx.P = &P;
    return ctx;
  }
  static fl::WheelTwist twist(double t, double v) {
    fl::WheelTwist w;
    w.t = t;
    w.v_W = fl::Vec3d(v, 0.0, 0.0);
    return w;
  }
};

Channel channel(const fl::WheelChannelConfig& c = {}) {
  Channel ch(c, fl::WheelMounting{});
  ch.set_weight(1.0);
  return ch;
}

}  // namespace

TEST(WheelChannel, InterpolatesTheTwistsAroundTheFrameEnd) {
  Fixture f;
  f.frame.wheel = {Fixture::twist(0.06, 0.9), Fixture::twist(0.08, 1.0), Fixture::twist(0.12, 1.2)};
  Channel ch = channel();
  fl::ChannelReport report;
  ASSERT_TRUE(ch.prepare(f.context(), report));
  EXPECT_TRUE(report.has_data);
  EXPECT_EQ(report.matched_first, 1);
  EXPECT_NEAR(ch.measurement().v_W.x(), 1.1, 1e-12);  // halfway between 0.08 and 0.12
  EXPECT_TRUE(ch.measurement().timing.dR.isIdentity(1e-12));
  EXPECT_EQ(ch.stats().interpolated, 1u);
  EXPECT_TRUE(std::isfinite(report.chi2));
}

TEST(WheelChannel, UsesTheNewestTwistAtItsOwnStampOrNoneWhenStale) {
  Fixture f;
  f.frame.wheel = {Fixture::twist(0.05, 1.0), Fixture::twist(0.085, 1.0)};
  Channel ch = channel();
  fl::ChannelReport report;
  ASSERT_TRUE(ch.prepare(f.context(), report));
  EXPECT_EQ(ch.stats().at_own_stamp, 1u);
  // The motion between 0.085 s and the frame end: Δv = 0 on this constant-velocity track.
  EXPECT_NEAR(ch.measurement().timing.dv_G.norm(), 0.0, 1e-12);
  // A twist 0.2 s old is stale (max_age_s 0.1): no data, counted.
  f.frame.wheel = {Fixture::twist(-0.1, 1.0)};
  fl::ChannelReport stale;
  EXPECT_FALSE(ch.prepare(f.context(), stale));
  EXPECT_FALSE(stale.has_data);
  EXPECT_EQ(ch.stats().stale, 1u);
}

TEST(WheelChannel, NonFiniteTwistsAreCountedAndNeverUsed) {
  Fixture f;
  fl::WheelTwist bad = Fixture::twist(0.09, std::numeric_limits<double>::quiet_NaN());
  f.frame.wheel = {Fixture::twist(0.07, 1.0), bad};
  Channel ch = channel();
  fl::ChannelReport report;
  ASSERT_TRUE(ch.prepare(f.context(), report));
  EXPECT_EQ(ch.stats().non_finite, 1u);
  EXPECT_NEAR(ch.measurement().v_W.x(), 1.0, 1e-12);  // the finite one, at its stamp
  f.frame.wheel = {bad};
  fl::ChannelReport none;
  EXPECT_FALSE(ch.prepare(f.context(), none));
}

TEST(WheelChannel, GateDropsASlipBurstAndKeepsAConsistentTwist) {
  Fixture f;
  f.frame.wheel = {Fixture::twist(0.095, 1.01)};
  Channel ch = channel();
  fl::ChannelReport ok;
  ASSERT_TRUE(ch.prepare(f.context(), ok));
  EXPECT_FALSE(ok.suppressed);
  EXPECT_LT(ok.chi2, 1.0);
  // The tracks spin: the encoders read 1.6 m/s while the IMU-predicted speed is 1 ± 0.01.
  f.frame.wheel = {Fixture::twist(0.095, 1.6)};
  fl::ChannelReport slip;
  ASSERT_TRUE(ch.prepare(f.context(), slip));
  EXPECT_TRUE(slip.suppressed);
  EXPECT_GT(slip.chi2, ch.config().gate_chi2);
  EXPECT_EQ(ch.stats().gated, 1u);
  fl::InformationAccumulator<State> acc;
  ch.accumulate(f.x, 0, acc);
  EXPECT_EQ(acc.counts().residual_rows, 0);  // a gated twist adds nothing
  EXPECT_FALSE(ch.contributed());
}

TEST(WheelChannel, LateralSigmaGrowsWithTheYawRateAndWeight) {
  Fixture f;
  f.frame.wheel = {Fixture::twist(0.095, 1.0)};
  fl::PoseTrack turning;
  for (fl::TrackKnot k : f.track.knots()) {
    k.omega_I = fl::Vec3d(0.0, 0.0, 0.5);
    turning.push_back(k);
  }
  f.track = turning;
  Channel ch = channel();
  fl::ChannelReport report;
  ASSERT_TRUE(ch.prepare(f.context(), report));
  const fl::WheelChannelConfig c;
  EXPECT_NEAR(ch.measurement().sigma_mps.y(),
              std::hypot(c.sigma_lateral_mps, c.lateral_sigma_per_yaw_rate * 0.5), 1e-12);
  ch.set_weight(0.25);  // σ grows as 1/√w
  ASSERT_TRUE(ch.prepare(f.context(), report));
  EXPECT_NEAR(ch.measurement().sigma_mps.z(), 2.0 * c.sigma_vertical_mps, 1e-12);
}

TEST(WheelChannel, HeadingIsNotInformedUnlessAskedFor) {
  // Driving at 1 m/s with the heading 10 mrad off the velocity: the lateral row sees it. By
  // default the rows carry no information along the world yaw; with inform_heading they do.
  Fixture f;
  f.x.get<fl::nav::R_G_I>() = fl::so3::Exp(fl::Vec3d(0.0, 0.0, 0.01));
  f.frame.wheel = {Fixture::twist(0.095, 1.0)};
  const int r0 = State::offset<fl::nav::R_G_I>();
  for (bool inform : {false, true}) {
    fl::WheelChannelConfig c;
    c.inform_heading = inform;
    Channel ch = channel(c);
    fl::ChannelReport report;
    ASSERT_TRUE(ch.prepare(f.context(), report));
    fl::InformationAccumulator<State> acc;
    ch.accumulate(f.x, 0, acc);
    ASSERT_EQ(acc.counts().residual_rows, 3);
    const fl::Vec3d u = f.x.get<fl::nav::R_G_I>().transpose() * fl::Vec3d::UnitZ();
    const double info_yaw = u.dot(acc.information().block<3, 3>(r0, r0) * u);
    if (inform) {
      EXPECT_GT(info_yaw, 100.0);  // (v / σ_lat)² = 400 1/rad²
    } else {
      EXPECT_NEAR(info_yaw, 0.0, 1e-9);
    }
  }
}

TEST(WheelChannel, OwnsTheLeverArmAndScaleComponents) {
  fl::WheelMounting mount;
  mount.p_I_W = fl::Vec3d(-0.2, 0.0, -0.35);
  mount.scale = 1.05;
  fl::WheelChannelConfig c;
  const Channel ch(c, mount);
  State x;
  fl::ComponentSigmas<State> s0(1.0);
  ch.initialise(x, s0);
  EXPECT_TRUE(x.get<fl::nav::p_I_W>().isApprox(mount.p_I_W));
  EXPECT_DOUBLE_EQ(x.get<fl::nav::s_W>()(0), 1.05);
  EXPECT_DOUBLE_EQ(s0.get<fl::nav::p_I_W>()(0), c.lever_arm_prior_sigma_m);
  EXPECT_DOUBLE_EQ(s0.get<fl::nav::s_W>()(0), c.scale_prior_sigma);
  fl::ComponentSigmas<State> rw(0.0);
  ch.process_noise(rw);
  EXPECT_DOUBLE_EQ(rw.get<fl::nav::s_W>()(0), c.scale_random_walk);
  c.estimate_calibration = false;  // held: no random walk
  fl::ComponentSigmas<State> held(0.0);
  Channel(c, mount).process_noise(held);
  EXPECT_DOUBLE_EQ(held.get<fl::nav::p_I_W>()(0), 0.0);
}

TEST(WheelChannel, BadConfigurationNamesTheKey) {
  fl::WheelChannelConfig c;
  c.sigma_lateral_mps = -1.0;
  try {
    Channel ch(c, fl::WheelMounting{});
    FAIL() << "accepted a negative sigma";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_lateral_mps"), std::string::npos) << e.what();
  }
  fl::WheelMounting m;
  m.scale = 0.0;
  EXPECT_THROW(Channel(fl::WheelChannelConfig{}, m), std::invalid_argument);
}
