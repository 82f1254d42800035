#pragma once
/// @file Smoke / dust echo rejection for LiDAR scans by continuity along each laser's track.
///
/// In smoke a LiDAR reports echoes from the aerosol itself: single-scattering returns 1–3 m in
/// front of the sensor (Starr & Lattimer 2014; the simulator's soft-target model), a third to a
/// half of the near points in dense smoke. They lie on no surface; inserted into the map they
/// grow planes in the air and bias the floor and the roof, and the scan then tilts the pose:
/// on the simulated mine the pitch error built up to −5 mrad in Tunnel1's smoke and the height
/// drifted 1.3 m over 280 m (docs/lio.md); without the echoes it stays within 0.7 mrad.
///
/// Consecutive beams of one laser (the points of one `ring`, in acquisition order) are a few
/// centimetres apart on a surface, so a surface point lies on the line through two of its track
/// neighbours, to within the range noise. An echo's range is a random draw along its beam, so
/// its neighbours (echoes or the surface) do not line up with it. The test (DROR-like in spirit,
/// Charron et al. 2018, but along the track instead of a radius, so it needs no k-d tree):
///  1. strict pass: a point within `max_range_m` is kept if at least `min_support` pairs
///     (j < i < k, at most `window` positions away on its track) have it within δ of the
///     segment between them, δ = tolerance_sigma · √(σ_r² + (r σ_b)²);
///  2. rescue pass: a point the first pass rejected is kept if at least `rescue_min_support`
///     pairs of the first pass's survivors (any two of the `rescue_window` nearest on each side:
///     surface points whose neighbours were echoes) have it within δ of the line through them,
///     up to 1.5 segment lengths beyond it (the end of a surface run).
/// On the mine's densest smoke (scans at 30–40 s, truth labels): 89.9 % of the surface points
/// within 5 m kept, 3.0 % of the echoes; in clear air 99.3 % kept.
///
/// Needs `ring` = the laser index and the points of one laser in acquisition (azimuth) order, as
/// Livox (line), Velodyne and Ouster drivers deliver them. A cloud without a ring field reads as
/// one track. A scan whose tracks are not tracks — the median angle between consecutive points
/// of a ring above `max_track_step_deg` (a shuffled or spiral-ordered cloud, or tracks so coarse
/// that their curvature exceeds δ: the simulator's 3 000-point clip scans step 5.7° and kept only
/// 57 % of the surface in clear air, against 99.3 % at the 10 000-point scans' 1.7°) — is left
/// alone and reported (skipped()). A cloud that interleaves several lasers closely spaced in angle
/// under one ring passes that check but loses real near points: disable the filter for it.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/map/point_noise.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Configuration of the echo filter (keys `odometry.lidar.echo_filter.*`).
struct LidarEchoFilterConfig {
  bool enabled = true;           ///< false keeps every point
  double max_range_m = 5.0;      ///< points farther than this are kept untested (m)
  int window = 2;                ///< strict pass: track neighbours on each side, ≥ 1
  int min_support = 3;           ///< strict pass: supporting straddling pairs, ≥ 1
  int rescue_window = 3;         ///< rescue pass: survivors on each side, ≥ 1
  int rescue_min_support = 3;    ///< rescue pass: supporting pairs, ≥ 1
  double tolerance_sigma = 2.0;  ///< δ in units of the point's noise √(σ_r² + (r σ_b)²), > 0
  /// A scan whose median angle between consecutive points of a ring exceeds this is not in
  /// track order (or too coarse for the test) and is left unfiltered (deg, > 0).
  double max_track_step_deg = 3.0;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "LidarEchoFilterConfig";
    detail::require(std::isfinite(max_range_m) && max_range_m >= 0.0, kOwner, "max_range_m",
                    max_range_m, "must be finite and >= 0");
    detail::require(window >= 1, kOwner, "window", window, "must be >= 1");
    detail::require(min_support >= 1, kOwner, "min_support", min_support, "must be >= 1");
    detail::require(rescue_window >= 1, kOwner, "rescue_window", rescue_window, "must be >= 1");
    detail::require(rescue_min_support >= 1, kOwner, "rescue_min_support", rescue_min_support,
                    "must be >= 1");
    detail::require(std::isfinite(tolerance_sigma) && tolerance_sigma > 0.0, kOwner,
                    "tolerance_sigma", tolerance_sigma, "must be finite and > 0");
    detail::require(
        std::isfinite(max_track_step_deg) && max_track_step_deg > 0.0 && max_track_step_deg < 180.0,
        kOwner, "max_track_step_deg", max_track_step_deg, "must be in (0, 180)");
  }
};

/// Marks the echoes of one scan. Buffers are reused across scans.
class LidarEchoFilter {
 public:
  /// @param config validated by the caller
  /// @param noise  the LiDAR's range / bearing noise (sets δ)
  LidarEchoFilter(const LidarEchoFilterConfig& config, const LidarNoiseModel& noise);

  /// `points` in L as measured (each at its own time), `rings` their laser index, both in
  /// acquisition order. Writes keep[i] = 1 for the points to keep, 0 for echoes; returns the
  /// number of echoes. With the filter disabled, or a scan not in track order (skipped()),
  /// every point is kept.
  std::size_t apply(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<std::uint16_t>& rings, std::vector<std::uint8_t>& keep);
  /// Whether the last apply() left its scan alone because its rings were not tracks.
  bool skipped() const { return skipped_; }

 private:
  // Whether at least `need` pairs among `pts[lo..hi]` (without position a) have p within δ
  // of their line (stops once decided); with `straddle` only pairs j < a < k and the segment
  // itself, else any pair and up to 1.5 segment lengths beyond its ends.
  static bool supported(const Eigen::Vector3d* pts, std::size_t a, std::size_t lo, std::size_t hi,
                        const Eigen::Vector3d& p, double delta, bool straddle, int need);

  LidarEchoFilterConfig config_;
  double range_var_;                // σ_r² [m²]
  double bearing_var_;              // σ_b² [rad²]
  std::vector<std::size_t> order_;  // point indices grouped by ring, acquisition order within
  std::vector<std::size_t> ring_start_;
  std::vector<std::size_t> cursor_;            // counting-sort fill positions
  std::vector<Eigen::Vector3d> track_points_;  // one ring's points in track order
  std::vector<std::size_t> survivors_;         // positions of the ring's first-pass survivors
  std::vector<std::size_t> rank_;              // survivors before each position of the ring
  std::vector<std::uint8_t> rescued_;          // rescue-pass verdicts of the ring
  std::vector<Eigen::Vector3d> window_;        // one rescue window's points
  std::vector<double> steps_;                  // squared chords between consecutive bearings
  bool skipped_ = false;
};

}  // namespace fire_livwo
