// LiDAR link budget (see lidar_link_budget.hpp).
#include <fire_livwo/sim/lidar_link_budget.hpp>

#include <algorithm>
#include <cmath>

#include <fire_livwo/sim/centre_line.hpp>

namespace fire_livwo {
namespace {
constexpr double kLightSpeedMps = 299792458.0;

/// x with e^{−k(x − 1 − ln x)} = 1e-6: the Chernoff bound on P(F > x) of a unit-mean gamma of
/// shape k, so draws above it are negligible.
double gamma_tail_cap(double k) {
  double lo = 1.0, hi = 1e4;
  for (int i = 0; i < 100; ++i) {
    const double x = 0.5 * (lo + hi);
    (k * (x - 1.0 - std::log(x)) < 13.8 ? lo : hi) = x;
  }
  return hi;
}
}  // namespace

LidarLinkBudget::LidarLinkBudget(const LidarModel& model)
    : model_(model),
      bin_m_(0.5 * kLightSpeedMps * model.pulse_width_ns * 1e-9),
      fluctuation_cap_(gamma_tail_cap(model.smoke_fluctuation_shape)) {}

double LidarLinkBudget::overlap(double r) const {
  if (r < model_.min_range_m) return 0.0;
  if (r >= model_.full_overlap_m) return 1.0;
  return smoothstep5((r - model_.min_range_m) / (model_.full_overlap_m - model_.min_range_m));
}

std::optional<LidarEcho> LidarLinkBudget::surface(double rho_cos, double t, double r) const {
  const double xi = overlap(r);
  if (xi <= 0.0) return std::nullopt;
  const double rr = std::max(r, 1.0);
  const double q = rho_cos * xi * t * t / (rr * rr);
  if (q < model_.detect_threshold) return std::nullopt;
  return LidarEcho{r, q, rho_cos * t * t, PointLabel::kSurface};
}

SmokeEchoes LidarLinkBudget::smoke(const SmokeField& field, double s0, double ds_per_m,
                                   double r_end, bool first_only, Random& rng) const {
  SmokeEchoes out;
  const double beta_max = field.max_lidar_beta();
  if (beta_max <= 0.0 || r_end <= model_.min_range_m) return out;
  // Backscatter of one bin relative to β_L: a Lambertian-equivalent reflectivity π·ΔR/S.
  const double rho_per_beta = M_PI * bin_m_ / model_.smoke_lidar_ratio_sr;
  const double thr = model_.detect_threshold;
  // The pulse's timing relative to the smoke is arbitrary: a random phase of the bin grid.
  double r = model_.min_range_m + bin_m_ * rng.uniform();
  // Only the zones the beam's stretch of the path reaches into can echo: their peaks bound β
  // more tightly than the whole field's (in clear air: 0, no bin to test). The loop then stops
  // sooner, at bins where no draw could have reached the threshold either: the same echoes
  // and the same random stream.
  const double s_first = s0 + ds_per_m * r, s_last = s0 + ds_per_m * r_end;
  const double beta_bound =
      field.max_lidar_beta(std::min(s_first, s_last), std::max(s_first, s_last));
  if (beta_bound <= 0.0) return out;
  for (; r < r_end; r += bin_m_) {
    const double tau = field.optical_depth(s0, ds_per_m, r, true);
    const double att = std::exp(-2.0 * tau) / (r * r);
    // No bin beyond this can reach the threshold, even with the densest smoke and a rare draw.
    if (rho_per_beta * beta_bound * att * fluctuation_cap_ < thr) break;
    const double beta = field.lidar_beta(s0 + ds_per_m * r);
    if (beta <= 0.0) continue;
    const double xi = overlap(r);
    const double mean_q = rho_per_beta * beta * xi * att;
    if (mean_q * fluctuation_cap_ < thr) continue;  // no draw can reach it
    const double q = mean_q * rng.gamma_unit_mean(model_.smoke_fluctuation_shape);
    if (q < thr) continue;
    const LidarEcho e{r, q, q * r * r / xi, PointLabel::kSmoke};
    if (!out.first) out.first = e;
    if (!out.strongest || q > out.strongest->strength) out.strongest = e;
    if (first_only) break;
  }
  return out;
}

}  // namespace fire_livwo
