// Wheel NHC factor (paper eq. (12)): Jacobians vs Ceres autodiff and central differences on the
// manifold (fixed calibration, and lever arm + scale as augmented states), the NHC geometry
// (lever arm under rotation, scale, forward speed), the stamp timing and bad input.
#include <fire_livwo/factors/wheel_factor.hpp>
#include <fire_livwo/testing/gtest_helpers.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace fl = fire_livwo;

namespace {

using CalibState = fl::ExtendState<fl::NavState, fl::nav::p_I_W, fl::nav::s_W>;

fl::WheelMeasurement measurement() {
  fl::WheelMeasurement m;
  m.v_W = fl::Vec3d(0.8, 0.0, 0.0);
  m.sigma_mps = fl::Vec3d(0.02, 0.05, 0.08);
  m.R_I_W = fl::so3::Exp(fl::Vec3d(0.05, -0.1, 0.3));
  m.p_I_W = fl::Vec3d(-0.3, 0.1, -0.4);
  m.scale = 1.03;
  m.timing.dR = fl::so3::Exp(fl::Vec3d(0.01, -0.02, 0.04));
  m.timing.dv_G = fl::Vec3d(0.03, -0.01, 0.0);
  m.timing.omega_m = fl::Vec3d(0.1, -0.2, 0.6);
  return m;
}

}  // namespace

TEST(WheelFactor, JacobiansMatchAutodiffAndNumeric) {
  EXPECT_TRUE(
      fl::testing::factor_jacobians_match_everywhere<fl::NavState>(fl::WheelFactor(measurement())));
  fl::WheelMeasurement at_end = measurement();
  at_end.timing = fl::StampMotion{};  // interpolated to the frame end
  EXPECT_TRUE(
      fl::testing::factor_jacobians_match_everywhere<fl::NavState>(fl::WheelFactor(at_end), 7));
}

TEST(WheelFactor, LeverArmAndScaleColumnsMatchAutodiffAndNumeric) {
  const fl::WheelCalibrationFactor f(measurement());
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<CalibState>(f));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<CalibState>(f, 23));
}

TEST(WheelFactor, YawRateJacobianMatchesAutodiffAndNumeric) {
  const fl::WheelYawRateFactor f(0.3, 0.05, fl::Vec3d(0.1, -0.2, 0.35),
                                 fl::so3::Exp(fl::Vec3d(0.05, -0.1, 0.3)));
  EXPECT_TRUE(fl::testing::factor_jacobians_match_everywhere<fl::NavState>(f));
}

TEST(WheelFactor, DrivingStraightSatisfiesTheConstraint) {
  // Level, heading along G's x at 1 m/s, wheel frame = IMU frame: z = (1, 0, 0) fits exactly; a
  // sideways velocity shows up in the lateral row only, whitened by its σ.
  fl::NavState x;
  x.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
  fl::WheelMeasurement m;
  m.v_W = fl::Vec3d(1.0, 0.0, 0.0);
  m.sigma_mps = fl::Vec3d(0.02, 0.05, 0.05);
  fl::FactorResidual<fl::WheelFactor> r;
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r.norm(), 0.0, 1e-12);
  x.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.1, 0.0);
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r(0), 0.0, 1e-12);
  EXPECT_NEAR(r(1), 0.1 / 0.05, 1e-12);
  EXPECT_NEAR(r(2), 0.0, 1e-12);
  // Heading 90° left: the same world velocity along y is forward for the robot.
  x.get<fl::nav::R_G_I>() = fl::so3::Exp(fl::Vec3d(0.0, 0.0, M_PI / 2));
  x.get<fl::nav::v_G>() = fl::Vec3d(0.0, 1.0, 0.0);
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r.norm(), 0.0, 1e-12);
}

TEST(WheelFactor, LeverArmUnderRotationAndScale) {
  // Turning on the spot at 0.5 rad/s with the wheel centre 0.4 m behind the IMU: the wheel frame
  // origin moves sideways at ω × p = (0, −0.2, 0) m/s although the IMU stands still.
  fl::NavState x;
  fl::WheelMeasurement m;
  m.p_I_W = fl::Vec3d(-0.4, 0.0, 0.0);
  m.timing.omega_m = fl::Vec3d(0.0, 0.0, 0.5);
  m.sigma_mps = fl::Vec3d(0.1, 0.1, 0.1);
  fl::FactorResidual<fl::WheelFactor> r;
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r(1), -0.2 / 0.1, 1e-12);
  // The encoders read 2 % high (scale 1.02): a true 1 m/s reads 1.02.
  x.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
  m.timing.omega_m.setZero();
  m.scale = 1.02;
  m.v_W = fl::Vec3d(1.02, 0.0, 0.0);
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r.norm(), 0.0, 1e-12);
  // The calibration factor reads lever arm and scale from the state instead.
  CalibState xc;
  xc.get<fl::nav::v_G>() = fl::Vec3d(1.0, 0.0, 0.0);
  xc.get<fl::nav::s_W>()(0) = 1.02;
  fl::FactorResidual<fl::WheelCalibrationFactor> rc;
  ASSERT_TRUE(fl::WheelCalibrationFactor(m).linearize(xc, rc));
  EXPECT_NEAR(rc.norm(), 0.0, 1e-12);
}

TEST(WheelFactor, StampMotionEvaluatesAtTheTwistTime) {
  // A turning, accelerating track: the factor with the motion of stamp t, evaluated at the
  // frame-end state, equals eq. (12) evaluated directly at t.
  fl::PoseTrack track;
  fl::TrackKnot k;
  k.R_G_I = fl::so3::Exp(fl::Vec3d(0.02, -0.01, 0.7));
  k.v_G = fl::Vec3d(0.6, 0.9, 0.0);
  k.omega_I = fl::Vec3d(0.0, 0.02, 0.4);
  k.acc_G = fl::Vec3d(0.3, -0.1, 0.0);
  k.b_g = fl::Vec3d(0.001, -0.002, 0.003);
  track.push_back(k);
  const double t = 0.04, t_e = 0.1;
  fl::NavState x;
  x.get<fl::nav::R_G_I>() = track.pose_at(t_e).R;
  x.get<fl::nav::v_G>() = track.velocity_at(t_e);
  x.get<fl::nav::b_g>() = k.b_g;
  fl::WheelMeasurement m;
  m.p_I_W = fl::Vec3d(-0.3, 0.05, -0.2);
  m.timing = fl::stamp_motion(track, t, t_e);
  m.v_W = track.pose_at(t).R.transpose() * track.velocity_at(t) +
          track.angular_rate_at(t).cross(m.p_I_W);
  fl::FactorResidual<fl::WheelFactor> r;
  ASSERT_TRUE(fl::WheelFactor(m).linearize(x, r));
  EXPECT_NEAR(r.norm(), 0.0, 1e-9);
}

TEST(WheelFactor, RejectsBadInput) {
  fl::WheelMeasurement m;
  m.sigma_mps.y() = 0.0;
  EXPECT_THROW(fl::WheelFactor{m}, std::invalid_argument);
  m.sigma_mps.y() = 0.05;
  m.v_W.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fl::WheelCalibrationFactor{m}, std::invalid_argument);
  m.v_W.x() = 0.0;
  m.timing.omega_m.z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fl::WheelFactor{m}, std::invalid_argument);
  EXPECT_THROW(fl::WheelYawRateFactor(0.1, -1.0, fl::Vec3d::Zero(), fl::Mat3d::Identity()),
               std::invalid_argument);
}
