// DopplerFactor (paper eqs. (7)–(8)): Jacobians vs Ceres autodiff and central differences on the
// manifold (with and without the extrinsic rotation as a state), the sign convention, the pose
// track timing, the gates and bad input.
#include <fire_livwo/factors/doppler_factor.hpp>
#include <fire_livwo/testing/gtest_helpers.hpp>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <limits>

namespace fl = fire_livwo;

namespace {

fl::DopplerMeasurement measurement(const fl::Vec3d& dir, double d, double sigma) {
  fl::DopplerMeasurement m;
  m.u_R = dir.normalized();
  m.range_rate_mps = d;
  m.sigma_mps = sigma;
  m.p_I_R = fl::Vec3d(0.3, -0.2, 0.15);
  m.timing.dR = fl::so3::Exp(fl::Vec3d(0.02, -0.05, 0.1));
  m.timing.dv_G = fl::Vec3d(0.05, -0.02, 0.01);
  m.timing.omega_m = fl::Vec3d(0.4, -0.7, 1.1);
  return m;
}

const fl::Mat3d kR_I_R = fl::so3::Exp(fl::Vec3d(2.4, 0.9, -0.3));  // a rotated mount

}  // namespace

TEST(DopplerFactor, JacobiansMatchAutodiffAndNumeric) {
  const fl::DopplerFactor f(measurement(fl::Vec3d(5.0, 1.0, -0.4), 0.3, 0.05), kR_I_R);
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(f));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(
      fl::DopplerFactor(measurement(fl::Vec3d(-1.0, 4.0, 2.0), -1.2, 0.2), fl::Mat3d::Identity()),
      7));
}

TEST(DopplerFactor, ExtrinsicRotationColumnsMatchAutodiffAndNumeric) {
  using State = fl::ExtendState<fl::NavState, fl::nav::R_I_R>;
  const fl::DopplerExtrinsicFactor f(measurement(fl::Vec3d(5.0, 1.0, -0.4), 0.3, 0.05));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<State>(f));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<State>(f, 19));
}

TEST(DopplerFactor, StaticPointGivesMinusUDotVAndZeroResidual) {
  // Radar = IMU (no rotation, no lever arm), moving +1 m/s along x, level: a static point straight
  // ahead approaches, range rate −1 m/s (positive = receding, docs/conventions.md).
  fl::NavState x;
  x.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
  fl::DopplerMeasurement m;
  m.u_R = fl::Vec3d::UnitX();
  m.range_rate_mps = -1.0;
  m.sigma_mps = 0.1;
  const fl::DopplerFactor f(m, fl::Mat3d::Identity());
  fl::FactorResidual<fl::DopplerFactor> r;
  fl::FactorJacobian<fl::DopplerFactor> J;
  ASSERT_TRUE(f.linearize(x, r, &J));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
  EXPECT_NEAR(J(0, 3), -10.0, 1e-12);  // ∂h/∂v_x = −u_x = −1, over σ = 0.1
  EXPECT_NEAR((J.block<1, 2>(0, 4).norm()), 0.0, 1e-12);
  // A point behind recedes (+1 m/s); a point at 90° sees no Doppler.
  m.u_R = -fl::Vec3d::UnitX();
  m.range_rate_mps = 1.0;
  ASSERT_TRUE(fl::DopplerFactor(m, fl::Mat3d::Identity()).linearize(x, r));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
  m.u_R = fl::Vec3d::UnitY();
  m.range_rate_mps = 0.0;
  ASSERT_TRUE(fl::DopplerFactor(m, fl::Mat3d::Identity()).linearize(x, r));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
}

