#pragma once
/// @file The LiDAR point-to-plane measurement model of the iterated update (paper eq. (5)):
/// at every iteration each undistorted point is moved into G with the current iterate, associated
/// with the most likely VoxelMap plane (re-association, as FAST-LIO2 / VoxelMap do) and turned
/// into a PointToPlaneFactor.
///
/// Association gate: the point's world covariance is the LiDAR noise rotated into G plus the
/// prior pose uncertainty, Σ_G = R Σ_I Rᵀ + J P_pose Jᵀ, J = [−R[ᴵp]×, I] (VoxelMap). Residual
/// weight: σ² = J_nq Σ_nq J_nqᵀ + nᵀ R Σ_I Rᵀ n + floor — without the pose term, which the prior
/// already carries (VoxelMap's `1 / (0.001 + σ²)`).
///
/// Other modalities add their own models to the same IteratedEskf::update() call.

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fire_livwo {

/// Point-to-plane measurement model over the states that hold (R_G_I, p_G_I).
template <class State>
class LidarPlaneModel {
 public:
  /// @param map                 the map to associate with (not modified)
  /// @param min_matches         fewer matches at the first iteration: the model adds nothing
  /// @param variance_floor_m2   added to every residual variance (m²)
  LidarPlaneModel(const VoxelMap& map, int min_matches, double variance_floor_m2)
      : map_(&map), min_matches_(min_matches), floor_m2_(variance_floor_m2) {}

  /// Sets the points of this frame: ᴵp (IMU frame, at the scan end) with their IMU-frame
  /// covariance, and the prior pose covariance (order δθ, δp) used in the association gate.
  /// Buffers are reused across frames.
  void set_points(const std::vector<Eigen::Vector3d>& p_I,
                  const std::vector<Eigen::Matrix3d>& cov_I,
                  const Eigen::Matrix<double, 6, 6>& cov_pose) {
    p_I_ = &p_I;
    cov_I_ = &cov_I;
    cov_pose_ = cov_pose;
    matched_ = 0;
    first_matched_ = 0;
    suppressed_ = false;
  }

  /// Measurement-model hook of IteratedEskf::update(): associates and accumulates at iterate x.
  void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc) {
    if (p_I_ == nullptr) return;
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    const Mat3d P_rr = cov_pose_.template topLeftCorner<3, 3>();
    const Mat3d P_rp = cov_pose_.template topRightCorner<3, 3>();
    const Mat3d P_pp = cov_pose_.template bottomRightCorner<3, 3>();
    factors_.clear();
    PlaneMatch match;
    const std::size_t n = p_I_->size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3d& pi = (*p_I_)[i];
      const Vec3d p_G = R * pi + t;
      const Mat3d cov_meas = R * (*cov_I_)[i] * R.transpose();
      const Mat3d A = -R * so3::hat(pi);  // ∂p_G/∂δθ
      const Mat3d AP_rp = A * P_rp;
      const Mat3d cov_assoc =
          cov_meas + A * P_rr * A.transpose() + AP_rp + AP_rp.transpose() + P_pp;
      if (!map_->find_plane(p_G, cov_assoc, match)) continue;
      const double n_norm = match.normal.norm();
      if (!(n_norm > 0.5)) continue;
      const Vec3d nrm = match.normal / n_norm;
      const double var =
          point_to_plane_variance(nrm, match.center, match.plane_covariance, p_G, cov_meas) +
          floor_m2_;
      if (!(var > 0.0) || !std::isfinite(var)) continue;
      factors_.emplace_back(pi, nrm, match.center, std::sqrt(var), PlaneResidualSource::kLidar);
    }
    matched_ = static_cast<int>(factors_.size());
    if (iteration == 0) {
      first_matched_ = matched_;
      suppressed_ = matched_ < min_matches_;
    }
    if (suppressed_) return;  // too few matches: no update from this frame
    acc.add_all(factors_, x);
  }

  /// Matches at the last iteration.
  int matched() const { return matched_; }
  /// Matches at the first iteration (at the predicted state).
  int first_matched() const { return first_matched_; }
  /// True when the first iteration found fewer than min_matches planes (nothing was added).
  bool suppressed() const { return suppressed_; }
  /// The factors of the last iteration (e.g. for the geometric degeneracy detector).
  const std::vector<PointToPlaneFactor>& factors() const { return factors_; }

 private:
  const VoxelMap* map_;
  int min_matches_;
  double floor_m2_;
  const std::vector<Eigen::Vector3d>* p_I_ = nullptr;
  const std::vector<Eigen::Matrix3d>* cov_I_ = nullptr;
  Eigen::Matrix<double, 6, 6> cov_pose_ = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<PointToPlaneFactor> factors_;
  int matched_ = 0;
  int first_matched_ = 0;
  bool suppressed_ = false;
};

}  // namespace fire_livwo
