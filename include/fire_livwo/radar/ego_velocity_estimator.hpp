#pragma once
/// @file The radar's ego velocity from one scan's Doppler (reve / EKF-RIO, Doer & Trommer 2020):
/// every static point at unit direction uᵢ gives dᵢ = −uᵢ·v_R (range rate, positive receding), so
///   1. zero velocity: when the `zero_velocity_quantile` quantile of |dᵢ| is below
///      `zero_velocity_threshold_mps`, v_R = 0 with covariance σ_zero² I;
///   2. else RANSAC on minimal 3-point samples (exact solve of the 3×3 system), inliers
///      |dᵢ + uᵢ·v| ≤ `inlier_threshold_mps`, the largest consensus wins (ties: smaller squared
///      error);
///   3. least squares on the inliers (H = −U, v = (HᵀH)⁻¹Hᵀd), the inliers re-selected with that
///      v and solved again; covariance Σ = σ̂² (HᵀH)⁻¹, σ̂² = eᵀe/(n − 3) (floored at
///      `min_residual_sigma_mps`²);
///   4. rejected as ill-conditioned when cond(HᵀH) > `max_condition_number` (the points' directions
///      span too little: one wall, a narrow elevation fan), and as too uncertain when a σ of v
///      exceeds `max_sigma_mps`.
/// Inliers are the static points; outliers are moving objects, ghosts and false alarms. A ghost
/// (multipath) whose Doppler is consistent with the ego motion is an inlier here: its range rate
/// is that of a static point, so it is harmless to the velocity (and to the Doppler factor); its
/// wrong position is the geometric (point-to-plane) channel's business.
/// Deterministic: the sampler is re-seeded with `seed` for every scan, so a scan's result depends
/// on the scan and the seed only.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <fire_livwo/sensors/radar_scan.hpp>

namespace fire_livwo {

/// Parameters of EgoVelocityEstimator (defaults: reve's, ../shared/REFERENCES.md).
struct EgoVelocityConfig {
  double inlier_threshold_mps = 0.15;         ///< |dᵢ + uᵢ·v| of an inlier [m/s]
  double ransac_success_probability = 0.999;  ///< chance that one sample is outlier-free
  double ransac_outlier_ratio = 0.4;          ///< assumed outlier share (sets the iterations)
  int max_ransac_iterations = 100;            ///< cap on the iterations
  int min_points = 5;                         ///< fewer points: not estimated
  int min_inliers = 5;                        ///< smaller consensus: rejected
  double max_condition_number = 1.0e3;        ///< cond(HᵀH) above: rejected (bad geometry)
  double max_sigma_mps = 0.2;                 ///< a σ of v above: rejected [m/s]
  double min_residual_sigma_mps = 0.01;       ///< floor of σ̂ (few inliers) [m/s]
  double zero_velocity_threshold_mps = 0.05;  ///< |d| quantile below: zero velocity [m/s]
  double zero_velocity_quantile = 0.75;       ///< which quantile of |d| (1 = all points)
  double zero_velocity_sigma_mps = 0.025;     ///< σ of each axis at zero velocity [m/s]
  std::uint64_t seed = 1;                     ///< sampler seed
};

/// @throws std::invalid_argument naming the field and value of an impossible parameter.
void validate(const EgoVelocityConfig& config);

/// Outcome of one scan.
enum class EgoVelocityStatus {
  kOk = 0,          ///< velocity estimated from the inliers
  kZeroVelocity,    ///< standing still (v_R = 0)
  kTooFewPoints,    ///< fewer than min_points points
  kNoConsensus,     ///< no sample reached min_inliers
  kIllConditioned,  ///< cond(HᵀH) > max_condition_number
  kTooUncertain     ///< a σ of v above max_sigma_mps
};

/// Name of a status ("ok", "zero_velocity", ...).
const char* to_string(EgoVelocityStatus s);

/// One scan's ego velocity. `v_R`, `cov` and the counts are filled for kIllConditioned and
/// kTooUncertain as well (to show what was rejected); usable() says whether to trust them.
struct EgoVelocityResult {
  EgoVelocityStatus status = EgoVelocityStatus::kTooFewPoints;  ///< outcome
  Eigen::Vector3d v_R = Eigen::Vector3d::Zero();                ///< radar velocity in R [m/s]
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();                ///< its covariance [m²/s²]
  std::vector<std::uint8_t> inlier;  ///< per input point: 1 static (inlier), 0 outlier
  std::size_t points = 0;            ///< points used
  std::size_t inliers = 0;           ///< inlier count
  double condition_number = 0.0;     ///< cond(HᵀH) of the inliers
  double residual_sigma_mps = 0.0;   ///< σ̂ of the inliers' Doppler residuals [m/s]
  int iterations = 0;                ///< RANSAC samples drawn

  /// True for kOk and kZeroVelocity.
  [[nodiscard]] bool usable() const {
    return status == EgoVelocityStatus::kOk || status == EgoVelocityStatus::kZeroVelocity;
  }
  /// True when standing still was detected.
  [[nodiscard]] bool zero_velocity() const { return status == EgoVelocityStatus::kZeroVelocity; }
  /// Standard deviations of v_R [m/s].
  [[nodiscard]] Eigen::Vector3d sigma() const { return cov.diagonal().cwiseMax(0.0).cwiseSqrt(); }
};

/// RANSAC + least-squares ego velocity of a radar scan (see the file comment). Holds buffers
/// reused across scans: one estimator per thread.
class EgoVelocityEstimator {
 public:
  /// @throws std::invalid_argument for an invalid configuration (see validate()).
  explicit EgoVelocityEstimator(const EgoVelocityConfig& config = {});

  /// Estimates the ego velocity of `scan` (points already filtered; non-finite points or points
  /// at the origin are flagged outliers and not used).
  void estimate(const RadarScan& scan, EgoVelocityResult& out);
  /// Convenience overload returning the result.
  EgoVelocityResult estimate(const RadarScan& scan) {
    EgoVelocityResult r;
    estimate(scan, r);
    return r;
  }
  /// The configuration.
  [[nodiscard]] const EgoVelocityConfig& config() const { return config_; }

 private:
  EgoVelocityConfig config_;
  int iterations_ = 0;
  std::vector<Eigen::Vector3d> u_;  // unit directions of the usable points
  std::vector<double> d_;           // their range rates
  std::vector<std::size_t> index_;  // their index in the scan
  std::vector<double> abs_d_;       // scratch for the quantile
  std::vector<std::uint8_t> mask_;  // scratch inlier mask (usable points)
  std::vector<std::uint8_t> best_;  // best inlier mask (usable points)
};

}  // namespace fire_livwo
