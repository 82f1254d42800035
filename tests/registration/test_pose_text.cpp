// Parsing of --initial poses.
#include <gtest/gtest.h>

#include <cmath>

#include <fire_livwo/registration/pose_text.hpp>

namespace fire_livwo {
namespace {

TEST(PoseText, SixNumbersAreMetresAndDegreesZYX) {
  const Eigen::Isometry3d T = parse_pose_text("1 -2 0.5 10 -20 30");
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, -2, 0.5)));
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(30 * d, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-20 * d, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(10 * d, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_LT((T.linear() - R).norm(), 1e-12);
  // A pure yaw of 90° maps x onto y.
  const Eigen::Isometry3d Y = parse_pose_text("0,0,0,0,0,90");
  EXPECT_LT((Y.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(PoseText, SixteenNumbersAreARowMajorMatrix) {
  const Eigen::Isometry3d T = parse_pose_text(
      "0.999941 0.0108432 -0.000635437 0.485657\n"
      "-0.0108468 0.999924 -0.00587782 0.10642\n"
      "0.000571654 0.00588436 0.999983 -0.0131581\n"
      "0 0 0 1");
  EXPECT_NEAR(T.translation().x(), 0.485657, 1e-12);
  EXPECT_NEAR(T.translation().z(), -0.0131581, 1e-12);
  EXPECT_NEAR(T.linear()(0, 1), 0.0108432, 1e-5);
  EXPECT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(PoseText, BadTextIsReportedWithTheText) {
  for (const char* bad : {"1 2 3", "1 2 3 4 5 x", "1 2 3 4 5 nan", "",
                          "1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"}) {
    try {
      parse_pose_text(bad);
      FAIL() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace fire_livwo
