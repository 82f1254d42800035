#pragma once
// Shared helpers of the map tests.
#include <random>
#include <vector>

#include <fire_livwo/map/map_point.hpp>

namespace fire_livwo {
namespace test {

/// World point with isotropic covariance σ².
inline MapPoint iso_point(const Eigen::Vector3d& p, double sigma_m,
                          PointSource source = PointSource::kLidar) {
  MapPoint m;
  m.p_G = p;
  m.cov_G = Eigen::Matrix3d::Identity() * sigma_m * sigma_m;
  m.source = source;
  return m;
}

/// `n` points on the plane through `c` spanned by unit vectors a, b (offsets uniform in
/// [-ha, ha] × [-hb, hb]) with Gaussian noise σ along the normal; covariance σ² I.
inline std::vector<MapPoint> plane_patch(std::mt19937& rng, const Eigen::Vector3d& c,
                                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                         double ha, double hb, int n, double sigma_m) {
  std::uniform_real_distribution<double> ua(-ha, ha), ub(-hb, hb);
  std::normal_distribution<double> g(0.0, sigma_m);
  const Eigen::Vector3d normal = a.cross(b).normalized();
  std::vector<MapPoint> out;
  for (int i = 0; i < n; ++i) {
    out.push_back(iso_point(c + ua(rng) * a + ub(rng) * b + g(rng) * normal, sigma_m));
  }
  return out;
}

}  // namespace test
}  // namespace fire_livwo
