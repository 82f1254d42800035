#pragma once
/// @file Scores of an odometry trajectory against ground truth, the same way for every system:
///  - AvgErr (the paper's Table II figure): mean position error at the surveyed control points,
///    without any alignment (the start pose is known, as in the paper's experiment);
///  - ATE RMSE after the rigid SE(3) alignment that minimises it (Umeyama 1991, no scale);
///  - drift: position error at the last matched pose over the distance travelled.

#include <fire_livwo/eval/interpolate.hpp>
#include <fire_livwo/eval/stamped_pose.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace fire_livwo {

/// Options of evaluate_odometry().
struct OdometryMetricsOptions {
  /// Largest gap (s) between two ground-truth (or estimate) poses that is interpolated across.
  double max_interpolation_gap_s = 0.5;
};

/// Error at one control point.
struct ControlPointError {
  int id = 0;            ///< control point id
  double t = 0.0;        ///< time it was passed [s]
  bool covered = false;  ///< the estimate covers t (else error_m is NaN)
  double error_m = std::numeric_limits<double>::quiet_NaN();  ///< |p_est(t) − p_cp| [m]
};

/// The scores. Figures that cannot be computed (nothing matched) are NaN.
struct OdometryMetrics {
  double distance_m = 0.0;  ///< ground-truth path length over the matched span [m]
  double avg_err_m = std::numeric_limits<double>::quiet_NaN();    ///< mean control-point error [m]
  double max_err_m = std::numeric_limits<double>::quiet_NaN();    ///< worst control-point error [m]
  double ate_rmse_m = std::numeric_limits<double>::quiet_NaN();   ///< RMSE after SE(3) alignment
  double final_err_m = std::numeric_limits<double>::quiet_NaN();  ///< unaligned error, last pose
  double drift_pct = std::numeric_limits<double>::quiet_NaN();    ///< 100·final_err / distance
  std::size_t poses_matched = 0;         ///< estimate poses with a ground-truth counterpart
  std::size_t control_points_used = 0;   ///< control points the estimate covers
  std::size_t control_points_total = 0;  ///< control points given
  std::vector<ControlPointError> control_point_errors;  ///< per control point, in input order
  Eigen::Isometry3d alignment = Eigen::Isometry3d::Identity();  ///< T aligning estimate to truth
};

/// Scores `estimate` against `ground_truth` (both increasing in time, poses of I in G) and the
/// control points. Throws std::invalid_argument naming the trajectory and index when stamps are
/// not increasing or a pose is not finite.
inline OdometryMetrics evaluate_odometry(const StampedTrajectory& estimate,
                                         const StampedTrajectory& ground_truth,
                                         const std::vector<ControlPointRef>& control_points,
                                         const OdometryMetricsOptions& options = {}) {
  auto check = [](const StampedTrajectory& tr, const char* name) {
    for (std::size_t i = 0; i < tr.size(); ++i) {
      if (!std::isfinite(tr[i].t) || !tr[i].p_G_I.allFinite() ||
          !tr[i].q_G_I.coeffs().allFinite()) {
        throw std::invalid_argument(std::string("evaluate_odometry: ") + name + " pose " +
                                    std::to_string(i) + " is not finite");
      }
      if (i > 0 && !(tr[i].t > tr[i - 1].t)) {
        throw std::invalid_argument(std::string("evaluate_odometry: ") + name + " stamp " +
                                    std::to_string(i) + " (" + std::to_string(tr[i].t) +
                                    " s) does not increase");
      }
    }
  };
  check(estimate, "estimate");
  check(ground_truth, "ground truth");

  OdometryMetrics m;
  m.control_points_total = control_points.size();

  // Pairs (estimate, truth) at the estimate's stamps.
  std::vector<Eigen::Vector3d> est, gt;
  est.reserve(estimate.size());
  gt.reserve(estimate.size());
  for (const StampedPose& e : estimate) {
    const auto g = interpolate_pose(ground_truth, e.t, options.max_interpolation_gap_s);
    if (!g) continue;
    est.push_back(e.p_G_I);
    gt.push_back(g->p_G_I);
  }
  m.poses_matched = est.size();
  for (std::size_t i = 1; i < gt.size(); ++i) m.distance_m += (gt[i] - gt[i - 1]).norm();

  if (!est.empty()) {
    m.final_err_m = (est.back() - gt.back()).norm();
    if (m.distance_m > 0.0) m.drift_pct = 100.0 * m.final_err_m / m.distance_m;
  }
  if (est.size() >= 3) {
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(est.size()));
    Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(gt.size()));
    for (std::size_t i = 0; i < est.size(); ++i) {
      src.col(static_cast<Eigen::Index>(i)) = est[i];
      dst.col(static_cast<Eigen::Index>(i)) = gt[i];
    }
    // umeyama() degrades gracefully for collinear points (a straight run): the rotation about
    // the line is then arbitrary but the residual, which is what ATE measures, is still minimal.
    m.alignment.matrix() = Eigen::umeyama(src, dst, false);
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < est.size(); ++i)
      sum_sq += (m.alignment * est[i] - gt[i]).squaredNorm();
    m.ate_rmse_m = std::sqrt(sum_sq / static_cast<double>(est.size()));
  } else if (!est.empty()) {
    double sum_sq = 0.0;
    for (std::size_t i = 0; i < est.size(); ++i) sum_sq += (est[i] - gt[i]).squaredNorm();
    m.ate_rmse_m = std::sqrt(sum_sq / static_cast<double>(est.size()));
  }

  double sum = 0.0;
  for (const ControlPointRef& cp : control_points) {
    ControlPointError ce;
    ce.id = cp.id;
    ce.t = cp.t;
    const auto e = interpolate_pose(estimate, cp.t, options.max_interpolation_gap_s);
    if (e && cp.p_G.allFinite()) {
      ce.covered = true;
      ce.error_m = (e->p_G_I - cp.p_G).norm();
      sum += ce.error_m;
      ++m.control_points_used;
      m.max_err_m = std::isnan(m.max_err_m) ? ce.error_m : std::max(m.max_err_m, ce.error_m);
    }
    m.control_point_errors.push_back(ce);
  }
  if (m.control_points_used > 0) m.avg_err_m = sum / static_cast<double>(m.control_points_used);
  return m;
}

}  // namespace fire_livwo
