#pragma once
/// @file The LiDAR channel of the odometry (paper eq. (5), FAST-LIO2 / VoxelMap): preprocessing
/// at the predicted state (lidar_preprocessor.hpp), point-to-plane association with the VoxelMap
/// re-done at every iteration (map/point_plane_association.hpp, shared with the registration),
/// IRLS weights, a noise scale estimated from the residuals, and the degeneracy-aware update
/// (degeneracy_projection.hpp): the channel reduces its rows to one 6×6 pose block and hands the
/// filter only the directions the geometry constrains.
///
/// Rows: point_plane_rows.hpp (the PointToPlaneFactor's linearisation, shared with the radar
/// point channel), with the noise scale, the projection and the map error applied to the reduced
/// block.

#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/point_to_plane_factor.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/degeneracy_projection.hpp>
#include <fire_livwo/fusion/lidar_preprocessor.hpp>
#include <fire_livwo/fusion/map_error_model.hpp>
#include <fire_livwo/fusion/plane_fit_error.hpp>
#include <fire_livwo/fusion/point_plane_rows.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>
#include <fire_livwo/map/point_plane_association.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

namespace fire_livwo {

/// The LiDAR point-to-plane channel over states holding (R_G_I, p_G_I); see the file comment.
template <class State>
class LidarChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kLidar;
  static constexpr UpdateStage kStage = UpdateStage::kGeometric;
  using PoseComponents = ComponentList<nav::R_G_I, nav::p_G_I>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  /// @param config  validated here (throws std::invalid_argument naming the key and value)
  /// @param T_I_L   LiDAR extrinsic (maps LiDAR-frame points into I)
  LidarChannel(const LidarChannelConfig& config, const Pose& T_I_L)
      : config_(validated(config)), T_I_L_(T_I_L), pre_(config, T_I_L) {}

  /// "lidar".
  const char* name() const { return "lidar"; }
  /// The configuration in use.
  const LidarChannelConfig& config() const { return config_; }
  /// The extrinsic.
  const Pose& extrinsic() const { return T_I_L_; }

