// Echo rejection along the laser tracks (see lidar_echo_filter.hpp).
#include <fire_livwo/fusion/lidar_echo_filter.hpp>

#include <algorithm>

namespace fire_livwo {

namespace {
// δ never falls below this (m): with a noiseless model the test would otherwise demand exact
// collinearity, which a curved surface (the tunnel's arch) does not give.
constexpr double kMinTolerance = 0.005;
// The rescue pass accepts a point up to this many segment lengths beyond the segment's ends.
constexpr double kExtrapolation = 1.5;
}  // namespace

LidarEchoFilter::LidarEchoFilter(const LidarEchoFilterConfig& config, const LidarNoiseModel& noise)
    : config_(config),
      range_var_(noise.range_sigma_m * noise.range_sigma_m),
      bearing_var_(std::pow(noise.bearing_sigma_deg * detail::kDegToRad, 2)) {}

bool LidarEchoFilter::supported(const Eigen::Vector3d* pts, std::size_t a, std::size_t lo,
                                std::size_t hi, const Eigen::Vector3d& p, double delta,
                                bool straddle, int need) {
  const double t_min = straddle ? 0.0 : -kExtrapolation;
  const double t_max = straddle ? 1.0 : 1.0 + kExtrapolation;
  const double delta2 = delta * delta;
  // Pairs still to test: once the supporting ones cannot reach `need`, the answer is no (the
  // verdict is the count's, only sooner: an echo fails its first pairs and stops there).
  const std::size_t before = a - lo, after = hi - a;
  std::size_t left = straddle ? before * after : (before + after) * (before + after - 1) / 2;
  int n = 0;
  for (std::size_t j = lo; j <= hi; ++j) {
    if (j == a || (straddle && j > a)) continue;
    const Eigen::Vector3d& pj = pts[j];
    const Eigen::Vector3d d = p - pj;
    for (std::size_t k = std::max(j + 1, straddle ? a + 1 : j + 1); k <= hi; ++k) {
      if (k == a) continue;
      --left;
      const Eigen::Vector3d u = pts[k] - pj;
      const double l2 = u.squaredNorm();
      bool ok = false;
      if (l2 >= 1e-12) {
        const double t = d.dot(u) / l2;
        // Distance to the line |d × u| / |u| < δ, squared to avoid the roots.
        ok = t >= t_min && t <= t_max && d.cross(u).squaredNorm() < delta2 * l2;
      }
      if (ok) {
        if (++n >= need) return true;
      } else if (static_cast<std::size_t>(need - n) > left) {
        return false;
      }
    }
  }
  return false;
}

std::size_t LidarEchoFilter::apply(const std::vector<Eigen::Vector3d>& points,
                                   const std::vector<std::uint16_t>& rings,
                                   std::vector<std::uint8_t>& keep) {
  const std::size_t n = points.size();
  keep.assign(n, 1);
  skipped_ = false;
  if (!config_.enabled || n == 0 || rings.size() != n) return 0;

  // Group by ring (counting sort: stable, so each ring's points stay in acquisition order).
  const std::size_t rings_used =
      static_cast<std::size_t>(*std::max_element(rings.begin(), rings.end())) + 1;
  ring_start_.assign(rings_used + 1, 0);
  for (const std::uint16_t r : rings) ++ring_start_[r + 1];
  for (std::size_t r = 0; r < rings_used; ++r) ring_start_[r + 1] += ring_start_[r];
  order_.resize(n);
  cursor_.assign(ring_start_.begin(), ring_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[cursor_[rings[i]]++] = i;

  // Are the rings tracks? The median squared chord between consecutive unit bearings against
  // the one of max_track_step_deg (|u − v|² = 2 − 2 cos θ).
  // (At most ~1000 pairs, evenly spread: the median needs no more.)
  steps_.clear();
  const std::size_t stride = std::max<std::size_t>(1, n / 1000);
  for (std::size_t r = 0; r < rings_used; ++r) {
    for (std::size_t a = ring_start_[r] + 1; a < ring_start_[r + 1]; a += stride) {
      const Eigen::Vector3d& p = points[order_[a - 1]];
      const Eigen::Vector3d& q = points[order_[a]];
      const double np = p.norm(), nq = q.norm();
      if (np > 0.0 && nq > 0.0) steps_.push_back((p / np - q / nq).squaredNorm());
    }
  }
  if (steps_.empty()) {
    skipped_ = true;
    return 0;
  }
  const auto mid = steps_.begin() + static_cast<std::ptrdiff_t>(steps_.size() / 2);
  std::nth_element(steps_.begin(), mid, steps_.end());
  if (*mid > 2.0 - 2.0 * std::cos(config_.max_track_step_deg * detail::kDegToRad)) {
    skipped_ = true;
    return 0;
  }

  const double max_r2 = config_.max_range_m * config_.max_range_m;
  const double tol2 = config_.tolerance_sigma * config_.tolerance_sigma;
  const auto tolerance = [&](double r2) {
    return std::max(kMinTolerance, std::sqrt(tol2 * (range_var_ + r2 * bearing_var_)));
  };
  const auto w1 = static_cast<std::size_t>(config_.window);
  const auto w2 = static_cast<std::size_t>(config_.rescue_window);

  std::size_t echoes = 0;
  for (std::size_t r = 0; r < rings_used; ++r) {
    const std::size_t begin = ring_start_[r], end = ring_start_[r + 1];
    if (begin == end) continue;
    // The ring's track: point indices at positions 0 .. m−1.
    const std::size_t* track = order_.data() + begin;
    const std::size_t m = end - begin;
    // The ring's points gathered in track order (the scan interleaves the rings).
    track_points_.resize(m);
    for (std::size_t a = 0; a < m; ++a) track_points_[a] = points[track[a]];
    const Eigen::Vector3d* tp = track_points_.data();
    // 1. Strict pass: straddling pairs only.
    for (std::size_t a = 0; a < m; ++a) {
      const Eigen::Vector3d& p = tp[a];
      const double r2 = p.squaredNorm();
      if (r2 > max_r2) continue;
      const std::size_t lo = a >= w1 ? a - w1 : 0;
      const std::size_t hi = std::min(m - 1, a + w1);
      if (!supported(tp, a, lo, hi, p, tolerance(r2), true, config_.min_support)) {
        keep[track[a]] = 0;
      }
    }
    // 2. Rescue pass against the survivors.
    survivors_.clear();
    rank_.resize(m);
    for (std::size_t a = 0; a < m; ++a) {
      rank_[a] = survivors_.size();
      if (keep[track[a]] != 0) survivors_.push_back(a);
    }
    rescued_.assign(m, 0);
    for (std::size_t a = 0; a < m; ++a) {
      if (keep[track[a]] != 0) continue;
      const Eigen::Vector3d& p = tp[a];
      window_.clear();
      const std::size_t s = rank_[a];
      for (std::size_t j = s >= w2 ? s - w2 : 0; j < s; ++j) window_.push_back(tp[survivors_[j]]);
      const std::size_t self = window_.size();
      window_.push_back(p);
      for (std::size_t j = s; j < std::min(survivors_.size(), s + w2); ++j) {
        window_.push_back(tp[survivors_[j]]);
      }
      if (supported(window_.data(), self, 0, window_.size() - 1, p, tolerance(p.squaredNorm()),
                    false, config_.rescue_min_support)) {
        rescued_[a] = 1;
      }
    }
    for (std::size_t a = 0; a < m; ++a) {
      if (rescued_[a] != 0) {
        keep[track[a]] = 1;
      } else if (keep[track[a]] == 0) {
        ++echoes;
      }
    }
  }
  return echoes;
}

}  // namespace fire_livwo
