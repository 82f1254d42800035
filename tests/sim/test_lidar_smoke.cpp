// The LiDAR in smoke against its calibration (docs/simulator.md, "LiDAR in smoke"): smoke echoes
// by visibility bin, their range histogram, the blind zone, and the overlap of smoke and coal
// intensities. Homogeneous smoke of visible β = 3.912 / V (Koschmieder) in the `smoke` tunnel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <fire_livwo/sim/lidar_model.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

/// Points of `scans` scans taken at path position 12 m of the `smoke` tunnel in homogeneous smoke
/// of visibility V (β_L = 0.6·3.912/V); all returns of every scan.
struct SmokeRun {
  int beams = 0, smoke = 0, wall = 0;
  std::vector<double> smoke_range, smoke_intensity, wall_range, wall_intensity;
  std::vector<double> coal_intensity;  // wall points off the coal walls (material kWall)
};

SmokeRun run_in_smoke(double visibility_m, int scans,
                      LidarReturnMode mode = LidarReturnMode::kFirst, std::uint64_t seed = 7) {
  Scenario sc = resolve_scenario("smoke");
  sc.seed = seed;
  sc.lidar.return_mode = mode;
  sc.lidar.points_per_scan = 4000;
  if (const char* e = std::getenv("FIRE_LIVWO_SMOKE_S"))
    sc.lidar.smoke_lidar_ratio_sr = std::atof(e);
  if (const char* e = std::getenv("FIRE_LIVWO_SMOKE_K"))
    sc.lidar.smoke_fluctuation_shape = std::atof(e);
  if (const char* e = std::getenv("FIRE_LIVWO_OVERLAP")) sc.lidar.full_overlap_m = std::atof(e);
  sc.smoke.clear();
  const Trajectory traj(sc);
  const World world(sc);
  const double beta = visibility_m > 0.0 ? 3.912 / visibility_m : 0.0;
  const SmokeField smoke = SmokeField::uniform(beta, 0.75, 0.6);
  LidarSimulator lidar(sc, world, smoke, traj.centre_line());
  const double t0 = traj.time_at_s(12.0);
  SmokeRun out;
  const Eigen::Isometry3d T_I_L = sc.calibration.T_I_L;
  for (int k = 0; k < scans; ++k) {
    const double t = t0 + 0.1 * k;
    LidarScanStats st;
    const LidarScan scan = lidar.scan(
        t, [&traj](double tt) { return traj.at(tt); }, &st);
    out.beams += st.beams;
    for (const LidarPoint& p : scan.points) {
      const double r = p.p_L.cast<double>().norm();
      if (p.label == static_cast<std::uint8_t>(PointLabel::kSmoke)) {
        ++out.smoke;
        out.smoke_range.push_back(r);
        out.smoke_intensity.push_back(p.intensity);
      } else {
        ++out.wall;
        out.wall_range.push_back(r);
        out.wall_intensity.push_back(p.intensity);
        // Is it a coal wall? Re-cast the beam from the pose at the point's time.
        const TrajectoryState x = traj.at(t + p.time_offset);
        const Eigen::Vector3d o = x.p_G_I + x.R_G_I * T_I_L.translation();
        const Eigen::Vector3d d = (x.R_G_I * T_I_L.linear() * p.p_L.cast<double>()).normalized();
        RayHit hit;
        if (world.intersect(o, d, 200.0, hit) && hit.material == Material::kWall &&
            hit.texture == WallTexture::kRich) {
          out.coal_intensity.push_back(p.intensity);
        }
      }
    }
  }
  return out;
}

