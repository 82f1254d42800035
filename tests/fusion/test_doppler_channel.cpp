// The radar channels alone (paper §V-A-2): the Doppler channel's update recovers the velocity
// from a scan with 30 % outliers within 3σ of its own covariance, a zero-velocity scan enters as
// one 3-DoF measurement, the ego-velocity gate drops a scan that contradicts a confident
// prediction and its lock-out reset takes one after gate_reset_scans; the radar point channel
// offers only the static points; bad configuration names the key.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/fusion/doppler_channel.hpp>
#include <fire_livwo/fusion/radar_point_channel.hpp>

#include <gtest/gtest.h>

#include <memory>

#include "../radar/synthetic_radar_scan.hpp"

namespace fl = fire_livwo;

namespace {

using State = fl::NavState;
using Cov = Eigen::Matrix<double, State::kDof, State::kDof>;

// Level, heading x, moving at v_G over [0, 0.1] s; radar = IMU (identity mount).
struct Fixture {
  fl::PoseTrack track;
  State x;
  Cov P = Cov::Identity() * 1e-4;
  fl::Frame frame;
  explicit Fixture(const fl::Vec3d& v_G) {
    fl::TrackKnot k;
    k.t = 0.0;
    k.v_G = v_G;
    track.push_back(k);
    k.t = 0.1;
    k.p_G_I = 0.1 * v_G;
    track.push_back(k);
    x.get<fl::nav::p_G_I>() = 0.1 * v_G;
    x.get<fl::nav::v_G>() = v_G;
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
  void add_scan(const fl::test::SyntheticScanSpec& spec, unsigned seed) {
    fl::RadarScan s = fl::test::synthetic_scan(spec, seed).scan;
    s.t = 0.1;  // at the frame end: no motion in between
    frame.radar.push_back(s);
  }
};

std::shared_ptr<fl::RadarFrameProcessor> front_end(fl::RadarChannelConfig c = {}) {
  c.validate();
  return std::make_shared<fl::RadarFrameProcessor>(c);
}

// One update of `channel` on the fixture's prior; returns the posterior filter.
template <class Channel>
fl::IteratedEskf<State> update(const Fixture& f, Channel& ch, fl::ChannelReport& report) {
  fl::IteratedEskf<State> filter(f.x, f.P);
  EXPECT_TRUE(ch.prepare(f.context(), report));
  filter.update(fl::IeskfOptions{4, 1e-6}, ch);
  ch.finish(filter.state(), report);
  return filter;
}

}  // namespace

TEST(DopplerChannel, RecoversTheVelocityWithin3SigmaDespiteOutliers) {
  // The prior says 1.0 m/s along x with σ 0.3 m/s; the radar sees 1.3 m/s with 30 % outliers.
  const fl::Vec3d v_true(1.3, 0.1, -0.05);
  Fixture f(fl::Vec3d(1.0, 0.0, 0.0));
  f.P.block<3, 3>(State::offset<fl::nav::v_G>(), State::offset<fl::nav::v_G>()) =
      fl::Mat3d::Identity() * 0.09;
  fl::test::SyntheticScanSpec spec;
  spec.v_R = v_true;  // radar = IMU, level, heading x: v_R = v_G
  spec.statics = 70;
  spec.movers = 30;
  spec.sigma_mps = 0.05;
  f.add_scan(spec, 7);
  fl::DopplerChannel<State> ch(front_end(), fl::RadarMounting{});
  ch.set_weight(1.0);
  fl::ChannelReport report;
  const auto filter = update(f, ch, report);
  EXPECT_TRUE(ch.contributed());
  EXPECT_GT(report.matched, 50);
  // Outliers do not become rows — but a mover whose random Doppler happens to fit the ego
  // motion within the 0.15 m/s inlier threshold is indistinguishable from a static point.
  EXPECT_LE(report.matched, 73);
  const fl::Vec3d e = filter.state().get<fl::nav::v_G>() - v_true;
  const fl::Mat3d Pv =
      filter.covariance().block<3, 3>(State::offset<fl::nav::v_G>(), State::offset<fl::nav::v_G>());
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(e(i)), 3.0 * std::sqrt(Pv(i, i))) << i;
  EXPECT_LT(std::sqrt(Pv(0, 0)), 0.03);  // the radar shrank the prior's 0.3 m/s
  // The scan gate saw the prior's own uncertainty: a finite NIS, not gated.
  EXPECT_TRUE(std::isfinite(report.chi2));
  EXPECT_EQ(ch.stats().scans_gated, 0u);
}

