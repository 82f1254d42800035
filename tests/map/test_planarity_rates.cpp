// How often the planarity test of the map accepts random clouds (smoke-like returns, uniform in a
// node) and true planes, at the node sizes of the default octree (0.5 / 0.25 / 0.125 m) and the
// point counts at which each layer is first fitted (VoxelMapConfig::min_points_to_fit_at: 6, 11,
// 21 points). Realistic LiDAR noise (range σ 0.02 m, bearing 0.05°), nodes at 2–40 m in random
// directions, planes of random orientation (not within 10° of grazing), fixed seeds.
//
// The absolute test of VoxelMap/FAST-LIVO2 alone (λ0 < 0.0025 m²) is measured alongside, so the
// test shows what the noise-relative test changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include <fire_livwo/map/plane.hpp>
#include <fire_livwo/map/point_noise.hpp>
#include <fire_livwo/map/voxel_map_config.hpp>

namespace fire_livwo {
namespace {

struct Rates {
  double random = 0.0;  // fraction of random clouds accepted
  double plane = 0.0;   // fraction of noisy planes accepted
};

Rates measure(const PlanarityTest& test, double leaf_m, int n_points, int trials, unsigned seed) {
  const LidarNoiseModel lidar;  // 0.02 m, 0.05°
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto in_leaf = [&]() -> Eigen::Vector3d {
    return Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * leaf_m;
  };
  int random_ok = 0, plane_ok = 0;
  std::vector<MapPoint> pts(static_cast<std::size_t>(n_points));
  for (int t = 0; t < trials; ++t) {
    const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d c = (2.0 + 38.0 * u01(rng)) * dir;  // sensor at the origin
    for (auto& m : pts) {
      m.p_G = c + in_leaf();
      m.cov_G = lidar.covariance(m.p_G);
    }
    random_ok += fit_plane(pts.data(), pts.size(), test).is_plane ? 1 : 0;

    Eigen::Vector3d n;
    do {
      n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    } while (std::abs(n.dot(dir)) < std::cos(80.0 * M_PI / 180.0));
    for (auto& m : pts) {
      Eigen::Vector3d p;
      do {  // uniform on the plane's section through the leaf
        p = in_leaf();
        p -= n * n.dot(p);
      } while (p.cwiseAbs().maxCoeff() > 0.5 * leaf_m);
      p += c;
      const Eigen::Matrix3d L = lidar.covariance(p).llt().matrixL();
      m.p_G = p + L * Eigen::Vector3d(g(rng), g(rng), g(rng));
      m.cov_G = lidar.covariance(m.p_G);
    }
    plane_ok += fit_plane(pts.data(), pts.size(), test).is_plane ? 1 : 0;
  }
  const Rates r{static_cast<double>(random_ok) / trials, static_cast<double>(plane_ok) / trials};
  std::printf("leaf %.3f m, %d points, noise k %.1f: random clouds %.1f %%, planes %.1f %%\n",
              leaf_m, n_points, test.min_eigenvalue_noise_k, 100.0 * r.random, 100.0 * r.plane);
  return r;
}

constexpr int kTrials = 4000;

class PlanarityRates : public ::testing::Test {
 protected:
  VoxelMapConfig cfg_;
  PlanarityTest ours_ = cfg_.planarity();
  PlanarityTest absolute_ = [this] {
    PlanarityTest t = cfg_.planarity();
    t.min_eigenvalue_noise_k = 0.0;  // VoxelMap's absolute test (+ our λ1 checks)
    return t;
  }();
  int points_at(int layer) const { return cfg_.min_points_to_fit_at(layer) + 1; }
};

// Measured (seeds as below): ours random 13.5 %, planes 94.2 %; absolute only random 29.9 %.
TEST_F(PlanarityRates, RootNodes) {
  ASSERT_EQ(points_at(0), 6);
  const Rates r = measure(ours_, 0.5, points_at(0), kTrials, 1);
  const Rates a = measure(absolute_, 0.5, points_at(0), kTrials, 1);
  EXPECT_LT(r.random, 0.16);
  EXPECT_GT(r.plane, 0.92);
  EXPECT_GT(a.random, 0.25);            // the absolute test alone accepts a quarter of clouds
  EXPECT_LT(r.random, 0.6 * a.random);  // ... and the noise test removes most of them
  EXPECT_GT(r.plane, a.plane - 0.01);   // without losing planes
}

// Measured: ours random 10.5 %, planes 83.1 % (11 points); at 21 points random 0.8 %, planes
// 93.5 %. With 6 points (VoxelMap's count at every layer) the absolute test accepts 51.7 % of
// clouds and ours 36.6 %: hence more points at finer layers.
TEST_F(PlanarityRates, HalfMetreSplitNodes) {
  ASSERT_EQ(points_at(1), 11);
  const Rates r = measure(ours_, 0.25, points_at(1), kTrials, 2);
  EXPECT_LT(r.random, 0.12);
  EXPECT_GT(r.plane, 0.78);
  const Rates six = measure(ours_, 0.25, 6, kTrials, 2);
  const Rates six_abs = measure(absolute_, 0.25, 6, kTrials, 2);
  EXPECT_GT(six_abs.random, 0.45);
  EXPECT_GT(six.random, 3.0 * r.random);
  const Rates r21 = measure(ours_, 0.25, 21, kTrials, 3);
  EXPECT_LT(r21.random, 0.02);
  EXPECT_GT(r21.plane, 0.90);
}

// Measured: ours random 0.8 %, planes 32.4 % (21 points): a 0.125 m patch beyond ~15 m is not
// resolvable against 0.05° bearing noise (λ1 is below 4× the noise along u1), and the test says
// so instead of accepting it; with 6 points 14.2 % of clouds pass against 16.1 % of planes.
TEST_F(PlanarityRates, QuarterMetreSplitNodes) {
  ASSERT_EQ(points_at(2), 21);
  const Rates r = measure(ours_, 0.125, points_at(2), kTrials, 4);
  EXPECT_LT(r.random, 0.02);
  EXPECT_GT(r.plane, 0.25);
  const Rates six = measure(ours_, 0.125, 6, kTrials, 4);
  EXPECT_GT(six.random, 0.10);
  EXPECT_GT(r.plane / std::max(r.random, 1e-3), 10.0);  // planes ≫ clouds at 21 points
  EXPECT_LT(six.plane / six.random, 2.0);               // at 6 points hardly distinguishable
}

}  // namespace
}  // namespace fire_livwo
