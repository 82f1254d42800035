// How often the planarity test of the map accepts random clouds (smoke echoes) and true planes, at
// every node size of the default octree (voxel_size_m / 2^l for l = 0..max_layer: 0.5 / 0.25 m)
// and the point count at which each layer is first fitted (min_points_to_fit_at(l) + 1: 6 / 13).
// Target (issue 7, §3): ≈ 3 % of random clouds against ≥ 98 % of planes. Fixed seeds; LiDAR noise
// of point_noise.hpp (range σ 0.02 m, bearing 0.05°), sensor at the origin.
//
// What the nodes hold:
// - smoke: points uniform in the node (a volume), the node at 0.5–10 m in a random direction.
//   Smoke echoes come from near the sensor: the first scattering lies at an exponential distance
//   of mean 1/β_lidar (1.7 m at the mine's densest smoke, sim/lidar_model.cpp), beyond the 0.5 m
//   blind zone.
// - planes: uniform on the plane's section through the node centre, random orientation not within
//   10° of grazing, the node at 2–20 m (tunnel walls; a wall echo beyond ~20 m at oblique incidence
//   is below the simulated detection threshold), each point displaced by its own noise.
//
// The statistics: for a plane N·λ0 / mean σ_n² ≈ χ²(N−3) (σ_n² = u0ᵀ C u0), so λ0 < 3·mean σ_n²
// keeps ≥ 99.9 % of planes from 6 points on (χ²(3) > 18 has p = 4e-4), with margin for noise the
// model does not carry (roughness, scan-to-scan pose error). A random cloud has λ0 ~ L²·f_N, and
// P(f_N < ε) shrinks like ε^((N−3)/2): the separation comes from N, and from (L/σ)², the node
// edge over the noise. Hence 13 points at 0.25 m; the root keeps VoxelMap's 6 (what one
// downsampled scan gives a 0.5 m voxel), at 3.7 % of clouds.
// At 0.125 m (L/σ_r ≈ 6) a plane facing the sensor is a slab of σ 2 cm in a 12.5 cm node:
// λ0/λ1 ≈ 0.3 for the plane itself, the shape a random 21-point cloud has, so no test tells them
// apart (measured below); the default octree stops at 0.25 m (max_layer 1).
//
// Measured (seeds below, 10 000 nodes each): root 0.5 m / 6 points: smoke 3.8 %, planes 98.6 %;
// 0.25 m / 13 points: smoke 0.8 %, planes 98.8 %. The absolute test of VoxelMap alone
// (λ0 < 0.0025 m², with our λ1 conditions) accepts 30.2 % / 13.5 % of the same clouds.
#include <gtest/gtest.h>

#include <algorithm>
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

struct Ranges {
  double smoke_min_m = 0.5, smoke_max_m = 10.0;  // node centre of a random cloud
  double plane_min_m = 2.0, plane_max_m = 20.0;  // node centre of a plane
};