TEST(DopplerFactor, LeverArmAndGyroBiasEnterThroughOmegaCrossP) {
  // Standing still but turning at 1 rad/s about z, radar 0.5 m ahead of the IMU on x: the radar
  // moves at ω × p = (0, 0.5, 0) m/s, so a point along +y approaches at 0.5 m/s (d = −0.5).
  // A gyro bias of 0.2 rad/s (ω̂ = 0.8) predicts −0.4: r = 0.1/σ.
  fl::NavState x;
  fl::DopplerMeasurement m;
  m.u_R = fl::Vec3d::UnitY();
  m.range_rate_mps = -0.5;
  m.sigma_mps = 0.05;
  m.p_I_R = fl::Vec3d(0.5, 0.0, 0.0);
  m.timing.omega_m = fl::Vec3d(0.0, 0.0, 1.0);
  const fl::DopplerFactor f(m, fl::Mat3d::Identity());
  fl::FactorResidual<fl::DopplerFactor> r;
  ASSERT_TRUE(f.linearize(x, r));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
  x.get<fl::nav::b_g>() = fl::Vec3d(0.0, 0.0, 0.2);
  ASSERT_TRUE(f.linearize(x, r));
  EXPECT_NEAR(r(0), 0.1 / 0.05, 1e-12);
}

TEST(DopplerFactor, TimingFromThePoseTrackEvaluatesAtTheRadarStamp) {
  // A track turning about z at 0.5 rad/s and accelerating along x: the factor with the timing of
  // stamp t, evaluated at the frame-end state, equals eq. (7) evaluated directly at t.
  fl::PoseTrack track;
  fl::TrackKnot k;
  k.t = 0.0;
  k.R_G_I = fl::so3::Exp(fl::Vec3d(0.1, -0.2, 0.3));
  k.v_G = fl::Vec3d(1.0, 0.2, 0.0);
  k.omega_I = fl::Vec3d(0.0, 0.1, 0.5);
  k.acc_G = fl::Vec3d(0.4, 0.0, 0.1);
  k.b_g = fl::Vec3d(0.01, -0.02, 0.03);
  track.push_back(k);
  const double t = 0.03, t_e = 0.1;
  fl::NavState x;  // the frame-end state
  x.get<fl::nav::R_G_I>() = track.pose_at(t_e).R;
  x.get<fl::nav::v_G>() = track.velocity_at(t_e);
  x.get<fl::nav::b_g>() = k.b_g;
  fl::DopplerMeasurement m;
  m.u_R = fl::Vec3d(0.8, 0.5, 0.1).normalized();
  m.p_I_R = fl::Vec3d(0.1, 0.05, -0.2);
  m.timing = fl::doppler_timing(track, t, t_e);
  const fl::Vec3d v_R_direct =
      kR_I_R.transpose() * (track.pose_at(t).R.transpose() * track.velocity_at(t) +
                            track.angular_rate_at(t).cross(m.p_I_R));
  m.range_rate_mps = -m.u_R.dot(v_R_direct);
  fl::FactorResidual<fl::DopplerFactor> r;
  ASSERT_TRUE(fl::DopplerFactor(m, kR_I_R).linearize(x, r));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
  EXPECT_NEAR(m.timing.dv_G.x(), 0.4 * (t - t_e), 1e-12);
}

TEST(DopplerFactor, GatesRejectOutliersAndDisagreeingScans) {
  const fl::DopplerGateConfig gate;  // 3σ, 0.5 m/s
  EXPECT_TRUE(fl::doppler_point_passes(-0.50, -0.45, 0.05, 0.0, gate));
  EXPECT_FALSE(fl::doppler_point_passes(-0.50, -0.30, 0.05, 0.0, gate));
  EXPECT_TRUE(fl::doppler_point_passes(-0.50, -0.30, 0.05, 0.01, gate));  // uncertain prediction
  EXPECT_FALSE(
      fl::doppler_point_passes(-0.50, std::numeric_limits<double>::quiet_NaN(), 0.05, 0.0, gate));
  EXPECT_TRUE(fl::doppler_scan_passes(fl::Vec3d(1.0, 0.1, 0.0), fl::Vec3d(0.8, 0.0, 0.0), gate));
  EXPECT_FALSE(fl::doppler_scan_passes(fl::Vec3d(1.0, 0.1, 0.0), fl::Vec3d(0.4, 0.0, 0.0), gate));
}

