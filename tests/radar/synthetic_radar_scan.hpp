#pragma once
// Synthetic radar scans with known ego velocity: static points at random directions inside the
// field of view with d = −u·v + N(0, σ²), and moving targets whose Doppler is uniform in ±3 m/s.
#include <fire_livwo/sensors/radar_scan.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace fire_livwo::test {

struct SyntheticScanSpec {
  Eigen::Vector3d v_R = Eigen::Vector3d(1.0, 0.2, -0.1);  // true radar velocity [m/s]
  int statics = 40;                                       // static points
  int movers = 0;                                         // outliers (moving, ghosts)
  double sigma_mps = 0.03;                                // Doppler noise of static points
  double max_azimuth_rad = 1.0;                           // ≈ 57°
  double max_elevation_rad = 0.35;                        // ≈ 20°
};

struct SyntheticScan {
  RadarScan scan;
  std::vector<bool> is_static;  // per point
};

inline SyntheticScan synthetic_scan(const SyntheticScanSpec& s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> az(-s.max_azimuth_rad, s.max_azimuth_rad);
  std::uniform_real_distribution<double> el(-s.max_elevation_rad, s.max_elevation_rad);
  std::uniform_real_distribution<double> range(1.0, 30.0);
  std::uniform_real_distribution<double> wild(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, s.sigma_mps);
  SyntheticScan out;
  const int n = s.statics + s.movers;
  for (int i = 0; i < n; ++i) {
    const double a = az(rng), e = el(rng);
    const Eigen::Vector3d u(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    RadarPoint p;
    p.p_R = (range(rng) * u).cast<float>();
    const bool st = i < s.statics;
    p.doppler = static_cast<float>(st ? -u.dot(s.v_R) + noise(rng) : wild(rng));
    p.power = 20.0f;
    out.scan.points.push_back(p);
    out.is_static.push_back(st);
  }
  // Interleave statics and movers deterministically, so that order carries no information.
  std::vector<std::size_t> order(out.scan.points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  SyntheticScan shuffled;
  for (std::size_t i : order) {
    shuffled.scan.points.push_back(out.scan.points[i]);
    shuffled.is_static.push_back(out.is_static[i]);
  }
  shuffled.scan.t = 1.0;
  return shuffled;
}

}  // namespace fire_livwo::test