double fraction_below(const std::vector<double>& v, double x) {
  return static_cast<double>(std::count_if(v.begin(), v.end(), [x](double a) { return a < x; })) /
         std::max<double>(1.0, static_cast<double>(v.size()));
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

/// FIRE_LIVWO_PRINT_CALIBRATION=1 prints the table of docs/simulator.md.
TEST(LidarSmoke, CalibrationTable) {
  if (!std::getenv("FIRE_LIVWO_PRINT_CALIBRATION"))
    GTEST_SKIP() << "set FIRE_LIVWO_PRINT_CALIBRATION=1";
  for (double V : {0.0, 100.0, 60.0, 30.0, 20.0, 10.0, 6.0, 4.0, 3.0, 2.0, 1.5}) {
    const SmokeRun r = run_in_smoke(V, 5);
    std::printf(
        "V %6.1f  smoke %5.1f %%  wall %5.1f %%  smoke r q10/50/90 %.2f %.2f %.2f  frac r<3 %.2f  "
        "I smoke q50/q90 %.1f %.1f  wall I q10/50 %.1f %.1f  coal I q10/50 %.1f %.1f  wall r q90 "
        "%.1f coal n %zu\n",
        V, 100.0 * r.smoke / r.beams, 100.0 * r.wall / r.beams, quantile(r.smoke_range, 0.1),
        quantile(r.smoke_range, 0.5), quantile(r.smoke_range, 0.9),
        1.0 - fraction_below(r.smoke_range, 1.0) - (1.0 - fraction_below(r.smoke_range, 3.0)),
        quantile(r.smoke_intensity, 0.5), quantile(r.smoke_intensity, 0.9),
        quantile(r.wall_intensity, 0.1), quantile(r.wall_intensity, 0.5),
        quantile(r.coal_intensity, 0.1), quantile(r.coal_intensity, 0.5),
        quantile(r.wall_range, 0.9), r.coal_intensity.size());
  }
}

TEST(LidarSmoke, SameSeedSameScanWithLabels) {
  const SmokeRun a = run_in_smoke(10.0, 2), b = run_in_smoke(10.0, 2);
  ASSERT_EQ(a.smoke_range, b.smoke_range);
  ASSERT_EQ(a.wall_range, b.wall_range);
  EXPECT_EQ(a.smoke_intensity, b.smoke_intensity);
  const SmokeRun c = run_in_smoke(10.0, 2, LidarReturnMode::kFirst, 8);
  EXPECT_NE(a.smoke_range, c.smoke_range);  // the seed matters
}

TEST(LidarSmoke, EchoFractionByVisibilityWithinCalibratedBands) {
  // Calibrated bands (docs/simulator.md, "LiDAR in smoke"): 20 000 beams per bin.
  struct Bin {
    double visibility_m, lo, hi;
  };
  for (const Bin& b : {Bin{0.0, 0.0, 0.0}, Bin{100.0, 0.0, 0.005}, Bin{60.0, 0.0, 0.01},
                       Bin{30.0, 0.02, 0.12}, Bin{10.0, 0.18, 0.40}, Bin{3.0, 0.0, 0.02}}) {
    const SmokeRun r = run_in_smoke(b.visibility_m, 5);
    const double f = static_cast<double>(r.smoke) / r.beams;
    EXPECT_GE(f, b.lo) << "V " << b.visibility_m;
    EXPECT_LE(f, b.hi) << "V " << b.visibility_m;
  }
  // Denser smoke always costs wall points: the LiDAR degrades with density.
  EXPECT_GT(run_in_smoke(30.0, 2).wall, 1.3 * run_in_smoke(3.0, 2).wall);
}

TEST(LidarSmoke, EchoesClusterBetweenOneAndThreeMetres) {
  const SmokeRun r = run_in_smoke(10.0, 5);
  ASSERT_GT(r.smoke_range.size(), 1000u);
  EXPECT_GT(1.0 - fraction_below(r.smoke_range, 1.0) - (1.0 - fraction_below(r.smoke_range, 3.0)),
            0.95);
  EXPECT_GT(quantile(r.smoke_range, 0.5), 1.5);
  EXPECT_LT(quantile(r.smoke_range, 0.5), 2.6);
}

TEST(LidarSmoke, NoReturnUnderOneMetre) {
  for (double V : {0.0, 30.0, 10.0, 4.0}) {
    for (auto mode : {LidarReturnMode::kFirst, LidarReturnMode::kDual}) {
      const SmokeRun r = run_in_smoke(V, 2, mode);
      ASSERT_GT(r.wall_range.size(), 1000u);
      EXPECT_GE(*std::min_element(r.wall_range.begin(), r.wall_range.end()), 1.0) << V;
      if (!r.smoke_range.empty()) {
        EXPECT_GE(*std::min_element(r.smoke_range.begin(), r.smoke_range.end()), 1.0) << V;
      }
    }
  }
}

TEST(LidarSmoke, SmokeAndCoalOverlapInIntensityAndRange) {
  // Moderate smoke (V = 6 m): the smoke echoes are barely above threshold and report the
  // reflectivity of a black target; so do coal walls a few metres into the smoke.
  const SmokeRun r = run_in_smoke(6.0, 5);
  ASSERT_GT(r.smoke_intensity.size(), 1000u);
  ASSERT_GT(r.coal_intensity.size(), 1000u);
  const double smoke_below_1 = fraction_below(r.smoke_intensity, 1.0);
  const double coal_below_1 = fraction_below(r.coal_intensity, 1.0);
  EXPECT_GT(smoke_below_1, 0.99);
  // An intensity gate that removes the smoke removes a large share of the coal as well ...
  EXPECT_GT(coal_below_1, 0.2);
  // ... and no gate is clean: where the coal keeps 90 %, most smoke passes or the coal is cut.
  const double gate = quantile(r.coal_intensity, 0.1);
  EXPECT_LE(gate, 1.0);
  // A range cut at 3 m that removes the smoke also removes the near coal and floor.
  EXPECT_GT(fraction_below(r.wall_range, 3.0), 0.25);
  std::printf("V 6: smoke I<1 %.3f, coal I<1 %.3f, coal q10 %.1f, walls r<3 %.3f\n", smoke_below_1,
              coal_below_1, gate, fraction_below(r.wall_range, 3.0));
}

TEST(LidarSmoke, StrongestModeKeepsTheWallWhereItOutshinesTheSmoke) {
  const SmokeRun first = run_in_smoke(10.0, 3, LidarReturnMode::kFirst);
  const SmokeRun strongest = run_in_smoke(10.0, 3, LidarReturnMode::kStrongest);
  const SmokeRun dual = run_in_smoke(10.0, 3, LidarReturnMode::kDual);
  EXPECT_LT(strongest.smoke, 0.5 * first.smoke);
  EXPECT_GT(strongest.wall, first.wall);
  EXPECT_GE(dual.wall + dual.smoke, first.wall + first.smoke);
  EXPECT_GE(dual.smoke, first.smoke - first.smoke / 20);
}

}  // namespace
}  // namespace fire_livwo
