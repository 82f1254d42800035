#pragma once
/// @file Point-to-plane measurement model of a registration: at every iteration each source point
/// is moved into the target frame with the current iterate x = T_target_source, associated with
/// the most likely plane of the target VoxelMap (re-association) and added as a
/// PointToPlaneFactor. It has the measurement-model signature of IteratedEskf::update(), so the
/// same object also serves a filter.
///
/// The association is the library's one, associate_point_to_plane()
/// (map/point_plane_association.hpp): gate covariance the point's noise rotated into the target
/// frame plus, in the wide-search phase, a pose term that widens the gate while the estimate is
/// still uncertain (annealed by the caller),
///   Σ_gate = R Σ_S Rᵀ + J P_gate Jᵀ,  J = [−R[ˢp]×, I]   (right perturbation, order (δθ, δp));
/// residual weight σ² = J_nq Σ_nq J_nqᵀ + nᵀ (R Σ_S Rᵀ + Σ_pose,Π) n (no current pose term).

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/point_plane_association.hpp>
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
  /// While it is non-zero and `max_search_m` > 0, each point's gate is widened by it and the point
  /// searches every voxel within 3σ of that uncertainty (capped at `max_search_m` metres),
  /// VoxelMap::find_plane_within; otherwise the ordinary find_plane() (home voxel and neighbour
  /// fallback) with the sensor noise alone.
  void set_gate_pose_covariance(const Eigen::Matrix<double, 6, 6>& P, double max_search_m = 1.0) {
    P_gate_ = P;
    max_search_m_ = max_search_m;
  }

  /// Measurement-model hook: associates every point at iterate x (associate_point_to_plane(),
  /// map/point_plane_association.hpp) and accumulates its factor.
  void accumulate(const State& x, int /*iteration*/, InformationAccumulator<State>& acc) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    // The pose term widens the gate only together with the wide search (the fine phase gates
    // with the sensor noise alone).
    const bool widen = max_search_m_ > 0.0 && !P_gate_.isZero(0.0);
    const Eigen::Matrix<double, 6, 6> P =
        widen ? P_gate_ : Eigen::Matrix<double, 6, 6>::Zero().eval();
    PointPlaneAssociationOptions options;
    options.max_search_m = widen ? max_search_m_ : 0.0;
    matched_ = 0;
    sum_sq_m2_ = 0.0;
    PointPlaneAssociation a;
    const std::size_t n = p_S_->size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3d& ps = (*p_S_)[i];
      if (!associate_point_to_plane(*map_, ps, (*cov_S_)[i], R, t, P, options, a)) continue;
      if (acc.add(PointToPlaneFactor(ps, a.normal_G, a.center_G, a.sigma_m), x)) {
        ++matched_;
        sum_sq_m2_ += a.distance_m * a.distance_m;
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
