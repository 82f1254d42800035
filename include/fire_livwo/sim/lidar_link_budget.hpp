#pragma once
/// @file The LiDAR link budget: received strength of a surface echo and of smoke as a soft
/// target along the beam, both detected against one threshold.
///
/// Strengths are in units of the hard-target lidar equation, q = ρ·cos θ·ξ(r)·t²/max(r, 1 m)²
/// (ρ diffuse reflectivity, t the one-way transmittance, ξ the near-range overlap). A range bin of
/// smoke of length ΔR = cτ/2 backscatters like a Lambertian target of reflectivity
/// ρ_eq = π·β_π·ΔR with β_π = β_L/S (S the extinction-to-backscatter "lidar" ratio), so its
/// echo is q = π·(β_L/S)·ΔR·ξ(r)·e^{−2τ(r)}/r² (single scattering; cf. Hahner et al., ICCV 2021,
/// fog simulation on LiDAR point clouds), times a per-bin fluctuation F (gamma, mean 1).

#include <cstdint>
#include <optional>

#include <fire_livwo/sim/point_label.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smoke_field.hpp>

namespace fire_livwo {

/// One detectable echo along a beam.
struct LidarEcho {
  double range_m = 0.0;       ///< distance along the beam [m]
  double strength = 0.0;      ///< received strength q (units of the hard-target equation) [-]
  double reflectivity = 0.0;  ///< apparent reflectivity the sensor reports: q·max(r,1)²/ξ(r) [-]
  PointLabel label = PointLabel::kSurface;  ///< surface or smoke
};

/// The first and the strongest smoke echo before a given range (either may be absent).
struct SmokeEchoes {
  std::optional<LidarEcho> first;      ///< nearest bin above threshold
  std::optional<LidarEcho> strongest;  ///< bin with the largest strength above threshold
};

/// Link budget of one LiDAR model.
class LidarLinkBudget {
 public:
  /// Uses detect_threshold, min_range_m, full_overlap_m, pulse_width_ns, the smoke lidar ratio
  /// and fluctuation shape of `model`.
  explicit LidarLinkBudget(const LidarModel& model);

  /// Near-range overlap ξ(r): 0 below min_range_m, a smoothstep to 1 at full_overlap_m.
  [[nodiscard]] double overlap(double r) const;
  /// Soft-target range bin ΔR = c·τ/2 [m].
  [[nodiscard]] double bin_m() const { return bin_m_; }
  /// The echo of a surface with ρ·cos θ = `rho_cos` at range r behind one-way transmittance t;
  /// empty when below threshold or inside the blind zone.
  [[nodiscard]] std::optional<LidarEcho> surface(double rho_cos, double t, double r) const;
  /// Smoke echoes along a beam starting at path position s0 and advancing `ds_per_m` path metres
  /// per metre of ray, in range bins from min_range_m up to `r_end` (the surface or max range).
  /// `first_only` stops at the first detection. Draws the bin phase and fluctuations from `rng`.
  SmokeEchoes smoke(const SmokeField& field, double s0, double ds_per_m, double r_end,
                    bool first_only, Random& rng) const;

 private:
  LidarModel model_;
  double bin_m_;
  double fluctuation_cap_;  // F above which the gamma tail holds < 1e-6 of the mass
};

}  // namespace fire_livwo
