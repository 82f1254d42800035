#pragma once
/// @file Point-to-plane measurement model of a registration: at every iteration each source point
/// is moved into the target frame with the current iterate x = T_target_source, associated with
/// the most likely plane of the target VoxelMap (re-association) and added as a
/// PointToPlaneFactor. It has the measurement-model signature of IteratedEskf::update(), so the
/// same object also serves a filter.
///
/// Gate covariance: the point's noise rotated into the target frame plus a pose term that widens
/// the gate while the estimate is still uncertain (annealed by the caller),
///   Σ_gate = R Σ_S Rᵀ + J P_gate Jᵀ,  J = [−R[ˢp]×, I]   (right perturbation, order (δθ, δp)).
/// Residual weight: σ² = J_nq Σ_nq J_nqᵀ + nᵀ R Σ_S Rᵀ n (point_to_plane_variance(), no pose term).

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fire_livwo {

/// Re-associating point-to-plane model over states holding (R_G_I, p_G_I) — here G is the target
/// frame and I the source frame.
template <class State>
class PlaneAssociationModel {
 public:
  /// @param map     target map (not owned; must outlive the model)
  /// @param p_S     source points (source frame, m), finite
  /// @param cov_S   their covariances (source frame, m²), same size as p_S
  PlaneAssociationModel(const VoxelMap& map, const std::vector<Vec3d>& p_S,
                        const std::vector<Mat3d>& cov_S)
      : map_(&map), p_S_(&p_S), cov_S_(&cov_S) {}

  /// Pose covariance (δθ [rad], δp [m]) added to the association gate; zero for the sensor noise
  /// alone.
  /// While it is non-zero and `max_search_m` > 0, each point searches every voxel within 3σ of
  /// that uncertainty (capped at `max_search_m` metres), VoxelMap::find_plane_within; otherwise
  /// the ordinary find_plane() (home voxel and neighbour fallback).
  void set_gate_pose_covariance(const Eigen::Matrix<double, 6, 6>& P, double max_search_m = 1.0) {
    P_gate_ = P;
    max_search_m_ = max_search_m;
  }

  /// Measurement-model hook: associates every point at iterate x and accumulates its factor.
  void accumulate(const State& x, int /*iteration*/, InformationAccumulator<State>& acc) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    const Mat3d P_rr = P_gate_.topLeftCorner<3, 3>();
    const Mat3d P_rp = P_gate_.topRightCorner<3, 3>();
    const Mat3d P_pp = P_gate_.bottomRightCorner<3, 3>();
    const bool widen = !P_gate_.isZero(0.0);
    matched_ = 0;
    sum_sq_m2_ = 0.0;
    PlaneMatch match;
    const std::size_t n = p_S_->size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3d& ps = (*p_S_)[i];
      const Vec3d p_T = R * ps + t;
      const Mat3d cov_meas = R * (*cov_S_)[i] * R.transpose();
      Mat3d cov_gate = cov_meas;
      if (widen && max_search_m_ > 0.0) {
        const Mat3d A = -R * so3::hat(ps);  // ∂p_T/∂δθ
        const Mat3d AP_rp = A * P_rp;
        cov_gate += A * P_rr * A.transpose() + AP_rp + AP_rp.transpose() + P_pp;
      }
      bool found = false;
      if (widen && max_search_m_ > 0.0) {
        // Search as far as the pose uncertainty can move the point (3σ), at most max_search_m_.
        const double r =
            std::min(3.0 * std::sqrt((cov_gate - cov_meas).diagonal().maxCoeff()), max_search_m_);
        found = map_->find_plane_within(p_T, cov_gate, r, match);
      } else {
        found = map_->find_plane(p_T, cov_gate, match);
      }
      if (!found) continue;
      const double n_norm = match.normal.norm();
      if (!(std::abs(n_norm - 1.0) < 1e-3)) continue;
      const Vec3d nrm = match.normal / n_norm;
      const double var =
          point_to_plane_variance(nrm, match.center, match.plane_covariance, p_T, cov_meas);
      if (!(var > 0.0) || !std::isfinite(var)) continue;
      if (acc.add(PointToPlaneFactor(ps, nrm, match.center, std::sqrt(var)), x)) {
        ++matched_;
        sum_sq_m2_ += match.distance_m * match.distance_m;
      }
    }
  }

  /// Points that entered the last accumulation.
  std::size_t matched() const { return matched_; }
  /// Σ d² (m²) of the unwhitened point-to-plane distances of the last accumulation.
  double sum_squared_distance_m2() const { return sum_sq_m2_; }

 private:
  const VoxelMap* map_;
  const std::vector<Vec3d>* p_S_;
  const std::vector<Mat3d>* cov_S_;
  Eigen::Matrix<double, 6, 6> P_gate_ = Eigen::Matrix<double, 6, 6>::Zero();
  double max_search_m_ = 1.0;
  std::size_t matched_ = 0;
  double sum_sq_m2_ = 0.0;
};

}  // namespace fire_livwo
