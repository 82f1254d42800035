#pragma once
/// @file Configuration of the LiDAR channel: point filters, downsampling, the update subset, the
/// association, robust weights, the frame consistency check and the degeneracy-aware update.
/// Units are in the key names; docs/lio.md lists every key with its default.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/fusion/degeneracy_projection.hpp>
#include <fire_livwo/fusion/lidar_echo_filter.hpp>
#include <fire_livwo/map/point_noise.hpp>

#include <cmath>
#include <memory>

namespace fire_livwo {

class EchoVerdictCache;  // fusion/echo_verdict_cache.hpp

/// Robust weighting and the per-frame consistency check of a channel's residuals.
struct RobustConfig {
  /// Cauchy kernel scale c on the whitened residual r/σ: weight 1 / (1 + (r/c)²), recomputed
  /// at every iteration (IRLS). 0 disables the kernel (plain least squares).
  double cauchy_scale = 2.0;
  /// Estimate the noise scale s = max(1, Σ w r² / Σ w) from the residuals at every iteration and
  /// divide the information by it (R inflation when the residuals say the noise model is too
  /// optimistic). false keeps s = 1.
  bool estimate_noise_scale = true;
  /// A frame whose final noise scale exceeds this is inconsistent: its update is rejected
  /// (the state stays predicted) and nothing is inserted into the map.
  double max_noise_scale = 4.0;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    detail::require(std::isfinite(cauchy_scale) && cauchy_scale >= 0.0, "RobustConfig",
                    "cauchy_scale", cauchy_scale, "must be finite and >= 0");
    detail::require(std::isfinite(max_noise_scale) && max_noise_scale >= 1.0, "RobustConfig",
                    "max_noise_scale", max_noise_scale, "must be finite and >= 1");
  }
};

/// Everything the LiDAR channel needs besides the extrinsic T_I_L.
struct LidarChannelConfig {
  double min_range_m = 0.3;    ///< points closer than this to the LiDAR are dropped (m)
  double max_range_m = 100.0;  ///< points farther than this are dropped (m)
  /// Points with a lower intensity are dropped (counted as low intensity); 0 keeps all.
  double min_intensity = 0.0;
  /// Smoke / dust echoes dropped by their discontinuity along the laser tracks.
  LidarEchoFilterConfig echo_filter;
  double downsample_voxel_m = 0.2;  ///< edge of the downsampling grid cell (m), > 0
  int max_update_points = 1800;     ///< cap on points in the update (evenly spread), ≥ 1
  int min_scan_points = 30;         ///< fewer valid points: the scan is too sparse (no update)
  int min_matched_points = 20;      ///< fewer plane matches at the predicted state: no update
  /// Fewer matched / offered at the predicted state: no update (the map does not explain the
  /// scan; e.g. smoke echoes or a wrong pose). 0 disables.
  double min_match_ratio = 0.05;
  LidarNoiseModel noise;                       ///< range / bearing noise of the LiDAR points
  double residual_variance_floor_m2 = 1.0e-3;  ///< added to every point-to-plane σ² (m²)
  /// While lost, each point searches planes as far as 3σ of the pose uncertainty moves it, at
  /// most this far (m; the search costs (2r/voxel + 1)³ voxel look-ups a point); 0 keeps the
  /// ordinary home-voxel search.
  double lost_search_max_m = 0.5;
  /// The map's positional uncertainty (each plane's scan-pose term, map/plane.hpp) is one error
  /// common to all of a scan's matches, not noise independent per point: the update is then
  /// bounded by it (see LidarChannel::accumulate). false: each residual's σ² carries the plane's
  /// pose term as independent noise (VoxelMapConfig::carry_pose_covariance decides whether the
  /// map keeps it at all).
  bool map_error_common = true;
  /// With map_error_common: the common error includes the map's ROTATION (the planes' attitude
  /// term, Plane::pose_rotation_covariance), so a scan cannot pin the attitude below the
  /// map's own attitude uncertainty either. false: the common error is an offset only.
  bool map_error_rotation = true;
  /// With map_error_common: the map's POSITION and HEADING errors are part of the current pose
  /// error (this filter built the map), so a scan measures only what accumulated since and their
  /// σ never falls below the map's (LidarChannel::map_relative_position); its tilt stays
  /// independent (gravity observes it). false: independent of
  /// the pose prior, bounded by Woodbury (right for a map made by someone else; for a self-built
  /// map it counts the same error twice and σ shrinks frame after frame).
  bool map_error_correlated = true;
  /// With map_error_correlated: the heading is inherited with the position. false (default):
  /// only the position is, the heading joins the tilt in the independent (Woodbury) part — the
  /// scan then informs the heading, which another channel that turns it (the wheel NHC) needs:
  /// with the heading inherited, LIVW's heading drifted to −16 mrad in Tunnel1 of the smoke-free
  /// mine (AvgErr 1.90 m over 280 m) against 0.3 mrad with it independent (AvgErr 1.16 m).
  bool map_error_inherit_heading = false;
  /// With map_error_common: the matched planes' own FITTING errors (Σ_nq) are common too — every
  /// point on a plane, in this frame and the later ones, sees the same fit error — so they join
  /// the map's common error as the pose error they induce (fusion/plane_fit_error.hpp) on top of
  /// the per-point σ². false: the fit error is only in the per-point σ², independent per point.
  bool map_error_plane_fit = false;
  RobustConfig robust;               ///< IRLS weights and the consistency check
  DegeneracyAwareConfig degeneracy;  ///< per-direction update
  /// Not a configuration key: echo verdicts shared with the other odometries that read the
  /// same stream (`run --modes`, fusion/echo_verdict_cache.hpp); null filters alone. It must
  /// have been made for `echo_filter` and `noise` (the preprocessor throws otherwise).
  std::shared_ptr<EchoVerdictCache> shared_echo_verdicts;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "LidarChannelConfig";
    const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
    detail::require(std::isfinite(min_range_m) && min_range_m >= 0.0, kOwner, "min_range_m",
                    min_range_m, "must be finite and >= 0");
    detail::require(positive(max_range_m) && max_range_m > min_range_m, kOwner, "max_range_m",
                    max_range_m, "must be finite and > min_range_m");
    detail::require(std::isfinite(min_intensity) && min_intensity >= 0.0, kOwner, "min_intensity",
                    min_intensity, "must be finite and >= 0");
    detail::require(positive(downsample_voxel_m), kOwner, "downsample_voxel_m", downsample_voxel_m,
                    "must be finite and > 0");
    detail::require(max_update_points >= 1, kOwner, "max_update_points", max_update_points,
                    "must be >= 1");
    detail::require(min_scan_points >= 1, kOwner, "min_scan_points", min_scan_points,
                    "must be >= 1");
    detail::require(min_matched_points >= 1, kOwner, "min_matched_points", min_matched_points,
                    "must be >= 1");
    detail::require(
        std::isfinite(min_match_ratio) && min_match_ratio >= 0.0 && min_match_ratio <= 1.0, kOwner,
        "min_match_ratio", min_match_ratio, "must be in [0, 1]");
    detail::require(std::isfinite(residual_variance_floor_m2) && residual_variance_floor_m2 >= 0.0,
                    kOwner, "residual_variance_floor_m2", residual_variance_floor_m2,
                    "must be finite and >= 0");
    detail::require(std::isfinite(lost_search_max_m) && lost_search_max_m >= 0.0, kOwner,
                    "lost_search_max_m", lost_search_max_m, "must be finite and >= 0");
    echo_filter.validate();
    noise.validate();
    robust.validate();
    degeneracy.validate();
  }
};

}  // namespace fire_livwo