  /// Filters the frame's scan (NaN, range, intensity), undistorts and samples it, associates the
  /// update points at the predicted state and chooses the kept directions. Returns false when
  /// there is nothing to offer (no scan, or fewer valid points than min_scan_points).
  bool prepare(const ChannelContext<State>& ctx, ChannelReport& report) {
    ScopedStageTimer timer(report.prepare_ms);
    report.kind = kKind;
    report.weight = weight_;
    prior_info_.setZero();
    projection_ = DegeneracyProjection{};
    assoc_.clear();
    suppressed_ = true;
    final_matched_ = 0;
    noise_scale_ = 1.0;
    counts_ = LidarPointCounts{};
    pre_.filter(ctx.frame->scan, counts_);
    if (counts_.valid < static_cast<std::size_t>(config_.min_scan_points)) return false;
    pre_.undistort_and_sample(*ctx.track, ctx.frame->t_end, counts_);
    report.offered = static_cast<int>(counts_.update_points);
    report.has_data = report.offered > 0;
    if (!report.has_data || ctx.map == nullptr) return false;
    map_ = ctx.map;
    P_gate_ = ctx.P_pose;
    R_prior_ = ctx.x->template get<nav::R_G_I>();
    t_prior_ = ctx.x->template get<nav::p_G_I>();
    options_.variance_floor_m2 = config_.residual_variance_floor_m2;
    options_.max_search_m = ctx.widen_search ? config_.lost_search_max_m : 0.0;
    options_.include_plane_pose_term = !config_.map_error_common;
    associate(*ctx.x);
    // The information of the geometry at the predicted state: what the detector and the
    // projection read (unweighted rows, before any robust weight or projection).
    const Mat3d& R = ctx.x->template get<nav::R_G_I>();
    Matrix6 tilt_info =
        Matrix6::Zero();  // E[ΔJᵀΔJ] of the normals' noise (degeneracy_projection.hpp)
    double sum_r2 = 0.0, sum_w = 0.0;
    const Vec3d& t = ctx.x->template get<nav::p_G_I>();
    Matrix6 map_cov = Matrix6::Zero();  // Σ w · (the plane's rigid error moved to the body), G
    const bool plane_fit = config_.map_error_common && config_.map_error_plane_fit;
    plane_fit_.clear();
    for (const Association& a : assoc_) {
      Vector6 J;
      J.template head<3>() = a.J_theta_unit;
      J.template tail<3>() = a.n;
      const double w = a.inv_sigma * a.inv_sigma;
      prior_info_.noalias() += w * J * J.transpose();
      sum_r2 += a.p_I.squaredNorm();
      sum_w += w;
      if (config_.map_error_common) map_cov.noalias() += w * map_error_at(a, t);
      if (plane_fit) plane_fit_.add(J, w, R * a.p_I + t, a.n, a.q, a.cov_nq);
      if (config_.degeneracy.debias_normal_noise) {
        Eigen::Matrix<double, 3, 6> A;
        A.template leftCols<3>() = -R * so3::hat(a.p_I);
        A.template rightCols<3>().setIdentity();
        tilt_info.noalias() += w * A.transpose() * a.cov_nq.template topLeftCorner<3, 3>() * A;
      }
    }
    const double range_m =
        assoc_.empty() ? 0.0 : std::sqrt(sum_r2 / static_cast<double>(assoc_.size()));
    projection_ = DegeneracyProjection::from_information(prior_info_ - tilt_info,
                                                         config_.degeneracy, range_m);
    hold_degenerate_direction();
    // The map's uncertainty where this scan matched (information-weighted mean of the planes'
    // scan-pose terms at the body), treated as one rigid error common to every match, in the
    // filter's pose error coordinates: δθ_m = Rᵀ δφ (right perturbation), δp_m.
    map_pose_cov_.setZero();
    map_cov_G_.setZero();
    if (config_.map_error_common && sum_w > 0.0) {
      map_cov_G_ = map_cov / sum_w;
      // The matched planes' own fitting errors, common to their points (plane_fit_error.hpp),
      // moved from the filter's (δθ, δp) to (δφ = R δθ, δp).
      if (plane_fit) map_cov_G_ += to_world(R, plane_fit_.covariance(prior_info_));
      map_cov_G_ = 0.5 * (map_cov_G_ + map_cov_G_.transpose()).eval();
      map_pose_cov_ = to_body(R, map_cov_G_);
    }
    prepare_map_relative();
    report.matched_first = static_cast<int>(assoc_.size());
    suppressed_ = report.matched_first < config_.min_matched_points ||
                  report.match_ratio() < config_.min_match_ratio;
    report.suppressed = suppressed_;
    projection_.describe(report);
    return true;
  }

  /// Weight from the mode policy (0 switches the channel off).
  void set_weight(double w) { weight_ = w; }
  /// Current weight.
  double weight() const { return weight_; }

