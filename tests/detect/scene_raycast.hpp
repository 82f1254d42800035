#pragma once
// Ray-cast LiDAR scans of scenes made of axis-aligned rectangles (tests of detect/ and
// registration/): a featureless corridor, a ribbed tunnel and a furnished room.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace fire_livwo {
namespace test {

// An axis-aligned rectangle in the scene frame C: the plane x_axis = c, bounded on the two other
// axes by [lo, hi].
struct Rect {
  int axis;
  double c;
  Eigen::Vector3d lo, hi;  // bounds; the entry on `axis` is ignored
};

// Nearest hit along the ray o + t·d (t in (0, max_range]); false when nothing is hit.
inline bool cast(const std::vector<Rect>& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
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

inline Rect rect(int axis, double c, Eigen::Vector3d lo, Eigen::Vector3d hi) {
  return Rect{axis, c, lo, hi};
}

// Tunnel along x: walls y = ±2, floor z = −1.5, roof z = +1.5, 200 m long.
inline std::vector<Rect> corridor() {
  const double L = 100.0, W = 2.0, H = 1.5;
  return {rect(1, -W, {-L, 0, -H}, {L, 0, H}), rect(1, W, {-L, 0, -H}, {L, 0, H}),
          rect(2, -H, {-L, -W, 0}, {L, W, 0}), rect(2, H, {-L, -W, 0}, {L, W, 0})};
}

// The same tunnel with 0.4 m deep, 0.3 m thick ribs on both walls every 3 m (faces facing ±x).
inline std::vector<Rect> ribbed_tunnel() {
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
inline std::vector<Rect> room() {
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

// A spinning LiDAR at `origin_C` in the scene (body frame rotated by R_C_I in the scene), azimuth
// step `daz_deg` starting at `az0_deg`, 32 beams in [−30°, +30°] elevation, 1.5 cm range noise.
// Returns sensor-frame points (= body frame; identity extrinsic).
inline std::vector<Eigen::Vector3d> scan(
    const std::vector<Rect>& scene, const Eigen::Matrix3d& R_C_I, double az0_deg, double daz_deg,
    unsigned seed, const Eigen::Vector3d& origin_C = Eigen::Vector3d::Zero()) {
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
      if (!cast(scene, origin_C, R_C_I * d_I, 40.0, hit)) continue;
      const Eigen::Vector3d p_I = R_C_I.transpose() * (hit - origin_C);
      out.push_back(p_I + g(rng) * d_I);
    }
  }
  return out;
}

}  // namespace test
}  // namespace fire_livwo
