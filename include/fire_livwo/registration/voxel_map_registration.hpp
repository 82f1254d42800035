#pragma once
/// @file Point-to-plane registration of a source cloud against a VoxelMap built from a target
/// cloud, on the pose-only state SO(3) × R³ (fire_livwo::PoseState).
///
/// set_target() inserts the target scan (sensor frame, sensor at the origin) with the LiDAR noise
/// model into one VoxelMap per pyramid level (root voxels voxel_size_m·2^k). align() downsamples
/// the source, then runs Gauss–Newton from coarse to fine: at every iteration each source point is
/// re-associated at the current pose (PlaneAssociationModel) and the 6×6 normal equations
///   (Σ JᵢᵀJᵢ) δ = −Σ Jᵢᵀrᵢ,   x ← x ⊞ δ  (R·Exp(δθ), p + δp)
/// are solved. The association gate starts wide (the initial guess's uncertainty) and is annealed
/// by gate_decay per iteration down to the sensor noise, so a guess half a metre off still finds
/// its planes while the final association is tight.

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/map/voxel_map.hpp>
#include <fire_livwo/registration/plane_association_model.hpp>
#include <fire_livwo/registration/registration_config.hpp>
#include <fire_livwo/registration/registration_result.hpp>
#include <fire_livwo/registration/voxel_grid_filter.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <memory>
#include <vector>

namespace fire_livwo {

/// Aligns source clouds to one target cloud; see the file comment. set_target() once, align() as
/// often as needed (align() is const and may run concurrently on one target).
class VoxelMapRegistration {
 public:
  /// Throws std::invalid_argument naming the key on a bad configuration.
  explicit VoxelMapRegistration(const RegistrationConfig& config = RegistrationConfig{})
      : config_(config) {
    config_.validate();
  }

  /// The configuration in use.
  const RegistrationConfig& config() const { return config_; }

  /// Builds the target maps from `target` (target sensor frame, m). NaN/Inf and zero-range points
  /// are dropped and counted. Returns the insertion counts of the finest map.
  InsertResult set_target(const std::vector<Eigen::Vector3d>& target) {
    maps_.clear();
    std::vector<Eigen::Vector3d> pts;
    const std::vector<std::size_t> keep = voxel_grid_indices(target, config_.target_voxel_m);
    pts.reserve(keep.size());
    for (const std::size_t i : keep) pts.push_back(target[i]);
    const std::size_t non_finite = target.size() - count_finite(target);
    InsertResult finest;
    for (int level = 0; level < config_.pyramid_levels; ++level) {
      maps_.push_back(std::make_unique<VoxelMap>(config_.map_for_level(level)));
      maps_.back()->reserve(pts.size());
      const InsertResult r = maps_.back()->insert_scan(pts, config_.noise, ScanPose{});
      if (level == 0) finest = r;
    }
    finest.dropped_non_finite += non_finite;
    target_planes_ = maps_.empty() ? 0 : maps_.front()->stats().planes;
    return finest;
  }

  /// True when a target with at least one plane is set.
  bool has_target() const { return !maps_.empty() && target_planes_ > 0; }

  /// The target map of pyramid level `level` (0 = finest). Requires set_target().
  const VoxelMap& target_map(int level = 0) const {
    return *maps_.at(static_cast<std::size_t>(level));
  }

