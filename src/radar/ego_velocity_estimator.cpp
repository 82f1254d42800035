// RANSAC + least-squares radar ego velocity (ego_velocity_estimator.hpp).
#include <fire_livwo/radar/ego_velocity_estimator.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>

namespace fire_livwo {
namespace {

[[noreturn]] void bad(const char* field, double value, const char* why) {
  throw std::invalid_argument(std::string("EgoVelocityConfig: ") + field + " = " +
                              std::to_string(value) + ": " + why);
}

/// splitmix64: a tiny, platform-independent generator (std distributions are not).
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, n).
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

/// Normal equations of the inliers in `mask`: A = HᵀH = Σ uuᵀ, b = Hᵀd = −Σ u d.
void normal_equations(const std::vector<Eigen::Vector3d>& u, const std::vector<double>& d,
                      const std::vector<std::uint8_t>& mask, Eigen::Matrix3d& A, Eigen::Vector3d& b,
                      std::size_t& n) {
  A.setZero();
  b.setZero();
  n = 0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    if (!mask[i]) continue;
    A.noalias() += u[i] * u[i].transpose();
    b -= u[i] * d[i];
    ++n;
  }
}

/// Marks |dᵢ + uᵢ·v| ≤ thr; returns the count and the sum of squared residuals of the marked.
std::size_t classify(const std::vector<Eigen::Vector3d>& u, const std::vector<double>& d,
                     const Eigen::Vector3d& v, double thr, std::vector<std::uint8_t>& mask,
                     double& sse) {
  std::size_t n = 0;
  sse = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double e = d[i] + u[i].dot(v);
    const bool in = std::abs(e) <= thr;
    mask[i] = in ? 1 : 0;
    if (in) {
      ++n;
      sse += e * e;
    }
  }
  return n;
}