TEST(DopplerFactor, RejectsBadInput) {
  fl::DopplerMeasurement m;
  m.u_R = fl::Vec3d(2.0, 0.0, 0.0);
  EXPECT_THROW(fl::DopplerFactor(m, fl::Mat3d::Identity()), std::invalid_argument);
  m.u_R = fl::Vec3d::UnitX();
  m.sigma_mps = 0.0;
  EXPECT_THROW(fl::DopplerExtrinsicFactor{m}, std::invalid_argument);
  m.sigma_mps = 0.1;
  m.range_rate_mps = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fl::DopplerFactor(m, fl::Mat3d::Identity()), std::invalid_argument);
  m.range_rate_mps = 0.0;
  m.timing.omega_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fl::DopplerFactor(m, fl::Mat3d::Identity()), std::invalid_argument);
}

TEST(RadarVelocityFactor, JacobiansMatchAutodiffAndNumeric) {
  fl::DopplerTiming timing;
  timing.dR = fl::so3::Exp(fl::Vec3d(0.02, -0.05, 0.1));
  timing.dv_G = fl::Vec3d(0.05, -0.02, 0.01);
  timing.omega_m = fl::Vec3d(0.4, -0.7, 1.1);
  fl::Mat3d cov;
  cov << 4e-4, 1e-4, 0.0, 1e-4, 9e-4, -2e-4, 0.0, -2e-4, 1.6e-3;
  const fl::RadarVelocityFactor f(fl::Vec3d(1.2, -0.3, 0.1), cov, kR_I_R,
                                  fl::Vec3d(0.3, -0.2, 0.15), timing);
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(f));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(f, 5));
}

TEST(RadarVelocityFactor, WhitensWithTheCovarianceAndAgreesWithTheDopplerRows) {
  // The 3-DoF velocity's rows, projected on a direction u, are the Doppler row of a point at u
  // (h = −uᵀ v_R): one model, two measurement forms.
  fl::NavState x;
  x.get<fl::nav::v_G>() = fl::Vec3d(0.8, 0.3, -0.1);
  x.get<fl::nav::R_G_I>() = fl::so3::Exp(fl::Vec3d(0.1, -0.2, 0.4));
  const fl::DopplerMeasurement m = measurement(fl::Vec3d(2.0, 1.0, 0.5), 0.0, 1.0);
  const fl::RadarVelocityRows rows =
      fl::radar_velocity_linearize(x.get<fl::nav::R_G_I>(), x.get<fl::nav::v_G>(),
                                   x.get<fl::nav::b_g>(), kR_I_R, m.p_I_R, m.timing);
  fl::DopplerRows d;
  fl::doppler_linearize(x.get<fl::nav::R_G_I>(), x.get<fl::nav::v_G>(), x.get<fl::nav::b_g>(),
                        kR_I_R, m, &d);
  EXPECT_NEAR(-m.u_R.dot(rows.v_R), d.predicted_mps, 1e-12);
  EXPECT_LT((-m.u_R.transpose() * rows.d_theta - d.d_r_d_theta).norm(), 1e-12);
  EXPECT_LT((-m.u_R.transpose() * rows.d_v - d.d_r_d_v).norm(), 1e-12);
  EXPECT_LT((-m.u_R.transpose() * rows.d_bg - d.d_r_d_bg).norm(), 1e-12);
  // σ = 0.1 m/s per axis: r = (v̂ − v)/0.1.
  const fl::RadarVelocityFactor f(rows.v_R - fl::Vec3d(0.1, 0.0, 0.0), fl::Mat3d::Identity() * 0.01,
                                  kR_I_R, m.p_I_R, m.timing);
  fl::FactorResidual<fl::RadarVelocityFactor> r;
  ASSERT_TRUE(f.linearize(x, r));
  EXPECT_NEAR(r(0), 1.0, 1e-9);
  EXPECT_NEAR(r.tail<2>().norm(), 0.0, 1e-9);
  EXPECT_THROW(
      fl::RadarVelocityFactor(fl::Vec3d::Zero(), -fl::Mat3d::Identity(), kR_I_R, m.p_I_R, m.timing),
      std::invalid_argument);
}
