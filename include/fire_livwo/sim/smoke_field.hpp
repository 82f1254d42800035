#pragma once
/// @file Smoke density along the tunnel: the scattering coefficient β(s) of paper eq. (13).

#include <vector>

#include <fire_livwo/sim/scenario.hpp>

namespace fire_livwo {

/// β as a function of the path position. Each zone rises from 0 at start_m to beta_per_m at
/// peak_m and falls back to 0 at end_m along quintic smoothsteps; overlapping zones add.
class SmokeField {
 public:
  /// No smoke.
  SmokeField() = default;
  /// The zones of a scenario.
  explicit SmokeField(std::vector<SmokeZone> zones);
  /// Homogeneous smoke everywhere (tests): β and airlight A constant.
  static SmokeField uniform(double beta_per_m, double airlight, double lidar_beta_factor = 0.6);

  /// Visible-light scattering coefficient at path position s [1/m].
  [[nodiscard]] double beta(double s) const;
  /// Near-infrared (LiDAR) scattering coefficient at s [1/m].
  [[nodiscard]] double lidar_beta(double s) const;
  /// An upper bound of the near-infrared β anywhere (sum of the zones' peaks) [1/m].
  [[nodiscard]] double max_lidar_beta() const;
  /// An upper bound of the near-infrared β over the path positions [s_lo, s_hi] (the peaks of
  /// the zones that reach into it; 0 when none does) [1/m].
  [[nodiscard]] double max_lidar_beta(double s_lo, double s_hi) const;
  /// Airlight A of eq. (13) at s (of the densest zone there; 0 when no smoke) [0..1].
  [[nodiscard]] double airlight(double s) const;
  /// Optical depth τ = ∫β ds' over the straight segment from s0 advancing `ds_per_m` path metres
  /// per metre of ray, for a ray of length `range_m` (visible light, or near-IR when `lidar`).
  /// t = exp(−τ), eq. (13).
  [[nodiscard]] double optical_depth(double s0, double ds_per_m, double range_m,
                                     bool lidar = false) const;
  /// True when no zone is defined.
  [[nodiscard]] bool empty() const { return zones_.empty() && uniform_beta_ <= 0.0; }

 private:
  /// ∫β ds from table_s0_ to s (visible light), by linear interpolation of the table.
  [[nodiscard]] double cumulative(double s) const;

  std::vector<SmokeZone> zones_;
  std::vector<double> table_;        // cumulative ∫β ds at table_s0_ + i·kTableStep
  std::vector<double> lidar_table_;  // same for the near-infrared β
  double table_s0_ = 0.0;
  double uniform_beta_ = 0.0;
  double uniform_airlight_ = 0.0;
  double uniform_lidar_factor_ = 0.6;
};

}  // namespace fire_livwo
