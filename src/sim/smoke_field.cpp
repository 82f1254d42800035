// Smoke density profile along the path (paper eq. (13): t = exp(−β·d)).
#include <fire_livwo/sim/smoke_field.hpp>

#include <algorithm>
#include <cmath>

#include <fire_livwo/sim/centre_line.hpp>

namespace fire_livwo {
namespace {

double zone_shape(const SmokeZone& z, double s) {
  if (s <= z.start_m || s >= z.end_m) return 0.0;
  if (s <= z.peak_m) {
    return z.peak_m > z.start_m ? smoothstep5((s - z.start_m) / (z.peak_m - z.start_m)) : 1.0;
  }
  return z.end_m > z.peak_m ? 1.0 - smoothstep5((s - z.peak_m) / (z.end_m - z.peak_m)) : 1.0;
}

constexpr double kTableStep = 0.02;  // resolution of the cumulative β table [m]

double lookup(const std::vector<double>& table, double s0, double s) {
  const double x = (s - s0) / kTableStep;
  if (x <= 0.0) return 0.0;
  const auto i = static_cast<std::size_t>(x);
  if (i + 1 >= table.size()) return table.back();
  const double f = x - static_cast<double>(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

}  // namespace

SmokeField::SmokeField(std::vector<SmokeZone> zones) : zones_(std::move(zones)) {
  if (zones_.empty()) return;
  double lo = zones_.front().start_m, hi = zones_.front().end_m;
  for (const auto& z : zones_) lo = std::min(lo, z.start_m), hi = std::max(hi, z.end_m);
  table_s0_ = lo;
  const auto n = static_cast<std::size_t>(std::ceil((hi - lo) / kTableStep)) + 2;
  table_.assign(n, 0.0);
  lidar_table_.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {  // trapezoidal accumulation
    const double a = lo + static_cast<double>(i - 1) * kTableStep, b = a + kTableStep;
    table_[i] = table_[i - 1] + 0.5 * kTableStep * (beta(a) + beta(b));
    lidar_table_[i] = lidar_table_[i - 1] + 0.5 * kTableStep * (lidar_beta(a) + lidar_beta(b));
  }
}

double SmokeField::cumulative(double s) const { return lookup(table_, table_s0_, s); }

SmokeField SmokeField::uniform(double beta_per_m, double airlight, double lidar_beta_factor) {
  SmokeField f;
  f.uniform_beta_ = beta_per_m;
  f.uniform_airlight_ = airlight;
  f.uniform_lidar_factor_ = lidar_beta_factor;
  return f;
}

double SmokeField::beta(double s) const {
  double b = uniform_beta_;
  for (const auto& z : zones_) b += z.beta_per_m * zone_shape(z, s);
  return b;
}

double SmokeField::lidar_beta(double s) const {
  double b = uniform_beta_ * uniform_lidar_factor_;
  for (const auto& z : zones_) b += z.lidar_beta_factor * z.beta_per_m * zone_shape(z, s);
  return b;
}

double SmokeField::max_lidar_beta() const {
  double b = uniform_beta_ * uniform_lidar_factor_;
  for (const auto& z : zones_) b += z.lidar_beta_factor * z.beta_per_m;
  return b;
}

double SmokeField::max_lidar_beta(double s_lo, double s_hi) const {
  double b = uniform_beta_ * uniform_lidar_factor_;
  for (const auto& z : zones_) {
    if (s_hi > z.start_m && s_lo < z.end_m) b += z.lidar_beta_factor * z.beta_per_m;
  }
  return b;
}

double SmokeField::airlight(double s) const {
  double best = 0.0;
  double a = uniform_beta_ > 0.0 ? uniform_airlight_ : 0.0;
  if (uniform_beta_ > 0.0) best = uniform_beta_;
  for (const auto& z : zones_) {
    const double b = z.beta_per_m * zone_shape(z, s);
    if (b > best) best = b, a = z.airlight;
  }
  return a;
}

double SmokeField::optical_depth(double s0, double ds_per_m, double range_m, bool lidar) const {
  if (empty() || range_m <= 0.0) return 0.0;
  if (zones_.empty()) {  // homogeneous: τ = β·d exactly
    return (lidar ? uniform_lidar_factor_ : 1.0) * uniform_beta_ * range_m;
  }
  // β depends on the path position only, and s advances by ds_per_m per metre of ray, so
  // ∫β dl = (B(s0 + k·r) − B(s0)) / k with B the cumulative table (k → 0: β(s0)·r).
  const std::vector<double>& table = lidar ? lidar_table_ : table_;
  if (std::abs(ds_per_m) < 1e-3) return (lidar ? lidar_beta(s0) : beta(s0)) * range_m;
  const double s1 = s0 + ds_per_m * range_m;
  return std::max(0.0, (lookup(table, table_s0_, s1) - lookup(table, table_s0_, s0)) / ds_per_m);
}
}  // namespace fire_livwo
