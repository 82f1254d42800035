#pragma once
/// @file What VoxelMapRegistration::align returns.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>

namespace fire_livwo {

/// Why an alignment stopped.
enum class RegistrationStatus {
  kConverged,         ///< the last step was below the convergence thresholds
  kMaxIterations,     ///< iteration budget used up; the pose is the last iterate
  kEmptyTarget,       ///< no target map (set_target not called, or no usable target point)
  kEmptySource,       ///< no finite source point
  kTooFewMatches,     ///< fewer than min_matches points found a plane: pose left at the guess
  kSolverFailed,      ///< the normal equations were singular or not finite: last good pose kept
  kNonFiniteInitial,  ///< the initial guess holds NaN/Inf: nothing done
};

/// Human-readable name of a status.
inline const char* to_string(RegistrationStatus s) {
  switch (s) {
    case RegistrationStatus::kConverged:
      return "converged";
    case RegistrationStatus::kMaxIterations:
      return "max_iterations";
    case RegistrationStatus::kEmptyTarget:
      return "empty_target";
    case RegistrationStatus::kEmptySource:
      return "empty_source";
    case RegistrationStatus::kTooFewMatches:
      return "too_few_matches";
    case RegistrationStatus::kSolverFailed:
      return "solver_failed";
    case RegistrationStatus::kNonFiniteInitial:
      return "non_finite_initial";
  }
  return "unknown";
}

/// Outcome of one alignment of a source cloud to the target map.
struct RegistrationResult {
  /// Maps source points into the target frame: p_target = T_target_source · p_source.
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  RegistrationStatus status = RegistrationStatus::kEmptyTarget;  ///< why it stopped
  bool converged = false;                                        ///< status == kConverged
  int iterations = 0;                  ///< Gauss–Newton steps over all pyramid levels
  std::size_t source_points = 0;       ///< source points used (finite, after downsampling)
  std::size_t dropped_non_finite = 0;  ///< source points dropped as NaN/Inf or zero range
  std::size_t inliers = 0;             ///< source points matched to a plane at the final pose
  double inlier_ratio = 0.0;           ///< inliers / source_points (fitness)
  double rms_distance_m = 0.0;         ///< RMS point-to-plane distance of the inliers (m, fitness)
  /// Σ JᵀJ of the whitened point-to-plane residuals at the final pose over (δθ, δp) — right
  /// perturbation of T_target_source, rotation first (input of the degeneracy detector; its
  /// inverse is the first-order covariance of the estimate).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();

  /// True when the pose is a registration result (converged or ran out of iterations).
  bool ok() const {
    return status == RegistrationStatus::kConverged || status == RegistrationStatus::kMaxIterations;
  }
};

}  // namespace fire_livwo
