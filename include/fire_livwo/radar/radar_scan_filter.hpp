#pragma once
/// @file Radar scan preprocessing: drops non-finite points, points outside the range interval or
/// the field of view, and weak returns, and counts each. Defaults from reve / 4DRadarSLAM
/// (../shared/REFERENCES.md): range 0.25–100 m, |azimuth| and |elevation| ≤ 60°, SNR ≥ 5 dB.

#include <cstddef>

#include <fire_livwo/sensors/radar_scan.hpp>

namespace fire_livwo {

/// Thresholds of filter_radar_scan().
struct RadarFilterConfig {
  double min_range_m = 0.25;        ///< closer points are dropped [m]
  double max_range_m = 100.0;       ///< farther points are dropped [m]
  double max_azimuth_deg = 60.0;    ///< |atan2(y, x)| above this is dropped [deg]
  double max_elevation_deg = 60.0;  ///< |atan2(z, √(x² + y²))| above this is dropped [deg]
  double min_power_db = 5.0;  ///< weaker returns are dropped [dB] (when a power field is mapped)
};

/// @throws std::invalid_argument naming the field and value when a threshold is impossible
///         (negative or inverted range, angles outside (0, 180], non-finite).
void validate(const RadarFilterConfig& config);

/// What filter_radar_scan() dropped, by first failing test (in this order).
struct RadarFilterCounts {
  std::size_t input = 0;       ///< points in
  std::size_t non_finite = 0;  ///< NaN / Inf position or Doppler (or power, when used)
  std::size_t range = 0;       ///< outside [min_range_m, max_range_m]
  std::size_t fov = 0;         ///< outside the azimuth / elevation limits
  std::size_t power = 0;       ///< below min_power_db
  std::size_t kept = 0;        ///< points out

  /// Adds another scan's counts.
  RadarFilterCounts& operator+=(const RadarFilterCounts& o) {
    input += o.input;
    non_finite += o.non_finite;
    range += o.range;
    fov += o.fov;
    power += o.power;
    kept += o.kept;
    return *this;
  }
};

/// Copies the points of `in` that pass into `out` (stamp copied; `out` may not alias `in`).
/// @param use_power false when the sensor has no power field (min_power_db is then ignored)
RadarFilterCounts filter_radar_scan(const RadarScan& in, const RadarFilterConfig& config,
                                    bool use_power, RadarScan& out);

}  // namespace fire_livwo
