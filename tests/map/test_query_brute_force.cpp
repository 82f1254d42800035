// find_plane() against a brute-force scan over every exported plane, on random maps that straddle
// the origin (negative coordinates), including the neighbour-voxel fallback.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "map_test_utils.hpp"

#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

using test::iso_point;
using test::plane_patch;

// Per-axis distance (m) from p to the box of root voxel `k`; 0 inside. Computed from the box
// bounds in metres, independently of voxel_key_of().
Eigen::Vector3d box_distance(const Eigen::Vector3d& p, const VoxelKey& k, double vs) {
  const Eigen::Vector3d lo(static_cast<double>(k.x) * vs, static_cast<double>(k.y) * vs,
                           static_cast<double>(k.z) * vs);
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(vs);
  Eigen::Vector3d d;
  for (int a = 0; a < 3; ++a) d[a] = std::max({lo[a] - p[a], 0.0, p[a] - hi[a]});
  return d;
}

struct BruteResult {
  bool found = false;
  bool from_neighbor = false;
  const ExportedPlane* plane = nullptr;
  double d = 0.0, s2 = 0.0;
};

BruteResult brute_force(const std::vector<ExportedPlane>& planes, const Eigen::Vector3d& p,
                        const Eigen::Matrix3d& cov, const VoxelMapConfig& cfg) {
  BruteResult home, nb;
  double best_home = -1.0, best_nb = -1.0;
  for (const auto& e : planes) {
    const Eigen::Vector3d bd = box_distance(p, e.voxel, cfg.voxel_size_m);
    const bool inside = bd.isZero();
    // Neighbour: not the home box, and within the margin of it along every axis.
    const bool near = !inside && bd.maxCoeff() < cfg.neighbor_margin_m;
    if (!inside && !near) continue;
    PlaneMatch m;
    if (!match_plane(e.plane, p, cov, cfg.gate(), m)) continue;
    BruteResult& r = inside ? home : nb;
    double& best = inside ? best_home : best_nb;
    if (m.likelihood > best) {
      best = m.likelihood;
      r.found = true;
      r.plane = &e;
      r.d = m.distance_m;
      r.s2 = m.sigma_sq_m2;
    }
  }
  if (home.found) return home;
  nb.from_neighbor = nb.found;
  return nb;
}

TEST(QueryBruteForce, RandomMapsSamePlaneFound) {
  std::size_t total = 0, found = 0, via_neighbor = 0, negative = 0;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937 rng(seed);
    VoxelMapConfig cfg;
    VoxelMap map(cfg);
    std::uniform_real_distribution<double> uc(-4.0, 4.0), uh(0.05, 0.4);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<MapPoint> pts;
    for (int k = 0; k < 400; ++k) {
      const Eigen::Vector3d c(uc(rng), uc(rng), 0.5 * uc(rng));
      const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      const Eigen::Vector3d a = n.unitOrthogonal();
      const Eigen::Vector3d b = n.cross(a);
      auto patch = plane_patch(rng, c, a, b, uh(rng), uh(rng), 60, 0.004);
      pts.insert(pts.end(), patch.begin(), patch.end());
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    map.insert(pts);
    const auto planes = map.export_planes();
    ASSERT_GT(planes.size(), 300u);

    std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
    std::uniform_real_distribution<double> us(0.005, 0.03);
    for (int q = 0; q < 3000; ++q) {
      Eigen::Vector3d p = pts[pick(rng)].p_G;
      p += us(rng) * Eigen::Vector3d(g(rng), g(rng), g(rng));
      // Every fifth query is pushed just across a face of its voxel so that the fallback runs.
      if (q % 5 == 0) {
        const int axis = q % 3;
        const double vs = cfg.voxel_size_m;
        const double lo = std::floor(p[axis] / vs) * vs;
        p[axis] = (q % 2 == 0) ? lo - 0.01 : lo + vs + 0.01;
      }
      const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * std::pow(us(rng), 2);
      PlaneMatch m;
      const bool ok = map.find_plane(p, cov, m);
      const BruteResult bf = brute_force(planes, p, cov, cfg);
      ++total;
      if (p.minCoeff() < 0.0) ++negative;
      ASSERT_EQ(ok, bf.found) << "query " << p.transpose();
      if (!ok) continue;
      ++found;
      if (m.from_neighbor) ++via_neighbor;
      EXPECT_EQ(m.from_neighbor, bf.from_neighbor);
      EXPECT_EQ(m.voxel, bf.plane->voxel);
      EXPECT_EQ(m.layer, bf.plane->layer);
      EXPECT_EQ(m.center, bf.plane->plane.center);
      EXPECT_EQ(m.normal, bf.plane->plane.normal);
      EXPECT_DOUBLE_EQ(m.distance_m, bf.d);
      EXPECT_DOUBLE_EQ(m.sigma_sq_m2, bf.s2);
    }
  }
  // The comparison covered what it claims to cover.
  EXPECT_GT(found, total / 3);
  EXPECT_GT(via_neighbor, 100u);
  EXPECT_GT(negative, total / 2);
}

