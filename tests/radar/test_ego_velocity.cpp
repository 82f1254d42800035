// EgoVelocityEstimator on synthetic scans with known velocity: consistency of the covariance
// (Monte Carlo), outliers flagged, zero velocity detected, bad geometry rejected, bad input
// handled, determinism.
#include <fire_livwo/radar/ego_velocity_estimator.hpp>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "radar/synthetic_radar_scan.hpp"

namespace fire_livwo {
namespace {

using test::synthetic_scan;
using test::SyntheticScanSpec;

TEST(EgoVelocity, RecoversTheVelocityWithin3SigmaWith30PercentOutliers) {
  // 200 scans, 40 static points + 17 movers (30 %), σ_d = 0.03 m/s: every scan estimated, the
  // error inside 3σ of its own covariance per axis in ≥ 97 % of the scans, mean NEES ≈ 3.
  EgoVelocityEstimator est;
  SyntheticScanSpec spec;
  spec.movers = 17;
  int ok = 0, within = 0;
  double nees_sum = 0.0, max_err = 0.0;
  std::size_t outliers = 0, outliers_flagged = 0, statics = 0, statics_kept = 0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const auto s = synthetic_scan(spec, seed);
    const EgoVelocityResult r = est.estimate(s.scan);
    if (r.status != EgoVelocityStatus::kOk) continue;
    ++ok;
    const Eigen::Vector3d e = r.v_R - spec.v_R;
    max_err = std::max(max_err, e.norm());
    nees_sum += e.dot(r.cov.inverse() * e);
    if ((e.array().abs() <= 3.0 * r.sigma().array()).all()) ++within;
    for (std::size_t i = 0; i < s.is_static.size(); ++i) {
      if (s.is_static[i]) {
        ++statics;
        statics_kept += r.inlier[i];
      } else {
        ++outliers;
        outliers_flagged += r.inlier[i] ? 0 : 1;
      }
    }
  }
  EXPECT_EQ(ok, 200);
  EXPECT_GE(within, 194) << "scans with every axis within 3 sigma";
  const double nees = nees_sum / ok;
  EXPECT_GT(nees, 2.0);
  EXPECT_LT(nees, 4.5);
  EXPECT_LT(max_err, 0.1);
  // Static points kept (threshold 0.15 = 5σ); movers flagged unless their random Doppler
  // happens to fall within ±0.15 m/s of a static one's (≈ 5 % of uniform ±3 m/s).
  EXPECT_GT(static_cast<double>(statics_kept) / static_cast<double>(statics), 0.99);
  EXPECT_GT(static_cast<double>(outliers_flagged) / static_cast<double>(outliers), 0.9);
}

TEST(EgoVelocity, OutliersFarFromTheModelAreAlwaysFlagged) {
  SyntheticScanSpec spec;
  spec.movers = 12;
  EgoVelocityEstimator est;
  for (unsigned seed = 300; seed < 320; ++seed) {
    const auto s = synthetic_scan(spec, seed);
    const EgoVelocityResult r = est.estimate(s.scan);
    ASSERT_EQ(r.status, EgoVelocityStatus::kOk);
    for (std::size_t i = 0; i < s.is_static.size(); ++i) {
      const auto& p = s.scan.points[i];
      const Eigen::Vector3d u = p.p_R.cast<double>().normalized();
      const double model_error = std::abs(static_cast<double>(p.doppler) + u.dot(spec.v_R));
      if (!s.is_static[i] && model_error > 0.3) {
        EXPECT_EQ(r.inlier[i], 0) << "seed " << seed;
      }
    }
  }
}

TEST(EgoVelocity, ZeroVelocityIsDetectedEvenWithMovingTargets) {
  SyntheticScanSpec spec;
  spec.v_R.setZero();
  spec.sigma_mps = 0.01;
  spec.movers = 8;  // people walking through the field of view (17 %)
  EgoVelocityEstimator est;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const EgoVelocityResult r = est.estimate(synthetic_scan(spec, seed).scan);
    ASSERT_EQ(r.status, EgoVelocityStatus::kZeroVelocity) << "seed " << seed;
    EXPECT_TRUE(r.zero_velocity());
    EXPECT_EQ(r.v_R, Eigen::Vector3d::Zero());
    EXPECT_NEAR(r.sigma().x(), 0.025, 1e-12);
    EXPECT_GE(r.inliers, 40u);
  }
  // Slow but moving (0.2 m/s forward) is not zero velocity.
  spec.v_R = Eigen::Vector3d(0.2, 0.0, 0.0);
  EXPECT_EQ(est.estimate(synthetic_scan(spec, 3).scan).status, EgoVelocityStatus::kOk);
}