  /// Aligns `source` (source sensor frame, m) to the target starting from `initial`
  /// (T_target_source guess). Never throws on bad data: the status says what happened.
  RegistrationResult align(const std::vector<Eigen::Vector3d>& source,
                           const Eigen::Isometry3d& initial = Eigen::Isometry3d::Identity()) const {
    RegistrationResult result;
    result.T_target_source = initial;
    if (!initial.matrix().allFinite()) {
      result.status = RegistrationStatus::kNonFiniteInitial;
      return result;
    }
    if (!has_target()) {
      result.status = RegistrationStatus::kEmptyTarget;
      return result;
    }
    std::vector<Vec3d> p_S;
    std::vector<Mat3d> cov_S;
    std::size_t zero_range = 0;
    for (const std::size_t i : voxel_grid_indices(source, config_.source_voxel_m)) {
      const Vec3d& p = source[i];
      if (!(p.norm() >= std::max(config_.map.min_range_m, 1e-9))) {
        ++zero_range;
        continue;
      }
      p_S.push_back(p);
      cov_S.push_back(config_.noise.covariance(p));
    }
    result.dropped_non_finite = source.size() - count_finite(source) + zero_range;
    result.source_points = p_S.size();
    if (p_S.empty()) {
      result.status = RegistrationStatus::kEmptySource;
      return result;
    }

    PoseState x;
    // Re-orthonormalise the guess (a typed-in 4×4 is rarely exactly orthonormal).
    x.get<nav::R_G_I>() = Eigen::Quaterniond(initial.rotation()).normalized().toRotationMatrix();
    x.get<nav::p_G_I>() = initial.translation();
    const double deg = M_PI / 180.0;
    const double tol_r = config_.convergence_rotation_deg * deg;
    const double tol_t = config_.convergence_translation_m;
    double gate_scale = 1.0;
    InformationAccumulator<PoseState> acc;
    result.status = RegistrationStatus::kMaxIterations;

    // Even subsample for the widened-gate iterations.
    std::vector<Vec3d> p_sub;
    std::vector<Mat3d> cov_sub;
    const std::size_t n_coarse = static_cast<std::size_t>(config_.coarse_max_points);
    const bool subsample = n_coarse > 0 && p_S.size() > n_coarse;
    if (subsample) {
      for (std::size_t k = 0; k < n_coarse; ++k) {
        const std::size_t i = k * p_S.size() / n_coarse;
        p_sub.push_back(p_S[i]);
        cov_sub.push_back(cov_S[i]);
      }
    }

    for (int level = config_.pyramid_levels - 1; level >= 0; --level) {
      const VoxelMap& map = *maps_[static_cast<std::size_t>(level)];
      PlaneAssociationModel<PoseState> fine(map, p_S, cov_S);
      PlaneAssociationModel<PoseState> coarse(map, subsample ? p_sub : p_S,
                                              subsample ? cov_sub : cov_S);
      for (int it = 0; it < config_.max_iterations_per_level; ++it) {
        // Coarse phase (gate wider than kCoarseGate of the initial uncertainty): few points, wide
        // search. Then every point, ordinary search, gate still widened until annealed.
        const bool coarse_phase = gate_scale > kCoarseGate;
        PlaneAssociationModel<PoseState>& model = coarse_phase ? coarse : fine;
        model.set_gate_pose_covariance(gate_covariance(gate_scale),
                                       coarse_phase ? config_.max_search_m : 0.0);
        acc.reset();
        model.accumulate(x, it, acc);
        if (acc.counts().factors_used < config_.min_matches) {
          result.status = RegistrationStatus::kTooFewMatches;
          break;
        }
        Eigen::Matrix<double, 6, 6> H = acc.information();
        H.diagonal().array() += 1e-9 * H.diagonal().maxCoeff();  // keeps a null direction finite
        const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(H);
        const Eigen::Matrix<double, 6, 1> delta = ldlt.solve(-acc.gradient());
        if (ldlt.info() != Eigen::Success || !delta.allFinite()) {
          result.status = RegistrationStatus::kSolverFailed;
          break;
        }
        x = x.plus(delta);
        ++result.iterations;
        const bool small = delta.head<3>().norm() < tol_r && delta.tail<3>().norm() < tol_t;
        const bool annealed = gate_scale == 0.0;
        gate_scale = gate_scale * config_.gate_decay < 1e-3 ? 0.0 : gate_scale * config_.gate_decay;
        // A widened-gate step under 5 mm and 0.03° means the coarse phase has settled: drop the
        // widening at once instead of annealing it step by step.
        if (gate_scale > 0.0 && delta.tail<3>().norm() < 0.005 &&
            delta.head<3>().norm() < 0.03 * deg) {
          gate_scale = 0.0;
        }
        if (small && (annealed || level > 0)) {
          if (level == 0) result.status = RegistrationStatus::kConverged;
          break;
        }
      }
      if (result.status == RegistrationStatus::kTooFewMatches ||
          result.status == RegistrationStatus::kSolverFailed) {
        break;
      }
    }

    x.normalize();
    result.T_target_source.linear() = x.get<nav::R_G_I>();
    result.T_target_source.translation() = x.get<nav::p_G_I>();
    result.converged = result.status == RegistrationStatus::kConverged;
    // Fitness and information at the final pose, with the sensor-noise gate of the finest map.
    PlaneAssociationModel<PoseState> final_model(*maps_.front(), p_S, cov_S);
    acc.reset();
    final_model.accumulate(x, 0, acc);
    result.inliers = final_model.matched();
    result.inlier_ratio =
        static_cast<double>(result.inliers) / static_cast<double>(result.source_points);
    result.rms_distance_m =
        result.inliers > 0
            ? std::sqrt(final_model.sum_squared_distance_m2() / static_cast<double>(result.inliers))
            : 0.0;
    result.information = acc.information();
    return result;
  }

 private:
  static constexpr double kCoarseGate = 0.1;

  Eigen::Matrix<double, 6, 6> gate_covariance(double scale) const {
    Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
    if (scale == 0.0) return P;
    const double sr = scale * config_.initial_sigma_deg * M_PI / 180.0;
    const double sp = scale * config_.initial_sigma_m;
    P.diagonal() << sr * sr, sr * sr, sr * sr, sp * sp, sp * sp, sp * sp;
    return P;
  }

  static std::size_t count_finite(const std::vector<Eigen::Vector3d>& pts) {
    std::size_t n = 0;
    for (const auto& p : pts) n += p.allFinite() ? 1 : 0;
    return n;
  }

  RegistrationConfig config_;
  std::vector<std::unique_ptr<VoxelMap>> maps_;
  std::size_t target_planes_ = 0;
};

}  // namespace fire_livwo