// find_plane_within(): the most likely gated plane over every root voxel meeting the query cube,
// against a brute-force scan of every exported plane whose voxel box meets the cube.
TEST(QueryBruteForce, WideQueryMatchesBruteForce) {
  std::mt19937 rng(77);
  VoxelMapConfig cfg;
  VoxelMap map(cfg);
  std::uniform_real_distribution<double> uc(-3.0, 3.0), uh(0.05, 0.4);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<MapPoint> pts;
  for (int k = 0; k < 250; ++k) {
    const Eigen::Vector3d c(uc(rng), uc(rng), uc(rng));
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d a = n.unitOrthogonal();
    auto patch = plane_patch(rng, c, a, n.cross(a), uh(rng), uh(rng), 60, 0.004);
    pts.insert(pts.end(), patch.begin(), patch.end());
  }
  map.insert(pts);
  const auto planes = map.export_planes();
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  std::uniform_real_distribution<double> ur(0.0, 1.2), us(0.01, 0.3);
  std::size_t found = 0, outside_home = 0;
  for (int q = 0; q < 1500; ++q) {
    const Eigen::Vector3d p = pts[pick(rng)].p_G + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const double radius = ur(rng);
    const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * std::pow(us(rng), 2);
    double best = -1.0;
    const ExportedPlane* want = nullptr;
    for (const auto& e : planes) {
      if (box_distance(p, e.voxel, cfg.voxel_size_m).maxCoeff() > radius) continue;
      PlaneMatch m;
      if (match_plane(e.plane, p, cov, cfg.gate(), m) && m.likelihood > best) {
        best = m.likelihood;
        want = &e;
      }
    }
    PlaneMatch m;
    const bool ok = map.find_plane_within(p, cov, radius, m);
    ASSERT_EQ(ok, want != nullptr) << "query " << p.transpose() << " r " << radius;
    if (!ok) continue;
    ++found;
    EXPECT_EQ(m.voxel, want->voxel);
    EXPECT_EQ(m.center, want->plane.center);
    EXPECT_DOUBLE_EQ(m.likelihood, best);
    EXPECT_EQ(m.from_neighbor, m.voxel != voxel_key_of(p, cfg.voxel_size_m));
    outside_home += m.from_neighbor ? 1 : 0;
  }
  EXPECT_GT(found, 500u);
  EXPECT_GT(outside_home, 100u);  // the wide search reached beyond the home voxel
}

// The bug avoided: VoxelMap/FAST-LIVO2 compare the point in voxel units with the voxel centre in
// metres, so far from the origin the "near face" test always points the same way (at x = 10.52 m,
// 21.04 voxel units > 10.75 m + 0.125 m: they search voxel 22). A wall just below x = 10.5 m must
// be found from x = 10.52 m (voxel 21, near its lower face), and one just above x = -10.0 m from
// x = -10.02 m (voxel -21, near its upper face) — whether or not the home voxel exists.
TEST(QueryBruteForce, NeighbourFallbackLooksAcrossTheNearFace) {
  for (const double sgn : {1.0, -1.0}) {
    for (const bool home_exists : {false, true}) {
      VoxelMap map;
      std::mt19937 rng(9);
      // Wall x = const inside voxel 20 (x ∈ [10.0, 10.5)) or voxel -20 (x ∈ [-10.0, -9.5)).
      const double wall_x = sgn > 0 ? 10.45 : -9.95;
      const double query_x = sgn > 0 ? 10.52 : -10.02;  // next voxel, 2 cm past the face
      map.insert(plane_patch(rng, Eigen::Vector3d(wall_x, 3.25, -2.25), Eigen::Vector3d::UnitY(),
                             Eigen::Vector3d::UnitZ(), 0.24, 0.24, 40, 0.003));
      if (home_exists) {  // a few points, no plane, in the query's own voxel
        for (int i = 0; i < 3; ++i) {
          map.insert(iso_point(Eigen::Vector3d(query_x + sgn * 0.3, 3.1 + 0.1 * i, -2.4), 0.01));
        }
        ASSERT_TRUE(map.contains(voxel_key_of(Eigen::Vector3d(query_x, 3.25, -2.25), 0.5)));
      }
      ASSERT_EQ(map.export_planes().size(), 1u);
      const Eigen::Matrix3d wide = Eigen::Matrix3d::Identity() * 0.03 * 0.03;  // 3σ ≈ 9 cm
      PlaneMatch m;
      ASSERT_TRUE(map.find_plane(Eigen::Vector3d(query_x, 3.25, -2.25), wide, m))
          << "sign " << sgn << " home " << home_exists;
      EXPECT_TRUE(m.from_neighbor);
      EXPECT_EQ(m.voxel, (VoxelKey{sgn > 0 ? 20 : -20, 6, -5}));
      EXPECT_NEAR(std::abs(m.distance_m), 0.07, 0.01);
      // From inside the wall's own voxel the match is direct.
      ASSERT_TRUE(map.find_plane(Eigen::Vector3d(wall_x + 0.01, 3.25, -2.25), wide, m));
      EXPECT_FALSE(m.from_neighbor);
      // A margin of zero disables the fallback.
      VoxelMapConfig no_fallback;
      no_fallback.neighbor_margin_m = 0.0;
      VoxelMap map2(no_fallback);
      std::mt19937 rng2(9);
      map2.insert(plane_patch(rng2, Eigen::Vector3d(wall_x, 3.25, -2.25), Eigen::Vector3d::UnitY(),
                              Eigen::Vector3d::UnitZ(), 0.24, 0.24, 40, 0.003));
      EXPECT_FALSE(map2.find_plane(Eigen::Vector3d(query_x, 3.25, -2.25), wide, m));
    }
  }
}

}  // namespace
}  // namespace fire_livwo