TEST(DopplerChannel, ZeroVelocityScanIsOneThreeDofMeasurement) {
  Fixture f(fl::Vec3d(0.05, -0.04, 0.0));  // the IMU drifted a little while standing
  f.P.block<3, 3>(State::offset<fl::nav::v_G>(), State::offset<fl::nav::v_G>()) =
      fl::Mat3d::Identity() * 0.01;
  fl::test::SyntheticScanSpec spec;
  spec.v_R = fl::Vec3d::Zero();
  spec.sigma_mps = 1e-4;  // a radar at rest: every Doppler in the zero bin
  f.add_scan(spec, 3);
  fl::DopplerChannel<State> ch(front_end(), fl::RadarMounting{});
  ch.set_weight(1.0);
  fl::ChannelReport report;
  const auto filter = update(f, ch, report);
  EXPECT_EQ(ch.stats().zero_velocity_used, 1u);
  EXPECT_EQ(report.matched, 1);  // one measurement, not one row per point
  EXPECT_LT(filter.state().get<fl::nav::v_G>().norm(), 0.03);
  // σ_zero = 0.025 m/s per axis bounds what one scan can claim.
  const double sv =
      std::sqrt(filter.covariance()(State::offset<fl::nav::v_G>(), State::offset<fl::nav::v_G>()));
  EXPECT_GT(sv, 0.02);
  EXPECT_LT(sv, 0.025);
}

TEST(DopplerChannel, GateDropsAContradictingScanAndResetsAfterALockOut) {
  // A confident prediction (σ_v 1 cm/s) at 1 m/s against a radar at 2 m/s: gated ...
  fl::RadarChannelConfig c;
  c.gate_reset_scans = 3;
  fl::DopplerChannel<State> ch(front_end(c), fl::RadarMounting{});
  ch.set_weight(1.0);
  fl::test::SyntheticScanSpec spec;
  spec.v_R = fl::Vec3d(2.0, 0.0, 0.0);
  for (int i = 0; i < 4; ++i) {
    Fixture f(fl::Vec3d(1.0, 0.0, 0.0));
    f.frame.t_end = 0.1 + 1e-3 * i;  // a new frame each time
    f.add_scan(spec, 11 + i);
    fl::ChannelReport report;
    ASSERT_TRUE(ch.prepare(f.context(), report));
    EXPECT_GT(report.chi2, c.scan_gate_chi2);
    // ... three times; the fourth in a row is taken (the prediction is what is wrong).
    EXPECT_EQ(report.suppressed, i < 3) << i;
    if (i == 3) {
      EXPECT_GT(report.matched_first, 30);  // its static points, without the point gate
    }
  }
  EXPECT_EQ(ch.stats().scans_gated, 3u);
  EXPECT_EQ(ch.stats().gate_resets, 1u);
}

TEST(DopplerChannel, NoRadarScanMeansNoData) {
  Fixture f(fl::Vec3d(1.0, 0.0, 0.0));
  fl::DopplerChannel<State> ch(front_end(), fl::RadarMounting{});
  ch.set_weight(1.0);
  fl::ChannelReport report;
  EXPECT_FALSE(ch.prepare(f.context(), report));
  EXPECT_FALSE(report.has_data);
  fl::IteratedEskf<State> filter(f.x, f.P);
  filter.update(fl::IeskfOptions{4, 1e-6}, ch);
  EXPECT_FALSE(ch.contributed());
}

TEST(RadarPointChannel, OffersOnlyTheStaticPoints) {
  Fixture f(fl::Vec3d(1.0, 0.0, 0.0));
  fl::test::SyntheticScanSpec spec;
  spec.v_R = fl::Vec3d(1.0, 0.0, 0.0);
  spec.statics = 40;
  spec.movers = 15;
  f.add_scan(spec, 5);
  auto fe = front_end();
  fl::RadarPointChannel<State> points(fe, fl::RadarMounting{});
  fl::DopplerChannel<State> doppler(fe, fl::RadarMounting{});
  const fl::VoxelMap map{fl::VoxelMapConfig{}};
  fl::ChannelContext<State> ctx = f.context();
  ctx.map = &map;
  fl::ChannelReport r_points, r_doppler;
  points.prepare(ctx, r_points);
  EXPECT_TRUE(r_points.has_data);
  EXPECT_GE(r_points.offered, 38);  // the RANSAC inliers: the statics (a mover may fit by luck)
  EXPECT_LE(r_points.offered, 42);
  EXPECT_EQ(r_points.matched_first, 0);  // an empty map: nothing to match
  EXPECT_TRUE(r_points.suppressed);
  // The Doppler channel reads the same processed frame (one front-end pass).
  doppler.set_weight(1.0);
  doppler.prepare(ctx, r_doppler);
  EXPECT_EQ(fe->stats().scans, 1u);
}

TEST(RadarChannelConfig, BadValuesNameTheKey) {
  fl::RadarChannelConfig c;
  c.doppler_sigma_mps = -1.0;
  try {
    c.validate();
    FAIL() << "accepted a negative sigma";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("doppler_sigma_mps"), std::string::npos) << e.what();
  }
  c = fl::RadarChannelConfig{};
  c.filter.max_range_m = -3.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  EXPECT_THROW(fl::DopplerChannel<State>(nullptr, fl::RadarMounting{}), std::invalid_argument);
}
