#pragma once
/// @file The radar point-to-plane channel of the odometry (paper eq. (6)): the frame's static
/// radar points (the ego velocity's inliers: moving objects, false alarms and Doppler-inconsistent
/// ghosts never enter), moved to the frame end with the pose track, associated with the shared
/// VoxelMap under the radar noise model (range, azimuth, elevation σ — one to two orders of
/// magnitude above LiDAR's), Cauchy-weighted, reduced to one 6×6 pose block and passed through the
/// degeneracy-aware update (degeneracy_projection.hpp) like the LiDAR channel's. Geometric: its
/// information enters the detector's O_G, and it inserts its points into the map with the radar
/// noise model, tagged PointSource::kRadar.
///
/// Rows: point_plane_rows.hpp (the PointToPlaneFactor's linearisation, shared with the LiDAR
/// channel); σ²
/// holds the point's radar noise, the plane's own uncertainty, the plane's scan-pose term
/// (independent per point: radar rows are few and noisy) and `residual_variance_floor_m2`.

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/degeneracy_projection.hpp>
#include <fire_livwo/fusion/point_plane_rows.hpp>
#include <fire_livwo/fusion/radar_frame_processor.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>
#include <fire_livwo/map/point_plane_association.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <vector>

namespace fire_livwo {

/// What the radar point channel did over a run.
struct RadarPointChannelStats {
  std::size_t points_offered = 0;   ///< static points offered to the association
  std::size_t points_matched = 0;   ///< ... matched at the last iteration of used frames
  std::size_t frames_used = 0;      ///< frames it constrained
  std::size_t frames_too_few = 0;   ///< frames with fewer than min_matched_points matches
  std::size_t points_inserted = 0;  ///< radar points stored in the map
};

/// The radar point-to-plane channel over states holding (R_G_I, p_G_I); see the file comment.
template <class State>
class RadarPointChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kRadar;
  static constexpr UpdateStage kStage = UpdateStage::kGeometric;
  using PoseComponents = ComponentList<nav::R_G_I, nav::p_G_I>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  /// @param front_end  the frame's radar front end, shared with the Doppler channel
  /// @param mounting   T_I_R from the calibration
  RadarPointChannel(std::shared_ptr<RadarFrameProcessor> front_end, const RadarMounting& mounting)
      : fe_(std::move(front_end)), mount_(mounting) {
    if (fe_ == nullptr) throw std::invalid_argument("RadarPointChannel: no radar front end");
    detail::require(mount_.R_I_R.allFinite() && mount_.p_I_R.allFinite(), "RadarMounting",
                    "R_I_R/p_I_R", "non-finite", "must be finite");
  }

  /// "radar".
  const char* name() const { return "radar"; }
  /// The configuration in use (the front end's).
  const RadarChannelConfig& config() const { return fe_->config(); }
  /// Counts over the run.
  const RadarPointChannelStats& stats() const { return stats_; }

  /// Moves the frame's static points to the frame end, associates them at the predicted state
  /// and chooses the kept directions. Returns false when the frame holds no static radar point.
  bool prepare(const ChannelContext<State>& ctx, ChannelReport& report) {
    ScopedStageTimer timer(report.prepare_ms);
    report.kind = kKind;
    report.weight = weight_;
    prior_info_.setZero();
    projection_ = DegeneracyProjection{};
    assoc_.clear();
    suppressed_ = true;
    final_matched_ = 0;
    collect_points(fe_->process(*ctx.frame, *ctx.track));
    report.offered = static_cast<int>(p_I_.size());
    report.has_data = !p_I_.empty();
    if (!report.has_data || ctx.map == nullptr) return false;
    stats_.points_offered += p_I_.size();
    map_ = ctx.map;
    P_gate_ = ctx.P_pose;
    options_.variance_floor_m2 = config().residual_variance_floor_m2;
    options_.max_search_m = 0.0;
    options_.include_plane_pose_term = true;
    associate(*ctx.x);
    double sum_r2 = 0.0;
    for (const Association& a : assoc_) {
      Vector6 J;
      J.template head<3>() = a.J_theta_unit;
      J.template tail<3>() = a.n;
      prior_info_.noalias() += (a.inv_sigma * a.inv_sigma) * J * J.transpose();
      sum_r2 += a.p_I.squaredNorm();
    }
    const double range_m =
        assoc_.empty() ? 0.0 : std::sqrt(sum_r2 / static_cast<double>(assoc_.size()));
    projection_ = DegeneracyProjection::from_information(prior_info_, config().degeneracy, range_m);
    report.matched_first = static_cast<int>(assoc_.size());
    suppressed_ = report.matched_first < config().min_matched_points;
    if (suppressed_) ++stats_.frames_too_few;
    report.suppressed = suppressed_;
    projection_.describe(report);
    return true;
  }

  /// Weight from the mode policy (0 switches the channel off).
  void set_weight(double w) { weight_ = w; }
  /// Current weight.
  double weight() const { return weight_; }