TEST(EgoVelocity, DegenerateGeometryIsRejected) {
  EgoVelocityEstimator est;
  // All points in the horizontal plane (a 2D radar, or a flat elevation fan): v_z unobservable.
  SyntheticScanSpec flat;
  flat.max_elevation_rad = 0.0;
  const EgoVelocityResult r1 = est.estimate(synthetic_scan(flat, 5).scan);
  EXPECT_NE(r1.status, EgoVelocityStatus::kOk);
  EXPECT_FALSE(r1.usable());
  // One distant wall straight ahead (±1.5° cone): only the forward component is observable.
  SyntheticScanSpec cone;
  cone.max_azimuth_rad = 0.026;
  cone.max_elevation_rad = 0.026;
  const EgoVelocityResult r2 = est.estimate(synthetic_scan(cone, 6).scan);
  EXPECT_EQ(r2.status, EgoVelocityStatus::kIllConditioned);
  EXPECT_GT(r2.condition_number, 1e3);
  // A moderately narrow fan (±6° elevation) passes the condition test (cond ≈ 1/sin²6° ≈ 90·3)
  // but its vertical σ is large at σ_d = 0.1: rejected as too uncertain, or kept if σ ≤ 0.2.
  SyntheticScanSpec fan;
  fan.max_elevation_rad = 0.1;
  fan.sigma_mps = 0.1;
  const EgoVelocityResult r3 = est.estimate(synthetic_scan(fan, 7).scan);
  EXPECT_LT(r3.condition_number, 1e3);
  if (r3.status == EgoVelocityStatus::kOk) {
    EXPECT_LE(r3.sigma().maxCoeff(), 0.2);
  }
}

TEST(EgoVelocity, BadInputIsCountedNeverACrash) {
  EgoVelocityEstimator est;
  // Empty scan.
  EgoVelocityResult r = est.estimate(RadarScan{});
  EXPECT_EQ(r.status, EgoVelocityStatus::kTooFewPoints);
  EXPECT_EQ(r.points, 0u);
  // NaN / Inf points and a point at the origin are flagged and not used.
  SyntheticScanSpec spec;
  auto s = synthetic_scan(spec, 9);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  s.scan.points[0].p_R.x() = nan;
  s.scan.points[1].doppler = std::numeric_limits<float>::infinity();
  s.scan.points[2].p_R.setZero();
  r = est.estimate(s.scan);
  EXPECT_EQ(r.status, EgoVelocityStatus::kOk);
  EXPECT_EQ(r.points, s.scan.points.size() - 3);
  EXPECT_EQ(r.inlier[0] + r.inlier[1] + r.inlier[2], 0);
  EXPECT_LT((r.v_R - spec.v_R).norm(), 0.05);
  // All points garbage: no consensus, still no crash.
  RadarScan junk;
  for (int i = 0; i < 20; ++i) {
    RadarPoint p;
    p.p_R = Eigen::Vector3f(1.0f, 0.01f * static_cast<float>(i), 0.02f * static_cast<float>(i % 3));
    p.doppler = (i % 2 ? 5.0f : -5.0f) * static_cast<float>(i);
    junk.points.push_back(p);
  }
  r = est.estimate(junk);
  EXPECT_FALSE(r.usable());
  // Invalid configurations name the field.
  EgoVelocityConfig bad;
  bad.inlier_threshold_mps = -1.0;
  try {
    EgoVelocityEstimator e(bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inlier_threshold_mps"), std::string::npos);
  }
}

TEST(EgoVelocity, SameSeedSameResultWhateverCameBefore) {
  SyntheticScanSpec spec;
  spec.movers = 15;
  const auto a = synthetic_scan(spec, 11);
  const auto b = synthetic_scan(spec, 12);
  EgoVelocityEstimator e1, e2;
  const EgoVelocityResult r1 = e1.estimate(a.scan);
  (void)e2.estimate(b.scan);
  const EgoVelocityResult r2 = e2.estimate(a.scan);
  EXPECT_EQ(r1.v_R, r2.v_R);  // bit-identical
  EXPECT_EQ(r1.cov, r2.cov);
  EXPECT_EQ(r1.inlier, r2.inlier);
  EXPECT_EQ(r1.iterations, r2.iterations);
}

}  // namespace
}  // namespace fire_livwo
