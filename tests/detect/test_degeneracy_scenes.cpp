// The detector on simulated LiDAR scans, through the whole chain the odometry uses: a ray-cast
// scan builds a VoxelMap, a second scan (other rays, other noise) is associated with find_plane(),
// and the matched (point, plane normal, σ) triples build H_G.
//  - a straight featureless corridor (two walls, floor, roof): nothing constrains the axis, so
//    O_G exceeds the threshold and v_p3 lies along the corridor;
//  - the same tunnel with support ribs every 3 m, and a furnished room: below the threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

// An axis-aligned rectangle in the scene frame C: the plane x_axis = c, bounded on the two other
// axes by [lo, hi].
struct Rect {
  int axis;
  double c;
  Eigen::Vector3d lo, hi;  // bounds; the entry on `axis` is ignored
};

// Nearest hit along the ray o + t·d (t in (0, max_range]); false when nothing is hit.
bool cast(const std::vector<Rect>& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
          double max_range, Eigen::Vector3d& hit) {
  double best = max_range;
  bool found = false;
  for (const Rect& r : scene) {
    if (std::abs(d[r.axis]) < 1e-12) continue;
    const double t = (r.c - o[r.axis]) / d[r.axis];
    if (!(t > 0.05) || t >= best) continue;
    const Eigen::Vector3d p = o + t * d;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      if (a != r.axis && (p[a] < r.lo[a] || p[a] > r.hi[a])) inside = false;
    }
    if (inside) {
      best = t;
      hit = p;
      found = true;
    }
  }
  return found;
}

Rect rect(int axis, double c, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  return Rect{axis, c, lo, hi};
}

// Tunnel along x: walls y = ±2, floor z = −1.5, roof z = +1.5, 200 m long.
std::vector<Rect> corridor() {
  const double L = 100.0, W = 2.0, H = 1.5;
  return {rect(1, -W, {-L, 0, -H}, {L, 0, H}), rect(1, W, {-L, 0, -H}, {L, 0, H}),
          rect(2, -H, {-L, -W, 0}, {L, W, 0}), rect(2, H, {-L, -W, 0}, {L, W, 0})};
}

// The same tunnel with 0.4 m deep, 0.3 m thick ribs on both walls every 3 m (faces facing ±x).
std::vector<Rect> ribbed_tunnel() {
  std::vector<Rect> s = corridor();
  const double W = 2.0, H = 1.5, depth = 0.4, half = 0.15;
  for (int k = -30; k <= 30; ++k) {
    const double x = 3.0 * k + 1.4;
    for (const double side : {-1.0, 1.0}) {
      const double y_in = side * (W - depth);
      const Eigen::Vector3d lo(0, std::min(y_in, side * W), -H), hi(0, std::max(y_in, side * W), H);
      s.push_back(rect(0, x - half, lo, hi));
      s.push_back(rect(0, x + half, lo, hi));
      s.push_back(rect(1, y_in, {x - half, 0, -H}, {x + half, 0, H}));
    }
  }
  return s;
}

// A 10 m × 8 m × 4 m room with a 1.5 m cube standing in it.
std::vector<Rect> room() {
  std::vector<Rect> s = {
      rect(0, -5, {0, -4, -1.5}, {0, 4, 2.5}), rect(0, 5, {0, -4, -1.5}, {0, 4, 2.5}),
      rect(1, -4, {-5, 0, -1.5}, {5, 0, 2.5}), rect(1, 4, {-5, 0, -1.5}, {5, 0, 2.5}),
      rect(2, -1.5, {-5, -4, 0}, {5, 4, 0}),   rect(2, 2.5, {-5, -4, 0}, {5, 4, 0})};
  const Eigen::Vector3d b0(1.5, 0.5, -1.5), b1(3.0, 2.0, 0.0);
  for (int a = 0; a < 3; ++a) {
    for (const double c : {b0[a], b1[a]}) s.push_back(rect(a, c, b0, b1));
  }
  return s;
}