Rates measure(const PlanarityTest& test, double leaf_m, int n_points, int trials, unsigned seed,
              const Ranges& ranges = Ranges{}) {
  const LidarNoiseModel lidar;  // 0.02 m, 0.05°
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto in_leaf = [&]() -> Eigen::Vector3d {
    return Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * leaf_m;
  };
  const auto direction = [&]() -> Eigen::Vector3d {
    return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  };
  int random_ok = 0, plane_ok = 0;
  std::vector<MapPoint> pts(static_cast<std::size_t>(n_points));
  for (int t = 0; t < trials; ++t) {
    const Eigen::Vector3d c_smoke =
        (ranges.smoke_min_m + (ranges.smoke_max_m - ranges.smoke_min_m) * u01(rng)) * direction();
    for (auto& m : pts) {
      m.p_G = c_smoke + in_leaf();
      m.cov_G = lidar.covariance(m.p_G);
    }
    random_ok += fit_plane(pts.data(), pts.size(), test).is_plane ? 1 : 0;

    const Eigen::Vector3d dir = direction();
    const Eigen::Vector3d c =
        (ranges.plane_min_m + (ranges.plane_max_m - ranges.plane_min_m) * u01(rng)) * dir;
    Eigen::Vector3d n;
    do {
      n = direction();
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
  std::printf(
      "leaf %.3f m, %2d points, noise k %.1f, clouds at %.1f-%.0f m, planes at %.0f-%.0f m: "
      "random clouds %.1f %%, planes %.1f %%\n",
      leaf_m, n_points, test.min_eigenvalue_noise_k, ranges.smoke_min_m, ranges.smoke_max_m,
      ranges.plane_min_m, ranges.plane_max_m, 100.0 * r.random, 100.0 * r.plane);
  return r;
}

constexpr int kTrials = 10000;

class PlanarityRates : public ::testing::Test {
 protected:
  VoxelMapConfig cfg_;
  PlanarityTest ours_ = cfg_.planarity();
  PlanarityTest absolute_ = [this] {
    PlanarityTest t = cfg_.planarity();
    t.min_eigenvalue_noise_k = 0.0;  // VoxelMap's absolute test (+ our λ1 checks)
    return t;
  }();
  double leaf_at(int layer) const { return cfg_.voxel_size_m / std::ldexp(1.0, layer); }
  int points_at(int layer) const { return cfg_.min_points_to_fit_at(layer) + 1; }
};

// The target at every node size of the default octree, at its first-fit count.
TEST_F(PlanarityRates, TargetAtEveryLayerOfTheDefaultOctree) {
  ASSERT_EQ(cfg_.max_layer, 1);
  ASSERT_EQ(points_at(0), 6);
  ASSERT_EQ(points_at(1), 13);
  for (int layer = 0; layer <= cfg_.max_layer; ++layer) {
    const auto seed = static_cast<unsigned>(11 + layer);
    const Rates r = measure(ours_, leaf_at(layer), points_at(layer), kTrials, seed);
    // ≈ 3 %: the root, at VoxelMap's 6 points, measures 3.8 %.
    EXPECT_LE(r.random, layer == 0 ? 0.04 : 0.03) << "layer " << layer;
    EXPECT_GE(r.plane, 0.98) << "layer " << layer;
    const Rates a = measure(absolute_, leaf_at(layer), points_at(layer), kTrials, seed);
    EXPECT_GT(a.random, 0.10) << "layer " << layer;  // the absolute test alone accepts smoke
    EXPECT_GE(r.plane, a.plane - 0.005) << "layer " << layer;  // ... ours costs no plane
  }
}

// The reference point, 0.25 m / 11 points (more than 10): the clouds are inside the
// target, the planes just below it (the λ1 > 4× noise condition still rejects some small
// samples of far patches), one reason for 13. With 6 points, VoxelMap's count at every layer, a
// fifth of the clouds pass: hence more points at finer layers.
TEST_F(PlanarityRates, FewerPointsPassMoreClouds) {
  const Rates r = measure(ours_, 0.25, 11, kTrials, 21);  // measured 1.8 %, 97.4 %
  EXPECT_LE(r.random, 0.03);
  EXPECT_GE(r.plane, 0.96);
  const Rates six = measure(ours_, 0.25, 6, kTrials, 22);  // measured 20.0 %, 83.3 %
  EXPECT_GT(six.random, 0.15);
  EXPECT_LT(six.plane, 0.90);
  // The root at VoxelMap's 6 points against 7: the 7th point divides the clouds by 3, but one
  // downsampled scan gives a 0.5 m voxel ≈ 6 points (docs/map.md).
  const Rates root6 = measure(ours_, 0.5, 6, kTrials, 23);  // measured 3.7 %, 98.7 % (7: 1.2 %)
  EXPECT_GT(root6.random, 2.0 * measure(ours_, 0.5, 7, kTrials, 23).random);
}

// Clutter far from the sensor (2–40 m) and planes out to 40 m: where the bearing noise
// (3.5 cm at 40 m) is no longer small against the node, both rates degrade. Not smoke (which
// echoes within a few metres), but bounded so that a change is seen.
TEST_F(PlanarityRates, FarNodesDegradeGracefully) {
  Ranges far;
  far.smoke_min_m = 2.0;
  far.smoke_max_m = 40.0;
  far.plane_max_m = 40.0;
  const Rates root = measure(ours_, leaf_at(0), points_at(0), kTrials, 31, far);
  EXPECT_LT(root.random, 0.16);  // measured 12.9 % (7 points: 6.6 %)
  EXPECT_GT(root.plane, 0.92);   // measured 94.2 %
  const Rates half = measure(ours_, leaf_at(1), points_at(1), kTrials, 32, far);
  EXPECT_LT(half.random, 0.08);  // measured 5.3 %
  EXPECT_GT(half.plane, 0.83);   // measured 86.0 %: far 0.25 m patches have λ1 < 4× the noise
}

// Why the octree stops at 0.25 m: at 0.125 m no count separates planes from clouds. At 21 points
// clouds are rare but a third of the planes fail (λ1 > 3·λ0 and λ1 > 4× the noise along u1:
// a plane facing the sensor is 2 cm thick in a 12.5 cm node). Without the λ1-to-noise condition
// 12 % still fail λ1 > 3·λ0, and that ratio is what rejects the clouds here: the noise bound
// alone lets a quarter of them through (23 %, measured in a scratch run without both λ1 tests).
TEST_F(PlanarityRates, EighthMetreNodesAreNotResolvable) {
  const Rates r = measure(ours_, 0.125, 21, kTrials, 41);  // measured 1.1 %, 63.2 %
  EXPECT_LT(r.random, 0.03);
  EXPECT_LT(r.plane, 0.80);
  PlanarityTest no_mid = ours_;
  no_mid.min_mid_to_noise_ratio = 0.0;
  const Rates m = measure(no_mid, 0.125, 21, kTrials, 41);  // measured 1.1 %, 87.6 %
  EXPECT_LT(m.plane, 0.95);
}

}  // namespace
}  // namespace fire_livwo
