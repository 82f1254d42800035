// Odometry scores: AvgErr without alignment, ATE after SE(3) alignment, drift, interpolation and
// bad input.
#include <fire_livwo/eval/metrics_json.hpp>
#include <fire_livwo/eval/odometry_metrics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace fl = fire_livwo;

namespace {
// A curved 3-D path: 60 s at 10 Hz, ~0.5 m/s with a turn and a climb.
fl::StampedTrajectory curved_path() {
  fl::StampedTrajectory tr;
  for (int i = 0; i <= 600; ++i) {
    const double t = 0.1 * i;
    fl::StampedPose p;
    p.t = t;
    p.p_G_I =
        Eigen::Vector3d(10.0 * std::sin(0.05 * t), 10.0 * (1.0 - std::cos(0.05 * t)), 0.02 * t);
    p.q_G_I = Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * t, Eigen::Vector3d::UnitZ()));
    tr.push_back(p);
  }
  return tr;
}
std::vector<fl::ControlPointRef> control_points(const fl::StampedTrajectory& gt, int n) {
  std::vector<fl::ControlPointRef> cps;
  for (int k = 0; k < n; ++k) {
    const auto& p = gt[static_cast<std::size_t>(k * 30 + 5)];
    cps.push_back(fl::ControlPointRef{k, p.t, p.p_G_I});
  }
  return cps;
}
}  // namespace

TEST(OdometryMetrics, PerfectEstimateScoresZero) {
  const auto gt = curved_path();
  const auto m = fl::evaluate_odometry(gt, gt, control_points(gt, 20));
  EXPECT_EQ(m.poses_matched, gt.size());
  EXPECT_EQ(m.control_points_used, 20u);
  EXPECT_NEAR(m.avg_err_m, 0.0, 1e-12);
  EXPECT_NEAR(m.ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m.drift_pct, 0.0, 1e-12);
  // Path length of the arc: radius 10 m, 3 rad of heading, plus the climb.
  EXPECT_NEAR(m.distance_m, std::hypot(30.0, 1.2), 0.01);
}

TEST(OdometryMetrics, RigidOffsetCountsInAvgErrButNotInAte) {
  const auto gt = curved_path();
  const Eigen::Isometry3d T =
      Eigen::Translation3d(0.3, -0.2, 0.1) * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ());
  fl::StampedTrajectory est = gt;
  for (auto& p : est) p.p_G_I = T * p.p_G_I;
  const auto cps = control_points(gt, 20);
  const auto m = fl::evaluate_odometry(est, gt, cps);
  EXPECT_NEAR(m.ate_rmse_m, 0.0, 1e-9);  // alignment removes a rigid motion exactly
  double expected = 0.0;
  for (const auto& cp : cps) expected += (T * cp.p_G - cp.p_G).norm();
  EXPECT_NEAR(m.avg_err_m, expected / 20.0, 1e-9);
  EXPECT_GT(m.avg_err_m, 0.2);
  EXPECT_TRUE(m.alignment.isApprox(T.inverse(), 1e-9));
}

TEST(OdometryMetrics, LinearDriftGivesItsPercentage) {
  const auto gt = curved_path();
  fl::StampedTrajectory est = gt;
  const double rate = 0.01;  // 1 cm of error per metre travelled, along x
  double s = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (i > 0) s += (gt[i].p_G_I - gt[i - 1].p_G_I).norm();
    est[i].p_G_I.x() += rate * s;
  }
  const auto m = fl::evaluate_odometry(est, gt, control_points(gt, 20));
  EXPECT_NEAR(m.drift_pct, 100.0 * rate, 1e-6);
  EXPECT_LT(m.ate_rmse_m, m.final_err_m);  // alignment absorbs part of a drift
}

TEST(OdometryMetrics, EstimateAtOtherRateIsInterpolated) {
  const auto gt = curved_path();
  fl::StampedTrajectory est;
  for (double t = 0.05; t < 59.9; t += 0.37) est.push_back(*fl::interpolate_pose(gt, t));
  const auto m = fl::evaluate_odometry(est, gt, control_points(gt, 20));
  EXPECT_EQ(m.poses_matched, est.size());
  // Linear interpolation of a curve between 10 Hz samples: chord error r·(ωΔt)²/8 ≈ 3e-4 m.
  EXPECT_LT(m.ate_rmse_m, 1e-3);
  EXPECT_LT(m.avg_err_m, 2e-3);
}

TEST(OdometryMetrics, ShortEstimateCoversOnlySomeControlPoints) {
  const auto gt = curved_path();
  const fl::StampedTrajectory est(gt.begin(), gt.begin() + 200);  // the first 20 s
  const auto m = fl::evaluate_odometry(est, gt, control_points(gt, 20));
  EXPECT_EQ(m.control_points_total, 20u);
  EXPECT_EQ(m.control_points_used, 7u);  // control points at 0.5, 3.5, ..., 18.5 s
  EXPECT_FALSE(m.control_point_errors.back().covered);
  EXPECT_TRUE(std::isnan(m.control_point_errors.back().error_m));
}

TEST(OdometryMetrics, GapsAreNotBridged) {
  fl::StampedTrajectory tr;
  tr.push_back(fl::StampedPose{0.0, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
  tr.push_back(fl::StampedPose{5.0, Eigen::Vector3d(5, 0, 0), Eigen::Quaterniond::Identity()});
  EXPECT_FALSE(fl::interpolate_pose(tr, 2.5, 0.5).has_value());
  ASSERT_TRUE(fl::interpolate_pose(tr, 2.5, 10.0).has_value());
  EXPECT_NEAR(fl::interpolate_pose(tr, 2.5, 10.0)->p_G_I.x(), 2.5, 1e-12);
  EXPECT_FALSE(fl::interpolate_pose(tr, -0.1).has_value());
  EXPECT_FALSE(fl::interpolate_pose(tr, std::numeric_limits<double>::quiet_NaN()).has_value());
}

TEST(OdometryMetrics, BadInputNamesTheTrajectoryAndIndex) {
  auto gt = curved_path();
  auto est = gt;
  est[10].t = est[9].t;  // a stamp that does not increase
  try {
    fl::evaluate_odometry(est, gt, {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("estimate stamp 10"), std::string::npos) << e.what();
  }
  gt[3].p_G_I.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    fl::evaluate_odometry(curved_path(), gt, {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground truth pose 3"), std::string::npos) << e.what();
  }
  // Nothing to compare: figures are NaN, not zero.
  const auto m = fl::evaluate_odometry({}, curved_path(), {});
  EXPECT_TRUE(std::isnan(m.avg_err_m));
  EXPECT_TRUE(std::isnan(m.ate_rmse_m));
  EXPECT_EQ(m.poses_matched, 0u);
}

TEST(MetricsJson, NanIsNullAndNumbersRoundTrip) {
  const auto gt = curved_path();
  auto est = gt;
  for (auto& p : est) p.p_G_I.x() += 0.125;
  const std::string j =
      fl::metrics_json_members(fl::evaluate_odometry(est, gt, control_points(gt, 2)));
  EXPECT_NE(j.find("\"avg_err_m\": 0.125,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"control_points_used\": 2,"), std::string::npos) << j;
  EXPECT_NE(j.find("{\"id\": 1, \"t\": 3.5, \"error_m\": 0.125}"), std::string::npos) << j;
  const std::string empty = fl::metrics_json_members(fl::evaluate_odometry({}, gt, {}));
  EXPECT_NE(empty.find("\"avg_err_m\": null,"), std::string::npos) << empty;
  EXPECT_EQ(fl::json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(std::stod(fl::json_number(0.1)), 0.1);
}