double condition_number(const Eigen::Matrix3d& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues()(0);
  const double hi = es.eigenvalues()(2);
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace

const char* to_string(EgoVelocityStatus s) {
  switch (s) {
    case EgoVelocityStatus::kOk:
      return "ok";
    case EgoVelocityStatus::kZeroVelocity:
      return "zero_velocity";
    case EgoVelocityStatus::kTooFewPoints:
      return "too_few_points";
    case EgoVelocityStatus::kNoConsensus:
      return "no_consensus";
    case EgoVelocityStatus::kIllConditioned:
      return "ill_conditioned";
    case EgoVelocityStatus::kTooUncertain:
      return "too_uncertain";
  }
  return "?";
}

void validate(const EgoVelocityConfig& c) {
  if (!(c.inlier_threshold_mps > 0.0) || !std::isfinite(c.inlier_threshold_mps)) {
    bad("inlier_threshold_mps", c.inlier_threshold_mps, "must be > 0");
  }
  if (!(c.ransac_success_probability > 0.0 && c.ransac_success_probability < 1.0)) {
    bad("ransac_success_probability", c.ransac_success_probability, "must be in (0, 1)");
  }
  if (!(c.ransac_outlier_ratio >= 0.0 && c.ransac_outlier_ratio < 1.0)) {
    bad("ransac_outlier_ratio", c.ransac_outlier_ratio, "must be in [0, 1)");
  }
  if (c.max_ransac_iterations < 1)
    bad("max_ransac_iterations", c.max_ransac_iterations, "must be >= 1");
  if (c.min_points < 3) bad("min_points", c.min_points, "must be >= 3");
  if (c.min_inliers < 3) bad("min_inliers", c.min_inliers, "must be >= 3");
  if (!(c.max_condition_number >= 1.0)) {
    bad("max_condition_number", c.max_condition_number, "must be >= 1");
  }
  if (!(c.max_sigma_mps > 0.0)) bad("max_sigma_mps", c.max_sigma_mps, "must be > 0");
  if (!(c.min_residual_sigma_mps >= 0.0) || !std::isfinite(c.min_residual_sigma_mps)) {
    bad("min_residual_sigma_mps", c.min_residual_sigma_mps, "must be >= 0");
  }
  if (!(c.zero_velocity_threshold_mps >= 0.0) || !std::isfinite(c.zero_velocity_threshold_mps)) {
    bad("zero_velocity_threshold_mps", c.zero_velocity_threshold_mps, "must be >= 0");
  }
  if (!(c.zero_velocity_quantile > 0.0 && c.zero_velocity_quantile <= 1.0)) {
    bad("zero_velocity_quantile", c.zero_velocity_quantile, "must be in (0, 1]");
  }
  if (!(c.zero_velocity_sigma_mps > 0.0) || !std::isfinite(c.zero_velocity_sigma_mps)) {
    bad("zero_velocity_sigma_mps", c.zero_velocity_sigma_mps, "must be > 0");
  }
}

EgoVelocityEstimator::EgoVelocityEstimator(const EgoVelocityConfig& config) : config_(config) {
  validate(config_);
  // Samples needed so that one is outlier-free with the requested probability (3-point model).
  const double good = std::pow(1.0 - config_.ransac_outlier_ratio, 3.0);
  const double n =
      good >= 1.0
          ? 1.0
          : std::ceil(std::log(1.0 - config_.ransac_success_probability) / std::log(1.0 - good));
  iterations_ =
      static_cast<int>(std::clamp(n, 1.0, static_cast<double>(config_.max_ransac_iterations)));
}

void EgoVelocityEstimator::estimate(const RadarScan& scan, EgoVelocityResult& out) {
  const EgoVelocityConfig& c = config_;
  std::vector<std::uint8_t> flags = std::move(out.inlier);  // keep its capacity across scans
  out = EgoVelocityResult{};
  out.inlier = std::move(flags);
  out.inlier.assign(scan.points.size(), 0);
  u_.clear();
  d_.clear();
  index_.clear();
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const RadarPoint& q = scan.points[i];
    const Eigen::Vector3d p = q.p_R.cast<double>();
    const double r = p.norm();
    if (!std::isfinite(r) || !(r > 0.0) || !std::isfinite(q.doppler)) continue;
    u_.push_back(p / r);
    d_.push_back(static_cast<double>(q.doppler));
    index_.push_back(i);
  }
  const std::size_t n = u_.size();
  out.points = n;
  if (n < static_cast<std::size_t>(c.min_points)) {
    out.status = EgoVelocityStatus::kTooFewPoints;
    return;
  }
  mask_.assign(n, 0);
  best_.assign(n, 0);

  // 1. Zero velocity: the quantile of |d| below the threshold.
  abs_d_.resize(n);
  for (std::size_t i = 0; i < n; ++i) abs_d_[i] = std::abs(d_[i]);
  const std::size_t k = std::min(
      n - 1,
      static_cast<std::size_t>(std::ceil(c.zero_velocity_quantile * static_cast<double>(n))) - 1);
  std::nth_element(abs_d_.begin(), abs_d_.begin() + static_cast<std::ptrdiff_t>(k), abs_d_.end());
  if (abs_d_[k] < c.zero_velocity_threshold_mps) {
    double sse = 0.0;
    out.inliers = classify(u_, d_, Eigen::Vector3d::Zero(), c.inlier_threshold_mps, best_, sse);
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    std::size_t m = 0;
    normal_equations(u_, d_, best_, A, b, m);
    out.condition_number = condition_number(A);
    out.residual_sigma_mps = m > 0 ? std::sqrt(sse / static_cast<double>(m)) : 0.0;
    out.cov = Eigen::Matrix3d::Identity() * (c.zero_velocity_sigma_mps * c.zero_velocity_sigma_mps);
    out.status = EgoVelocityStatus::kZeroVelocity;
    for (std::size_t i = 0; i < n; ++i) out.inlier[index_[i]] = best_[i];
    return;
  }

  // 2. RANSAC on minimal samples: −[u_a u_b u_c]ᵀ v = [d_a d_b d_c].
  SplitMix64 rng{c.seed};
  std::size_t best_count = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int it = 0; it < iterations_; ++it) {
    ++out.iterations;
    const std::size_t a = rng.below(n);
    std::size_t b = rng.below(n - 1);
    if (b >= a) ++b;
    std::size_t cc = rng.below(n - 2);
    if (cc >= std::min(a, b)) ++cc;
    if (cc >= std::max(a, b)) ++cc;
    Eigen::Matrix3d U;
    U.row(0) = u_[a].transpose();
    U.row(1) = u_[b].transpose();
    U.row(2) = u_[cc].transpose();
    if (std::abs(U.determinant()) < 1e-6) continue;  // three (nearly) coplanar directions
    const Eigen::Vector3d v = U.partialPivLu().solve(-Eigen::Vector3d(d_[a], d_[b], d_[cc]));
    double sse = 0.0;
    const std::size_t count = classify(u_, d_, v, c.inlier_threshold_mps, mask_, sse);
    if (count > best_count || (count == best_count && sse < best_sse)) {
      best_count = count;
      best_sse = sse;
      best_.swap(mask_);
      if (best_count == n) break;  // everything agrees
    }
  }
  if (best_count < static_cast<std::size_t>(c.min_inliers)) {
    out.status = EgoVelocityStatus::kNoConsensus;
    out.inliers = best_count;
    for (std::size_t i = 0; i < n; ++i) out.inlier[index_[i]] = best_[i];
    return;
  }

  // 3. Least squares on the inliers, the inliers re-selected with it, solved again.
  Eigen::Matrix3d A;
  Eigen::Vector3d rhs;
  std::size_t m = 0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double sse = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    normal_equations(u_, d_, best_, A, rhs, m);
    v = A.ldlt().solve(rhs);
    if (pass == 0) {
      const std::size_t again = classify(u_, d_, v, c.inlier_threshold_mps, mask_, sse);
      if (again >= static_cast<std::size_t>(c.min_inliers)) best_.swap(mask_);
    }
  }
  sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!best_[i]) continue;
    const double e = d_[i] + u_[i].dot(v);
    sse += e * e;
  }
  out.inliers = m;
  for (std::size_t i = 0; i < n; ++i) out.inlier[index_[i]] = best_[i];
  out.v_R = v;
  out.condition_number = condition_number(A);
  const double dof = static_cast<double>(m) - 3.0;
  out.residual_sigma_mps = dof > 0.0 ? std::sqrt(sse / dof) : 0.0;
  const double s = std::max(out.residual_sigma_mps, c.min_residual_sigma_mps);

  // 4. Geometry and uncertainty checks.
  if (!(out.condition_number <= c.max_condition_number)) {
    out.status = EgoVelocityStatus::kIllConditioned;
    out.cov = Eigen::Matrix3d::Identity() * std::numeric_limits<double>::infinity();
    return;
  }
  out.cov = s * s * A.inverse();
  out.status = out.sigma().maxCoeff() > c.max_sigma_mps ? EgoVelocityStatus::kTooUncertain
                                                        : EgoVelocityStatus::kOk;
}

}  // namespace fire_livwo