  /// Measurement model of IteratedEskf::update(): re-associates at iterate x (iteration 0 reuses
  /// prepare()'s association), Cauchy weights, the pose block, the projection.
  void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc) {
    PoseInformation info;
    if (!pose_information(x, iteration, info)) return;
    acc.template add_information<PoseComponents>(info.H, info.g, info.cost, info.rows, info.rows);
  }

  /// The same rows as accumulate(), added to `sum` instead of the filter: what the odometry hands
  /// to the LiDAR channel when both match against one map, so that its map error is counted once
  /// (odometry.hpp). False when the channel adds nothing at x.
  bool pose_information(const State& x, int iteration, PoseInformation& sum) {
    if (suppressed_ || !(weight_ > 0.0) || map_ == nullptr) return false;
    if (iteration > 0) associate(x);
    const PointPlaneBlock b = point_plane_block(
        assoc_, x.template get<nav::R_G_I>(), x.template get<nav::p_G_I>(), config().cauchy_scale);
    final_matched_ = b.rows;
    if (b.rows == 0) return false;
    sum.H += projection_.project_information(weight_ * b.H);
    sum.g += projection_.project_gradient(weight_ * b.g);
    sum.cost += weight_ * b.cost;
    sum.rows += b.rows;
    return true;
  }

  /// After the update: the report's final counts.
  void finish(const State& /*x*/, ChannelReport& report) {
    report.matched = final_matched_;
    if (contributed()) {
      ++stats_.frames_used;
      stats_.points_matched += static_cast<std::size_t>(final_matched_);
    }
  }

  /// True when the channel added information to the last update.
  bool contributed() const { return !suppressed_ && weight_ > 0.0 && final_matched_ > 0; }
  /// Never: radar rows are Cauchy-weighted, not a reason to reject the whole update.
  bool inconsistent() const { return false; }
  /// Pose information at the predicted state over (δθ, δp), raw (the detector's H_G).
  const Matrix6& prior_information() const { return prior_info_; }
  /// The projection chosen for this frame.
  const DegeneracyProjection& projection() const { return projection_; }

  /// Inserts the frame's static points at the posterior pose (when `insert_into_map`); returns
  /// how many were stored.
  std::size_t insert(VoxelMap& map, const State& x, const Matrix6& P_pose) {
    if (!config().insert_into_map || p_S_.empty()) return 0;
    ScanPose pose;
    pose.R_G_I = x.template get<nav::R_G_I>();
    pose.p_G_I = x.template get<nav::p_G_I>();
    pose.cov_pose = P_pose;
    pose.R_I_S = mount_.R_I_R;
    pose.p_I_S = mount_.p_I_R;
    const InsertResult ins = map.insert_scan(p_S_, config().noise, pose);
    stats_.points_inserted += ins.inserted;
    return ins.inserted;
  }

  /// Whether insert() may run on a frame whose map-error channel (the LiDAR) was in use.
  bool inserts_beside_map_model() const { return config().insert_beside_lidar; }

  /// The static points of the last frame in I at its end [m].
  const std::vector<Vec3d>& points_I() const { return p_I_; }

 private:
  struct Association {
    Vec3d p_I;           // the point in I
    Vec3d n;             // unit normal in G
    Vec3d q;             // plane centre in G
    Vec3d J_theta_unit;  // ᴵp × Rᵀn at the association state
    double inv_sigma;    // 1 / σ of the distance
  };

  // Static points of every scan, in I at the frame end (p_I_) and in the radar frame at the frame
  // end (p_S_, for insertion with the radar's noise model), with their covariance in I.
  void collect_points(const std::vector<ProcessedRadarScan>& scans) {
    p_I_.clear();
    p_S_.clear();
    cov_I_.clear();
    const bool static_only = config().static_points_only;
    for (const ProcessedRadarScan& s : scans) {
      const EgoVelocityResult& ego = s.output.ego;
      if (static_only && !ego.usable()) continue;  // nothing tells static from moving
      const std::vector<RadarPoint>& pts = s.output.scan.points;
      const Mat3d R_end_R = s.T_end_t.R * mount_.R_I_R;  // radar at t → body at the frame end
      for (std::size_t i = 0; i < pts.size(); ++i) {
        if (static_only && (i >= ego.inlier.size() || !ego.inlier[i])) continue;
        const Vec3d p_R = pts[i].p_R.cast<double>();
        if (!p_R.allFinite() || !(p_R.norm() > 0.0)) continue;
        const Vec3d p_I = s.T_end_t * (mount_.R_I_R * p_R + mount_.p_I_R);
        p_I_.push_back(p_I);
        p_S_.push_back(mount_.R_I_R.transpose() * (p_I - mount_.p_I_R));
        cov_I_.push_back(R_end_R * config().noise.covariance(p_R) * R_end_R.transpose());
      }
    }
  }

  void associate(const State& x) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    assoc_.clear();
    PointPlaneAssociation out;
    for (std::size_t i = 0; i < p_I_.size(); ++i) {
      if (!associate_point_to_plane(*map_, p_I_[i], cov_I_[i], R, t, P_gate_, options_, out)) {
        continue;
      }
      assoc_.push_back(Association{p_I_[i], out.normal_G, out.center_G,
                                   p_I_[i].cross(R.transpose() * out.normal_G), 1.0 / out.sigma_m});
    }
  }

  std::shared_ptr<RadarFrameProcessor> fe_;
  RadarMounting mount_;
  std::vector<Vec3d> p_I_, p_S_;
  std::vector<Mat3d> cov_I_;
  const VoxelMap* map_ = nullptr;
  Matrix6 P_gate_ = Matrix6::Zero();
  PointPlaneAssociationOptions options_;
  std::vector<Association> assoc_;
  Matrix6 prior_info_ = Matrix6::Zero();
  DegeneracyProjection projection_;
  double weight_ = 1.0;
  int final_matched_ = 0;
  bool suppressed_ = true;
  RadarPointChannelStats stats_;
};

}  // namespace fire_livwo
