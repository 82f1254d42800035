#pragma once
/// @file Configuration of the two radar channels of the odometry (paper §V-A-2): the shared
/// front end (scan filter, ego velocity), the Doppler channel (eqs. (7)–(8): per-point noise,
/// gates) and the radar point-to-plane channel (eq. (6): the radar noise model, association,
/// map insertion). Units in the key names; docs/lio.md lists every key (`radar.*`) with its
/// default.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/fusion/degeneracy_projection.hpp>
#include <fire_livwo/map/point_noise.hpp>
#include <fire_livwo/radar/ego_velocity_estimator.hpp>
#include <fire_livwo/radar/radar_scan_filter.hpp>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fire_livwo {

/// Everything the radar channels need besides the mounting (T_I_R).
struct RadarChannelConfig {
  RadarFilterConfig filter;        ///< range / FOV / power filter (radar_scan_filter.hpp)
  EgoVelocityConfig ego_velocity;  ///< RANSAC + LS ego velocity: the static inliers
  /// The scans carry a power / SNR value to filter on (false: min_power_db is ignored).
  bool use_power = true;
  /// Added to every radar stamp to put it on the IMU clock [s].
  double time_offset_s = 0.0;

  // --- Doppler channel (velocity stage) ---
  /// Floor of the per-point Doppler σ [m/s] (the sensor's Doppler resolution).
  double doppler_sigma_mps = 0.05;
  /// Use σ = max(doppler_sigma_mps, the scan's inlier residual σ̂): a scan whose static points
  /// scatter more than the nominal noise (vibration, quantisation, a Doppler scale error) weighs
  /// less, instead of claiming the nominal σ for rows that do not have it.
  bool doppler_sigma_from_residuals = true;
  /// A point's innovation gate: |h − d| ≤ this · √(σ_d² + σ_h²), σ_h² its predicted variance.
  double doppler_point_gate = 3.0;
  /// The scan's gate: its ego velocity's squared Mahalanobis distance from the predicted v_R
  /// (3 DoF, covariance J P Jᵀ + Σ_ego) above this drops the whole scan (16.27 = χ²₃ at 99.9 %).
  double scan_gate_chi2 = 16.27;
  /// Gate lock-out guard: after this many scans in a row dropped by the scan gate, the next one
  /// is taken whatever its NIS (0: never) — the prediction, not the radar, is then wrong.
  int gate_reset_scans = 5;
  /// At most this many inlier points per scan enter the update (evenly spaced; 0 = all): the
  /// information saturates, the cost does not.
  int max_doppler_points = 100;

  // --- radar point-to-plane channel (geometric stage) ---
  RadarNoiseModel noise;  ///< range / azimuth / elevation σ of a radar point
  /// Residual variance floor added to every point-to-plane σ² [m²] (radar points scatter about
  /// the surface by more than the range σ: a scatterer is not on the fitted plane).
  double residual_variance_floor_m2 = 0.01;
  double cauchy_scale = 1.0;  ///< Cauchy IRLS scale on whitened residuals (0: none)
  /// Fewer matched points than this: the channel adds nothing this frame.
  int min_matched_points = 8;
  /// Only the ego velocity's static inliers enter the map and the residuals (moving objects,
  /// false alarms and Doppler-inconsistent ghosts never do).
  bool static_points_only = true;
  /// Insert the frame's static radar points into the shared map (only after a usable update).
  bool insert_into_map = true;
  /// Insert them also on frames whose LiDAR scan was used. False: only while the LiDAR is blind
  /// (no scan, too few matches, switched off), so the radar's 0.1 m / 1° points do not enter the
  /// planes the LiDAR builds and matches (on smoke: `livr` 0.042 m, NEES 11 with them; 0.022 m,
  /// NEES 1.7 without).
  bool insert_beside_lidar = false;
  DegeneracyAwareConfig degeneracy;  ///< the degeneracy-aware update of this channel

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "RadarChannelConfig";
    const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
    try {
      fire_livwo::validate(filter);
      fire_livwo::validate(ego_velocity);
      noise.validate();
      degeneracy.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(kOwner) + ": " + e.what());
    }
    detail::require(std::isfinite(time_offset_s), kOwner, "time_offset_s", time_offset_s,
                    "must be finite");
    detail::require(pos(doppler_sigma_mps), kOwner, "doppler_sigma_mps", doppler_sigma_mps,
                    "must be finite and > 0");
    detail::require(pos(doppler_point_gate), kOwner, "doppler_point_gate", doppler_point_gate,
                    "must be finite and > 0");
    detail::require(pos(scan_gate_chi2), kOwner, "scan_gate_chi2", scan_gate_chi2,
                    "must be finite and > 0");
    detail::require(gate_reset_scans >= 0, kOwner, "gate_reset_scans", gate_reset_scans,
                    "must be >= 0 (0: never)");
    detail::require(max_doppler_points >= 0, kOwner, "max_doppler_points", max_doppler_points,
                    "must be >= 0 (0: all)");
    detail::require(nonneg(residual_variance_floor_m2), kOwner, "residual_variance_floor_m2",
                    residual_variance_floor_m2, "must be finite and >= 0");
    detail::require(nonneg(cauchy_scale), kOwner, "cauchy_scale", cauchy_scale,
                    "must be finite and >= 0");
    detail::require(min_matched_points >= 1, kOwner, "min_matched_points", min_matched_points,
                    "must be >= 1");
  }
};

/// How the radar is mounted (from the calibration): T_I_R maps radar-frame points into I.
struct RadarMounting {
  Eigen::Matrix3d R_I_R = Eigen::Matrix3d::Identity();  ///< radar → IMU rotation
  Eigen::Vector3d p_I_R = Eigen::Vector3d::Zero();      ///< radar origin in I [m]
};

}  // namespace fire_livwo