// A spinning LiDAR at the scene origin (body frame rotated by R_C_I in the scene), azimuth step
// `daz_deg` starting at `az0_deg`, 32 beams in [−30°, +30°] elevation, 1.5 cm range noise. Returns
// sensor-frame points (= body frame; identity extrinsic).
std::vector<Eigen::Vector3d> scan(const std::vector<Rect>& scene, const Eigen::Matrix3d& R_C_I,
                                  double az0_deg, double daz_deg, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 0.015);
  std::vector<Eigen::Vector3d> out;
  const double deg = M_PI / 180.0;
  for (double az = az0_deg; az < 360.0; az += daz_deg) {
    for (int b = 0; b < 32; ++b) {
      const double el = (-30.0 + 60.0 * b / 31.0) * deg;
      const Eigen::Vector3d d_I(std::cos(el) * std::cos(az * deg),
                                std::cos(el) * std::sin(az * deg), std::sin(el));
      Eigen::Vector3d hit;
      if (!cast(scene, Eigen::Vector3d::Zero(), R_C_I * d_I, 40.0, hit)) continue;
      const Eigen::Vector3d p_I = R_C_I.transpose() * hit;
      out.push_back(p_I + g(rng) * d_I);
    }
  }
  return out;
}

struct SceneResult {
  GeometricDegeneracyResult det;
  Eigen::Vector3d axis_G;  // the scene's x axis in G
  std::size_t matched = 0, points = 0;
};

SceneResult run_scene(const std::vector<Rect>& scene) {
  // The scene sits in G rotated (yaw 35°, pitch 4°) and shifted; the body is yawed 10° in it.
  const Eigen::Matrix3d R_G_C = so3::Exp(Eigen::Vector3d(0, 0, 35.0 * M_PI / 180)) *
                                so3::Exp(Eigen::Vector3d(0, 4.0 * M_PI / 180, 0));
  const Eigen::Matrix3d R_C_I = so3::Exp(Eigen::Vector3d(0, 0, 10.0 * M_PI / 180));
  ScanPose pose;
  pose.R_G_I = R_G_C * R_C_I;
  pose.p_G_I = Eigen::Vector3d(5.0, -3.0, 1.0);

  VoxelMap map;
  LidarNoiseModel lidar;
  lidar.range_sigma_m = 0.015;
  map.insert_scan(scan(scene, R_C_I, 0.0, 0.4, 1), lidar, pose);
  map.insert_scan(scan(scene, R_C_I, 0.2, 0.4, 2), lidar, pose);

  SceneResult out;
  out.axis_G = R_G_C.col(0);
  GeometricHessianAccumulator acc;
  const std::vector<Eigen::Vector3d> query = scan(scene, R_C_I, 0.1, 0.8, 3);
  out.points = query.size();
  for (const Eigen::Vector3d& p_I : query) {
    const MapPoint m = to_world(p_I, lidar.covariance(p_I), pose, PointSource::kLidar);
    PlaneMatch match;
    if (!map.find_plane(m, match)) continue;
    ++out.matched;
    acc.add_point(m.p_G, match.normal, std::sqrt(match.sigma_sq_m2), pose.R_G_I, pose.p_G_I);
  }
  out.det = GeometricDegeneracyDetector().evaluate(acc);
  return out;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180.0 / M_PI;
}

TEST(DegeneracyScenes, FeaturelessCorridorIsDegenerateAlongItsAxis) {
  const SceneResult s = run_scene(corridor());
  ASSERT_GT(s.matched, s.points / 2) << "matched " << s.matched << " of " << s.points;
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_TRUE(r.degenerate) << "O_G " << r.observability;
  EXPECT_GT(r.observability, r.threshold);
  EXPECT_GT(r.s_p(), 40.0) << "s_p " << r.s_p() << " s_r " << r.s_r();
  EXPECT_LT(angle_deg(r.v_p3(), s.axis_G), 10.0) << "v_p3 " << r.v_p3().transpose();
  RecordProperty("s_p", std::to_string(r.s_p()));
  RecordProperty("s_r", std::to_string(r.s_r()));
}

TEST(DegeneracyScenes, RibbedTunnelIsWellConstrained) {
  const SceneResult s = run_scene(ribbed_tunnel());
  ASSERT_GT(s.matched, s.points / 2);
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_FALSE(r.degenerate) << "O_G " << r.observability << " s_p " << r.s_p() << " s_r "
                             << r.s_r();
  EXPECT_LT(r.observability, 40.0);
}

TEST(DegeneracyScenes, FurnishedRoomIsWellConstrained) {
  const SceneResult s = run_scene(room());
  ASSERT_GT(s.matched, s.points / 2);
  const GeometricDegeneracyResult& r = s.det;
  EXPECT_FALSE(r.degenerate) << "O_G " << r.observability << " s_p " << r.s_p() << " s_r "
                             << r.s_r();
  EXPECT_LT(r.observability, 40.0);
}

}  // namespace
}  // namespace fire_livwo