  /// Measurement model of IteratedEskf::update(): re-associates at iterate x (iteration 0 reuses
  /// the association of prepare(), made at the same state), reduces the weighted rows to the pose
  /// block, scales by the noise estimate and projects out the dropped directions.
  void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc) {
    accumulate(x, iteration, acc, nullptr);
  }

  /// The same, with `shared`: another geometric channel's pose information against the same map
  /// (radar points), added to this scan's before the map-error model so that the map's error is
  /// counted once for both (odometry.hpp, "one map, one map error").
  void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc,
                  const PoseInformation* shared) {
    if (!models_map_error()) shared = nullptr;
    if (suppressed_ || !(weight_ > 0.0) || map_ == nullptr) return;
    if (iteration > 0) associate(x);
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    const PointPlaneBlock b = point_plane_block(assoc_, R, t, config_.robust.cauchy_scale);
    const int rows = static_cast<int>(assoc_.size());
    if (rows == 0 || !(b.sum_w > 0.0)) {
      if (shared != nullptr) {  // nothing of ours this iteration: the other's on its own
        acc.template add_information<PoseComponents>(shared->H, shared->g, shared->cost,
                                                     shared->rows, shared->rows);
      }
      return;
    }
    noise_scale_ = config_.robust.estimate_noise_scale ? std::max(1.0, b.cost / b.sum_w) : 1.0;
    const double k = weight_ / noise_scale_;
    final_matched_ = rows;
    Matrix6 Hp = projection_.project_information(k * b.H);
    Vector6 gp = projection_.project_gradient(k * b.g);
    double cost = k * b.cost;
    int all_rows = rows;
    if (shared != nullptr) {
      Hp += shared->H, gp += shared->g, cost += shared->cost, all_rows += shared->rows;
    }
    if (config_.map_error_common && map_relative_) {
      marginalise_independent(P_tilt_, Hp, gp);
      map_relative_position(R, t, Hp, gp);
    } else if (config_.map_error_common) {
      marginalise_independent(map_pose_cov_, Hp, gp);
    }
    acc.template add_information<PoseComponents>(Hp, gp, cost, all_rows, all_rows);
  }

  /// True when this frame's rows go through the map-error model (map_error_common, and the scan
  /// matched enough to be used): other channels matched against the same map hand their pose
  /// information to accumulate() instead of adding it on their own.
  bool models_map_error() const {
    return config_.map_error_common && !suppressed_ && weight_ > 0.0 && map_ != nullptr;
  }

  /// After the update: the report's final counts.
  void finish(const State& /*x*/, ChannelReport& report) {
    report.matched = final_matched_;
    report.noise_scale = noise_scale_;
    counts_.matched = final_matched_;
  }

  /// True when the channel added information to the last update.
  bool contributed() const { return !suppressed_ && weight_ > 0.0 && final_matched_ > 0; }
  /// The frame is inconsistent with the map: the residuals needed more than max_noise_scale.
  bool inconsistent() const {
    return contributed() && noise_scale_ > config_.robust.max_noise_scale;
  }

  /// Pose information at the predicted state over (δθ, δp), raw (the detector's H_G).
  const Matrix6& prior_information() const { return prior_info_; }
  /// The projection chosen for this frame.
  const DegeneracyProjection& projection() const { return projection_; }

  /// Inserts the frame's downsampled points at the posterior pose; returns how many were stored.
  std::size_t insert(VoxelMap& map, const State& x, const Matrix6& P_pose) {
    ScanPose pose;
    pose.R_G_I = x.template get<nav::R_G_I>();
    pose.p_G_I = x.template get<nav::p_G_I>();
    pose.cov_pose = P_pose;
    pose.R_I_S = T_I_L_.R;
    pose.p_I_S = T_I_L_.p;
    const InsertResult ins = map.insert_scan(pre_.points_L(), config_.noise, pose);
    counts_.map_inserted = ins.inserted;
    return ins.inserted;
  }

  /// Point counts of the current frame.
  const LidarPointCounts& counts() const { return counts_; }
  /// The downsampled, undistorted points of the last frame in L at its end [m].
  const std::vector<Eigen::Vector3d>& points_L() const { return pre_.points_L(); }

 private:
  struct Association {
    Vec3d p_I;           // the point in I
    Vec3d n;             // unit normal in G
    Vec3d q;             // plane centre in G
    Vec3d J_theta_unit;  // ᴵp × Rᵀn at the association state (for the prior information)
    Matrix6 cov_nq;      // covariance of the plane fit over (n, q)
    Mat3d cov_map;       // the plane's scan-pose term Σ_qq at its centre (G, m²)
    Mat3d cov_rot;       // its attitude part Σ_φφ (G, rad²)
    Mat3d cov_rot_pos;   // Cov(δφ, δq) (G, rad·m)
    double inv_sigma;    // 1 / σ of the distance
  };

  // Hysteresis of a dropped translation direction (DegeneracyAwareConfig::release_ratio).
  void hold_degenerate_direction() {
    const DegeneracyAwareConfig& c = config_.degeneracy;
    if (!c.enabled) return;
    if (held_) {
      if (projection_.drops_translation(held_dir_)) {
        above_ = 0;
      } else if (projection_.translation_information(held_dir_) >
                 c.release_ratio * projection_.translation_threshold()) {
        if (++above_ >= c.release_frames) held_ = false;
      } else {
        above_ = 0;
      }
      if (held_ && !projection_.drops_translation(held_dir_)) {
        projection_.force_drop_translation(held_dir_);
      }
    }
    if (projection_.translation().dropped > 0) {
      held_dir_ = projection_.translation().weakest();
      if (!held_) above_ = 0;
      held_ = true;
    }
  }

  // All rows share an error e ~ N(0, P_e) independent of the pose prior (map_error_model.hpp).
  static void marginalise_independent(const Matrix6& P_e, Matrix6& H, Vector6& g) {
    marginalise_independent_map_error<6>(P_e, H, g);
  }

  // A covariance over the filter's (δθ, δp) in (δφ = R δθ in G, δp).
  static Matrix6 to_world(const Mat3d& R, const Matrix6& C_body) {
    Matrix6 T = Matrix6::Identity();
    T.template topLeftCorner<3, 3>() = R;
    const Matrix6 C = T * C_body * T.transpose();
    return 0.5 * (C + C.transpose());
  }

  // A covariance over (δφ in G, δp) in the filter's (δθ = Rᵀ δφ, δp).
  static Matrix6 to_body(const Mat3d& R, const Matrix6& C_G) {
    Matrix6 T = Matrix6::Identity();
    T.template topLeftCorner<3, 3>() = R.transpose();
    const Matrix6 C = T * C_G * T.transpose();
    return 0.5 * (C + C.transpose());
  }

  // The map's POSITION (and, with map_error_inherit_heading, HEADING) errors are inherited
  // (map_error_correlated; the inherited model of map_error_model.hpp): this filter built the map
  // from earlier poses, whose position and yaw errors the current one still carries — nothing in
  // LIO observes them absolutely — so the position σ never falls below the map's and grows like
  // an odometry's.
  // The TILT part of the map error (rotation about the horizontal axes of G) stays independent
  // (marginalise_independent): gravity does observe roll and pitch, so the attitude may become
  // more certain than the map it was matched to, and an inherited model would then leave the tilt
  // block of P_δ at zero and nothing to correct the tilt (the whole attitude inherited diverged on
  // the clip).
  void prepare_map_relative() {
    map_relative_ = false;
    if (!config_.map_error_common || !config_.map_error_correlated) return;
    // Split the map's error (G) into position [+ heading] (inherited) and the rest of the
    // rotation (independent).
    Matrix6 Pi_h = Matrix6::Identity(), Pi_t = Matrix6::Zero();
    const Vec3d z = Vec3d::UnitZ();
    const Mat3d Z = config_.map_error_inherit_heading ? Mat3d(z * z.transpose()) : Mat3d::Zero();
    Pi_h.template topLeftCorner<3, 3>() = Z;
    Pi_t.template topLeftCorner<3, 3>() = Mat3d::Identity() - Z;
    P_tilt_ = to_body(R_prior_, Pi_t * map_cov_G_ * Pi_t);
    map_relative_ = inherited_.prepare(P_gate_, to_body(R_prior_, Pi_h * map_cov_G_ * Pi_h));
  }

  void map_relative_position(const Mat3d& R, const Vec3d& t, Matrix6& H, Vector6& g) const {
    Vector6 d;
    d.template head<3>() = so3::Log(Mat3d(R_prior_.transpose() * R));
    d.template tail<3>() = t - t_prior_;
    inherited_.apply(d, H, g);
  }

  // The rigid error (δφ, δq) of the plane of `a` (δq at its centre c) as seen from the body at t:
  // the map point x moves by δφ × (x − c) + δq, i.e. by δφ × (x − t) + δt with
  // δt = δq + [c − t]× δφ. Returns Cov(δφ, δt) (G; rotation first). Without map_error_rotation
  // only the offset block Σ_qq.
  Matrix6 map_error_at(const Association& a, const Vec3d& t) const {
    Matrix6 C = Matrix6::Zero();
    if (!config_.map_error_rotation) {
      C.template bottomRightCorner<3, 3>() = a.cov_map;
      return C;
    }
    const Mat3d S = so3::hat(a.q - t);
    const Mat3d B = a.cov_rot_pos + a.cov_rot * S.transpose();  // Cov(δφ, δt)
    const Mat3d SB = S * a.cov_rot_pos;
    C.template topLeftCorner<3, 3>() = a.cov_rot;
    C.template topRightCorner<3, 3>() = B;
    C.template bottomLeftCorner<3, 3>() = B.transpose();
    C.template bottomRightCorner<3, 3>() =
        a.cov_map + SB + SB.transpose() + S * a.cov_rot * S.transpose();
    return C;
  }

  static const LidarChannelConfig& validated(const LidarChannelConfig& c) {
    c.validate();
    return c;
  }

  void associate(const State& x) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& t = x.template get<nav::p_G_I>();
    const std::vector<Eigen::Vector3d>& p_I = pre_.update_points_I();
    const std::vector<Eigen::Matrix3d>& cov_I = pre_.update_covariances_I();
    assoc_.clear();
    PointPlaneAssociation out;
    for (std::size_t i = 0; i < p_I.size(); ++i) {
      if (!associate_point_to_plane(*map_, p_I[i], cov_I[i], R, t, P_gate_, options_, out)) {
        continue;
      }
      assoc_.push_back(
          Association{p_I[i], out.normal_G, out.center_G,
                      p_I[i].cross(R.transpose() * out.normal_G), out.match.plane_covariance,
                      out.match.plane_pose_covariance, out.match.plane_pose_rotation_covariance,
                      out.match.plane_pose_rotation_position_covariance, 1.0 / out.sigma_m});
    }
  }

  LidarChannelConfig config_;
  Pose T_I_L_;
  LidarPreprocessor pre_;
  LidarPointCounts counts_;
  const VoxelMap* map_ = nullptr;
  Matrix6 P_gate_ = Matrix6::Zero();   // the prior pose covariance of the frame
  Mat3d R_prior_ = Mat3d::Identity();  // the prior pose
  Vec3d t_prior_ = Vec3d::Zero();
  InheritedMapError<6> inherited_;       // position [+ heading] part of P_m (map_error_correlated)
  Matrix6 P_tilt_ = Matrix6::Zero();     // rotation part of P_m not inherited
  Matrix6 map_cov_G_ = Matrix6::Zero();  // P_m over (δφ in G, δp)
  bool map_relative_ = false;
  PointPlaneAssociationOptions options_;
  std::vector<Association> assoc_;
  PlaneFitError plane_fit_;  // the matched planes' fitting errors (map_error_plane_fit)
  Matrix6 prior_info_ = Matrix6::Zero();
  Matrix6 map_pose_cov_ = Matrix6::Zero();  // P_m: the matched map's pose error (δθ, δp)
  DegeneracyProjection projection_;
  double weight_ = 1.0;
  bool held_ = false;                // a translation direction is held dropped
  Vec3d held_dir_ = Vec3d::UnitX();  // that direction (G)
  int above_ = 0;                    // frames its information exceeded the release level
  double noise_scale_ = 1.0;
  int final_matched_ = 0;
  bool suppressed_ = true;
};

}  // namespace fire_livwo
