#pragma once
/// @file The camera channel of the odometry (paper §V-A-1, §V-A-3, eq. (11); FAST-LIVO2's sparse
/// direct update): the frame's image nearest its end, the grey pyramid, the visual map points in
/// view (vision/visual_map.hpp), the photometric factor of eq. (11) coarse to fine, and the
/// visual degeneracy reading O_V / D_V (eqs. (15), (17)) of every image.
///
/// Sequential, after the geometric update (FAST-LIVO2's order; odometry.hpp's appearance stage,
/// last): the map points are selected and their reference patches warped (A_i^r) at the LiDAR
/// posterior, not at the IMU prediction, which is what keeps the patches within the basin of the
/// direct alignment. Jointly (eq. (4) as written) the selection would happen at the prediction and
/// the LiDAR's map-relative information (lidar_channel.hpp) would see a prior already sharpened by
/// the camera.
///
/// Coarse to fine: begin_update() receives the stage's prior (x̂, P) and runs Gauss–Newton on the
/// MAP problem ‖x ⊟ x̂‖²_P + Σ‖r_l(x)‖² over the pose (and τ) on levels L−1 … 0 in turn, each
/// started from the previous level's solution (FAST-LIVO2 iterates its levels the same way, one
/// prior). The filter's update then uses level 0 only: its first linearisation is taken at that
/// solution x* and carried to the iterate, r(x) ≈ r(x*) + J(x*)·(x ⊟ x*), the later ones at the
/// iterate itself, so the filter starts inside the fine level's basin and its covariance is the
/// fine level's information (the coarse levels only move the start, they add no information).
///
/// The image is taken at its own stamp: with the IMU track of the frame, the camera sits on the
/// frame-end body at T_Ie_C = T_track(t_e)⁻¹ T_track(t_img) T_I_C (the relative motion over
/// < 0.1 s, not estimated).
///
/// τ (nav::inv_exposure) is an augmented component when the state has it: prior σ and random
/// walk from the config, and — when the image records its exposure — a pseudo-measurement
/// τ = e_first / e_image with σ relative to it (the recorded exposure as a prior, the rest
/// estimated). Without it in the state the recorded ratio is used as a fixed τ.
///
/// Bad input never moves the state: no image, an image of the wrong size or encoding, a black or
/// saturated frame, fewer than min_patches usable patches, or a correction the prior rejects
/// (χ² gate) give "no visual update" with the reason in ChannelReport::reason.

#include <fire_livwo/core/component_sigmas.hpp>
#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/fusion/camera_channel_config.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/map_error_model.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>
#include <fire_livwo/map/detail/voxel_table.hpp>
#include <fire_livwo/map/voxel_key.hpp>
#include <fire_livwo/sensors/calibration.hpp>
#include <fire_livwo/vision/colour_map.hpp>
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch_information.hpp>
#include <fire_livwo/vision/patch_warp.hpp>
#include <fire_livwo/vision/photometric_factor.hpp>
#include <fire_livwo/vision/visual_map.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace fire_livwo {

/// The camera and the sensors whose points feed the visual map.
struct CameraRig {
  CameraIntrinsics intrinsics;  ///< the camera (plumb-bob)
  Pose T_I_C;                   ///< camera → IMU
  Pose T_I_L;                   ///< LiDAR → IMU (candidates P^map_L, depth map, voxel look-up)
  /// Radar → IMU when a radar channel exists: radar points on planes are candidates too
  /// (P^map_R) and occluders in the depth map.
  std::optional<Pose> T_I_R;
};

/// What the camera channel saw over a run.
struct CameraChannelStats {
  std::size_t images = 0;        ///< frames with an image
  std::size_t bad_images = 0;    ///< ... refused (size, encoding, black, saturated)
  std::size_t few_patches = 0;   ///< ... with fewer than min_patches usable patches
  std::size_t gated = 0;         ///< ... whose correction the χ² gate rejected
  std::size_t updates = 0;       ///< ... that entered the update
  std::size_t patches_used = 0;  ///< level-0 patches over those updates
  std::size_t degenerate = 0;    ///< images with D_V = 1
  std::string first_bad_reason;  ///< the first refused image's reason
};

/// The camera channel over states holding (R_G_I, p_G_I) and, optionally, nav::inv_exposure.
template <class State>
class CameraChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kCamera;
  static constexpr UpdateStage kStage = UpdateStage::kAppearance;
  /// τ is estimated (an augmented component of the state).
  static constexpr bool kEstimateExposure = State::template has<nav::inv_exposure>();
  using Factor =
      std::conditional_t<kEstimateExposure, PhotometricFactor, PhotometricFixedExposureFactor>;
  using Components = typename Factor::Components;
  static constexpr int K = Components::kDof;
  using VecK = Eigen::Matrix<double, K, 1>;
  using MatK = Eigen::Matrix<double, K, K>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Covariance = Eigen::Matrix<double, State::kDof, State::kDof>;

  /// @throws std::invalid_argument naming the key for a bad configuration or rig.
  CameraChannel(const CameraChannelConfig& config, const CameraRig& rig)
      : config_(validated(config)),
        rig_(checked(rig)),
        camera_(rig.intrinsics),
        vmap_(config.map, camera_) {
    view_bound();
  }

  /// "camera".
  const char* name() const { return "camera"; }
  const CameraChannelConfig& config() const { return config_; }
  const CameraChannelStats& stats() const { return stats_; }
  const VisualMapStats& map_stats() const { return vmap_.stats(); }
  const PinholeCamera& camera() const { return camera_; }
  /// The last image's visual degeneracy reading.
  const VisualDegeneracyResult& last_reading() const { return reading_; }
  /// Level-0 patches in the last update (0 without one).
  int last_patches() const { return used_ ? static_cast<int>(final_used_) : 0; }
  /// The pre-aligned state x* of the last update (valid when it contributed).
  const State& pre_aligned() const { return x_star_; }

  /// τ₀ = 1 with its prior σ (Odometry calls it once at initialisation).
  void initialise(State& x, ComponentSigmas<State>& sigma0) const {
    if constexpr (kEstimateExposure) {
      x.template get<nav::inv_exposure>()(0) = 1.0;
      sigma0.template set<nav::inv_exposure>(config_.inv_exposure_prior_sigma);
    } else {
      (void)x, (void)sigma0;
    }
  }
  /// τ's random walk (AugmentedProcessModel).
  void process_noise(ComponentSigmas<State>& rw) const {
    if constexpr (kEstimateExposure) {
      rw.template set<nav::inv_exposure>(config_.inv_exposure_random_walk);
    } else {
      (void)rw;
    }
  }

  /// Picks the image, reads O_V, builds the pyramid and moves the scan into the frame-end body.
  /// False when the frame holds no usable image (the reason is in the report).
  bool prepare(const ChannelContext<State>& ctx, ChannelReport& report) {
    ScopedStageTimer timer(report.prepare_ms);
    report.kind = kKind;
    report.weight = weight_;
    have_image_ = active_ = used_ = false;
    noise_scale_ = 1.0;
    selected_.clear();
    final_used_ = 0;
    reason_.clear();
    map_ = ctx.map;
    image_ = nullptr;
    const Image* img = pick(*ctx.frame);
    if (img == nullptr) return refuse(report, "no image in the frame", false);
    ++stats_.images;
    ++frame_id_;
    reading_ = evaluate_visual_degeneracy(*img, config_.detector);
    report.observability =
        reading_.valid ? reading_.observability : std::numeric_limits<double>::quiet_NaN();
    report.degenerate = reading_.degenerate;
    stats_.degenerate += reading_.degenerate ? 1 : 0;
    std::string why;
    if (!rebuild_image_pyramid(*img, {config_.levels, camera_.width(), camera_.height()}, pyramid_,
                               &why)) {
      return refuse(report, "bad image: " + why, true);
    }
    if (const char* clip = clipped_frame(); clip != nullptr) return refuse(report, clip, true);
    t_image_ = img->t + config_.time_offset_s;
    tau_rec_ = std::numeric_limits<double>::quiet_NaN();
    if (config_.use_recorded_exposure && std::isfinite(img->exposure_s) && img->exposure_s > 0.0) {
      if (!(first_exposure_s_ > 0.0)) first_exposure_s_ = img->exposure_s;
      tau_rec_ = first_exposure_s_ / img->exposure_s;
    }
    const Pose T_e = ctx.track->empty() ? Pose{} : ctx.track->pose_at(ctx.frame->t_end);
    const Pose T_img = ctx.track->empty() ? Pose{} : ctx.track->pose_at(t_image_);
    T_Ie_C_ = to_iso(T_e.inverse() * T_img * rig_.T_I_C);
    body_points(*ctx.frame, *ctx.track, T_e);
    view_scan();
    image_ = img;  // the frame outlives this process() call's insert()
    have_image_ = true;
    report.has_data = true;
    return true;
  }

  /// Weight from the mode policy (0 switches the update off); σ grows as 1/√w.
  void set_weight(double w) { weight_ = w; }
  double weight() const { return weight_; }

  /// At the geometric posterior (x̂, P): selection, warps and reference patches, the coarse-to-fine
  /// pre-alignment x* and its gate (see the file comment).
  void begin_update(const State& x, const Covariance& P) {
    if (!have_image_ || !(weight_ > 0.0) || map_ == nullptr) return;
    x_hat_ = x;
    const Eigen::Isometry3d T_G_C = camera_pose(x);
    select_and_warp(x, T_G_C);
    if (static_cast<int>(factors_[0].size()) < config_.min_patches) {
      ++stats_.few_patches;
      reason_ = "no valid patches: " + std::to_string(factors_[0].size()) + " of " +
                std::to_string(selected_.size()) + " selected (min " +
                std::to_string(config_.min_patches) + ")";
      return;
    }
    MatK P_m;
    marginal(P, P_m);
    const Eigen::LDLT<MatK> ldlt(P_m);
    if (ldlt.info() != Eigen::Success) {
      reason_ = "prior covariance not positive definite";
      return;
    }
    P_inv_ = ldlt.solve(MatK::Identity());
    rows_projector_.setIdentity();
    if (!config_.inform_tilt) {  // CameraChannelConfig::inform_tilt: only the world yaw
      const Vec3d u = x.template get<nav::R_G_I>().transpose() * Vec3d::UnitZ();
      rows_projector_.template topLeftCorner<3, 3>() = u * u.transpose();
    }
    P_map_.setZero();
    inherited_ready_ = false;
    if (config_.map_error && config_.map_error_inherited) {
      prepare_inherited_map_error(x, P_m);
    } else if (config_.map_error) {
      P_map_.template topLeftCorner<6, 6>() = P_m.template topLeftCorner<6, 6>();
    }
    x_star_ = x;
    for (int l = config_.levels - 1; l >= 0; --l) {
      for (int it = 0; it < config_.coarse_iterations; ++it) {
        if (!gauss_newton_step(l)) break;
      }
    }
    screen_outliers(x_star_);
    if (static_cast<int>(alive_count()) < config_.min_patches) {
      ++stats_.few_patches;
      reason_ = "no valid patches: " + std::to_string(alive_count()) +
                " left after the outlier test (min " + std::to_string(config_.min_patches) + ")";
      return;
    }
    // Noise from the residuals left at x*: patches are not white noise (blur, the affine warp,
    // lamps that move with the robot), so σ grows to their rms when it exceeds σ_grey (the LiDAR
    // channel's noise_scale likewise).
    noise_scale_ = std::max(1.0, mean_square_residual(x_star_));
    // Innovation gate on the pose: the visual-only correction δ_v against the prior and the
    // visual information H, χ² = δ_vᵀ (P + H⁻¹)⁻¹ δ_v = dᵀ P⁻¹ d + dᵀ P⁻¹ H⁻¹ P⁻¹ d with d = x* ⊟ x̂
    // the fused step. τ is left out: it follows the recorded exposure (a row of its own, not in
    // P), so an auto-exposure step moves it by many of its random-walk σ legitimately.
    const Eigen::Matrix<double, 6, 1> d = local_minus(x_star_, x_hat_).template head<6>();
    const Matrix6 H = information_at(x_star_, noise_scale_).template topLeftCorner<6, 6>();
    const Eigen::Matrix<double, 6, 1> Pd = P_m.template topLeftCorner<6, 6>().ldlt().solve(d);
    const Eigen::Matrix<double, 6, 1> HPd =
        (H + Matrix6::Identity() * 1e-9 * H.trace()).ldlt().solve(Pd);
    chi2_ = d.dot(Pd) + Pd.dot(HPd);
    if (!std::isfinite(chi2_) || chi2_ > config_.gate_chi2) {
      ++stats_.gated;
      reason_ = "visual correction rejected by the gate (chi2 " + std::to_string(chi2_) + ")";
      return;
    }
    active_ = true;
  }

  /// Level-0 rows (the first linearisation at x*, carried to x) and τ's exposure prior.
  void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc) {
    if (!active_ || !(weight_ > 0.0)) return;
    MatK H = MatK::Zero();
    VecK g = VecK::Zero();
    double cost = 0.0;
    int n = 0;
    const VecK shift = iteration == 0 ? local_minus(x, x_star_) : VecK::Zero();
    PatchGram<K> pg;
    for (std::size_t i = 0; i < factors_[0].size(); ++i) {
      if (!alive_[i]) continue;
      if (!factors_[0][i].linearize_gram(iteration == 0 ? x_star_ : x, pg)) continue;
      add_patch(pg, noise_scale_, H, g, cost, iteration == 0 ? &shift : nullptr);
      ++n;
    }
    if (n == 0) return;
    H *= weight_, g *= weight_, cost *= weight_;
    H = (rows_projector_ * H * rows_projector_).eval();
    g = (rows_projector_ * g).eval();
    if (inherited_ready_) {
      marginalise_independent_map_error<K>(P_view_rotation_, H, g);
      inherited_.apply(local_minus(x, x_hat_), H, g);
    } else {
      with_map_error(H, g);
    }
    add_exposure_prior(x, H, g, cost);
    acc.template add_information<Components>(H, g, cost, n, n * kPatchArea);
    used_ = true;
  }

  /// After the update: the final outlier count and the report.
  void finish(const State& x, ChannelReport& report) {
    report.offered = static_cast<int>(selected_.size());
    report.matched_first = static_cast<int>(factors_[0].size());
    report.chi2 = active_ ? chi2_ : std::numeric_limits<double>::quiet_NaN();
    report.noise_scale = noise_scale_;
    if (used_) {
      screen_outliers(x);
      final_used_ = alive_count();
      ++stats_.updates;
      stats_.patches_used += final_used_;
    } else if (reason_.empty() && have_image_) {
      reason_ = weight_ > 0.0 ? "no visual update" : "camera weight 0";
    }
    report.matched = used_ ? static_cast<int>(final_used_) : 0;
    report.suppressed = have_image_ && !used_;
    report.reason = reason_;
  }

  bool contributed() const { return used_; }
  /// The update moved the state but its information must not shrink the covariance
  /// (CameraChannelConfig::update_covariance false): the odometry keeps the stage's prior P.
  bool keeps_covariance() const { return !config_.update_covariance; }
  /// Never: an inconsistent correction is gated in begin_update(), not the whole frame.
  bool inconsistent() const { return false; }
  /// No geometric information (the detector O_G never reads it).
  const Matrix6& prior_information() const { return zero_; }

  /// After a usable update (and at the map's first frame): observations of the points used and
  /// new points in the empty cells, at the posterior. Returns 0 (no geometric points).
  std::size_t insert(VoxelMap& map, const State& x, const Matrix6& P_pose) {
    if (!have_image_) return 0;
    const Eigen::Isometry3d T_G_C = camera_pose(x);
    const Matrix6 C_view = view_covariance(x, T_G_C, P_pose);
    const double tau = current_tau(x);
    const Eigen::Isometry3d T_C_G = T_G_C.inverse();
    std::vector<bool> occupied(static_cast<std::size_t>(vmap_.cells()), false);
    for (std::size_t i = 0; i < selected_.size(); ++i) {
      occupied[static_cast<std::size_t>(selected_[i].cell)] = true;
      VisualPoint* p = VisualMap::find(map, selected_[i].ref);
      if (p == nullptr) continue;
      const int f = factor_of_[i];
      if (!used_ || f < 0) continue;
      if (!alive_[static_cast<std::size_t>(f)]) {
        ++p->times_rejected;
        continue;
      }
      const Vec3d p_C = T_C_G * p->p_G;
      if (!PinholeCamera::is_in_front(p_C)) continue;
      const Vec2d uv = camera_.project(p_C, nullptr);
      if (!camera_.in_image(uv, kPatchHalfExtent, 0)) continue;
      p->last_used = frame_id_;
      ++p->times_used;
      vmap_.observe(*p, pyramid_, config_.levels, uv, T_G_C, tau, frame_id_, C_view);
    }
    // Candidates at the posterior: P^map_L (and P^map_R) on planes, those inside the image (the
    // others cannot become patches). The depth image is prepare()'s: the camera's pose in the
    // frame-end body does not depend on the state.
    const Eigen::Isometry3d T_G_Ie = body_pose(x);
    candidates_.clear();
    for (const std::uint32_t i : in_view_) {
      candidates_.push_back(VisualCandidate{T_G_Ie * scan_Ie_[i], scan_source_[i]});
    }
    vmap_.add_points(map, candidates_, occupied, pyramid_, config_.levels, T_G_C, tau, frame_id_,
                     &depth_, config_.screen, C_view);
    colour(T_G_Ie, T_G_C);
    return 0;
  }

  /// The coloured point-cloud map so far (empty when camera.colour_map.enabled is false).
  const ColourMap& colour_map() const { return colour_map_; }

 private:
  static const CameraChannelConfig& validated(const CameraChannelConfig& c) {
    c.validate();
    return c;
  }
  static const CameraRig& checked(const CameraRig& r) {
    const auto finite = [](const Pose& p) { return p.R.allFinite() && p.p.allFinite(); };
    detail::require(finite(r.T_I_C) && finite(r.T_I_L) && (!r.T_I_R || finite(*r.T_I_R)),
                    "CameraRig", "T_I_C/T_I_L/T_I_R", "non-finite", "must be finite");
    return r;
  }
  static Eigen::Isometry3d to_iso(const Pose& p) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = p.R;
    T.translation() = p.p;
    return T;
  }
  static Eigen::Isometry3d body_pose(const State& x) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = x.template get<nav::R_G_I>();
    T.translation() = x.template get<nav::p_G_I>();
    return T;
  }
  Eigen::Isometry3d camera_pose(const State& x) const { return body_pose(x) * T_Ie_C_; }

  bool refuse(ChannelReport& report, std::string why, bool bad) {
    if (bad) {
      ++stats_.bad_images;
      if (stats_.first_bad_reason.empty()) stats_.first_bad_reason = why;
    }
    reason_ = std::move(why);
    report.reason = reason_;
    report.has_data = false;
    return false;
  }

  // The image whose stamp is nearest the frame end.
  const Image* pick(const Frame& f) const {
    const Image* best = nullptr;
    double best_dt = std::numeric_limits<double>::infinity();
    for (const Image& im : f.images) {
      const double dt = std::abs(im.t + config_.time_offset_s - f.t_end);
      if (std::isfinite(dt) && dt < best_dt) best = &im, best_dt = dt;
    }
    return best;
  }

  // A frame almost all black or all white (level 1, every pixel): nothing to align.
  const char* clipped_frame() const {
    const GreyImageView v = pyramid_.level(std::min(1, pyramid_.num_levels() - 1));
    double white = 0.0, black = 0.0;
    for (int r = 0; r < v.height; ++r) {
      for (int c = 0; c < v.width; ++c) {
        const float p = v.at(r, c);
        white += p >= config_.screen.saturation_level ? 1.0 : 0.0;
        black += p <= config_.screen.black_level ? 1.0 : 0.0;
      }
    }
    const double n = static_cast<double>(v.width) * v.height;
    if (white > 0.9 * n) return "saturated frame";
    if (black > 0.9 * n) return "black frame";
    return nullptr;
  }

  // Scan (every scan_stride-th point) and radar points in the frame-end body I(t_e).
  void body_points(const Frame& f, const PoseTrack& track, const Pose& T_e) {
    scan_Ie_.clear();
    scan_source_.clear();
    const Pose T_e_inv = T_e.inverse();
    // Points of one firing (or one radar scan) share their stamp: one pose per stamp.
    double t_last = std::numeric_limits<double>::quiet_NaN();
    Pose T_last;
    const auto add = [&](const Vec3d& p_S, const Pose& T_I_S, double t, PointSource src) {
      if (!p_S.allFinite() || p_S.norm() < 0.3) return;
      if (!(t == t_last)) {
        T_last = track.empty() ? Pose{} : T_e_inv * track.pose_at(t);
        t_last = t;
      }
      scan_Ie_.push_back(T_last * (T_I_S * p_S));
      scan_source_.push_back(src);
    };
    const std::size_t stride = static_cast<std::size_t>(config_.map.scan_stride);
    for (std::size_t i = 0; i < f.scan.points.size(); i += stride) {
      const LidarPoint& p = f.scan.points[i];
      add(p.p_L.cast<double>(), rig_.T_I_L, f.scan.t + p.time_offset, PointSource::kLidar);
    }
    if (rig_.T_I_R) {
      for (const RadarScan& s : f.radar) {
        for (const RadarPoint& p : s.points) {
          add(p.p_R.cast<double>(), *rig_.T_I_R, s.t, PointSource::kRadar);
        }
      }
    }
  }

  // Every image_stride-th accepted image colours the LiDAR points of the scan at the posterior,
  // with the occlusion test against the scan's depth image (all of them are offered: the colour
  // map counts what it could not see).
  void colour(const Eigen::Isometry3d& T_G_Ie, const Eigen::Isometry3d& T_G_C) {
    const ColourMapConfig& c = config_.colour_map;
    if (!c.enabled || image_ == nullptr || colour_images_++ % c.image_stride != 0) return;
    colour_points_.clear();
    for (std::size_t i = 0; i < scan_Ie_.size(); ++i) {
      if (scan_source_[i] == PointSource::kLidar) colour_points_.push_back(T_G_Ie * scan_Ie_[i]);
    }
    colour_map_.add(colour_points_, *image_, camera_, T_G_C, &depth_, config_.screen);
  }

  // Normalised-coordinate bound of the image's rays: the border pixels unprojected, 10 % wider.
  // A point beyond it is not projected at all (a distortion polynomial that folds back would put
  // far off-axis points into the image).
  void view_bound() {
    double bx = 0.0, by = 0.0;
    const int w = camera_.width(), h = camera_.height();
    const auto border = [&](double u, double v) {
      const Vec2d xy = camera_.unproject_normalised(Vec2d(u, v));
      if (xy.allFinite()) bx = std::max(bx, std::abs(xy.x())), by = std::max(by, std::abs(xy.y()));
    };
    for (int u = 0; u < w; ++u) border(u, 0.0), border(u, h - 1.0);
    for (int v = 0; v < h; ++v) border(0.0, v), border(w - 1.0, v);
    view_x_ = 1.1 * bx + 0.01;
    view_y_ = 1.1 * by + 0.01;
    view_nx_ = std::sqrt(1.0 + view_x_ * view_x_);
    view_ny_ = std::sqrt(1.0 + view_y_ * view_y_);
  }

  // The scan in C, the points that project into the image (in_view_) and their sparse depth
  // image, once a frame: T_Ie_C_ is fixed for the frame, so selection and insertion see the same.
  void view_scan() {
    const Eigen::Isometry3d T_C_Ie = T_Ie_C_.inverse();
    points_C_.resize(scan_Ie_.size());
    in_view_.clear();
    view_C_.clear();
    for (std::size_t i = 0; i < scan_Ie_.size(); ++i) {
      const Vec3d p = T_C_Ie * scan_Ie_[i];
      points_C_[i] = p;
      if (!PinholeCamera::is_in_front(p) || std::abs(p.x()) > view_x_ * p.z() ||
          std::abs(p.y()) > view_y_ * p.z() ||
          !camera_.in_image(camera_.project(p, nullptr), 0.0)) {
        continue;
      }
      in_view_.push_back(static_cast<std::uint32_t>(i));
      view_C_.push_back(p);
    }
    render_sparse_depth(view_C_, camera_, depth_);
  }

  // True when a map voxel holding scan point p_C (its `diagonal` in m) may reach into the view:
  // p_C lies within the diagonal of the bound's frustum. Voxels that fail hold no visual point the
  // selection could see.
  // (The side planes |x| = view_x_·z have the normals (±1, 0, −view_x_)/view_nx_.)
  bool near_view(const Vec3d& p_C, double diagonal) const {
    return p_C.z() > -diagonal && std::abs(p_C.x()) - view_x_ * p_C.z() <= diagonal * view_nx_ &&
           std::abs(p_C.y()) - view_y_ * p_C.z() <= diagonal * view_ny_;
  }

  // Selection at x̂, then per selected point and level the warped reference patch and factor.
  void select_and_warp(const State& x, const Eigen::Isometry3d& T_G_C) {
    const Eigen::Isometry3d T_G_Ie = body_pose(x);
    keys_.clear();
    const double vs = map_->config().voxel_size_m;
    // The voxels of the scan points near the view (the others cannot hold a visible point): the
    // ~10⁴ points fall in a few hundred voxels, a hash set keeps one key each, only those are
    // sorted.
    key_set_.clear();
    const double diagonal = std::sqrt(3.0) * vs;
    for (std::size_t i = 0; i < scan_Ie_.size(); ++i) {
      if (!near_view(points_C_[i], diagonal)) continue;  // its voxel lies outside the view
      const VoxelKey k = voxel_key_of(T_G_Ie * scan_Ie_[i], vs);
      if (key_set_.try_emplace(k, 1).second) keys_.push_back(k);
    }
    for (const VisualPointRef& r : last_refs_) {
      if (key_set_.try_emplace(r.key, 1).second) keys_.push_back(r.key);
    }
    std::sort(keys_.begin(), keys_.end(), [](const VoxelKey& a, const VoxelKey& b) {
      return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
    });
    selected_ = vmap_.select(*map_, keys_, T_G_C, config_.levels, &depth_, config_.screen);
    if (static_cast<int>(selected_.size()) > config_.max_patches) {
      std::sort(selected_.begin(), selected_.end(),
                [](const auto& a, const auto& b) { return a.depth_m < b.depth_m; });
      selected_.resize(static_cast<std::size_t>(config_.max_patches));
    }
    last_refs_.clear();
    for (std::vector<Factor>& f : factors_) f.clear();
    factor_of_.assign(selected_.size(), -1);
    const double tau_fixed = std::isfinite(tau_rec_) ? tau_rec_ : 1.0;
    view_cov_G_.setZero();
    views_ = 0;
    for (std::size_t i = 0; i < selected_.size(); ++i) {
      const VisualPoint& p = *selected_[i].point;
      last_refs_.push_back(selected_[i].ref);
      const VisualObservation& ref = VisualMap::closest_view(p, T_G_C.translation());
      Eigen::Isometry3d T_G_Cr = Eigen::Isometry3d::Identity();
      T_G_Cr.linear() = ref.R_G_C;
      T_G_Cr.translation() = ref.p_G_C;
      const PatchWarp w = plane_affine_warp(camera_, T_G_Cr, T_G_C, p.p_G, p.n_G);
      if (w.status != PatchRejection::kNone) continue;
      for (int l = config_.levels - 1; l >= 0; --l) {
        PhotometricPatch m;
        m.p_G = p.p_G;
        m.level = l;
        m.ref_inv_exposure = ref.inv_exposure;
        m.inv_exposure = tau_fixed;
        m.sigma = config_.sigma_grey;
        if (observation_patch(ref, w.uv_ref, w.A_ref_cur, l, &m.reference) !=
            PatchRejection::kNone) {
          continue;
        }
        Factor f(pyramid_.level(l), camera_, T_Ie_C_, m);
        if (f.check(x, config_.screen) != PatchRejection::kNone) continue;
        if (l == 0) factor_of_[i] = static_cast<int>(factors_[0].size());
        factors_[static_cast<std::size_t>(l)].push_back(std::move(f));
      }
      if (factor_of_[i] >= 0) {
        view_cov_G_ += view_error_at_body(ref, T_G_Ie.translation());
        ++views_;
      }
    }
    alive_.assign(factors_[0].size(), true);
  }

  // The pose covariance of the view a patch was warped from, (δφ, δc) at its camera centre c
  // (VisualObservation::pose_covariance), as the rigid error it puts on the map seen from the
  // body at t: a map point x moves by δφ × (x − c) + δc = δφ × (x − t) + δt with
  // δt = δc − [t − c]× δφ. Returns Cov(δφ, δt) (G).
  static Matrix6 view_error_at_body(const VisualObservation& view, const Vec3d& t) {
    Matrix6 T = Matrix6::Identity();
    T.template bottomLeftCorner<3, 3>() = -so3::hat(Vec3d(t - view.p_G_C));
    return T * view.pose_covariance * T.transpose();
  }

  // The camera pose's covariance as VisualObservation::pose_covariance wants it, from the
  // filter's body pose block P_pose over (δθ, δp): δφ = R δθ, δc = δp + δφ × (c − t).
  static Matrix6 view_covariance(const State& x, const Eigen::Isometry3d& T_G_C,
                                 const Matrix6& P_pose) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d lever = T_G_C.translation() - x.template get<nav::p_G_I>();
    Matrix6 T = Matrix6::Zero();
    T.template topLeftCorner<3, 3>() = R;
    T.template bottomLeftCorner<3, 3>() = -so3::hat(lever) * R;
    T.template bottomRightCorner<3, 3>().setIdentity();
    const Matrix6 C = T * P_pose * T.transpose();
    return 0.5 * (C + C.transpose());
  }

  // CameraChannelConfig::map_error_inherited: the views' mean error at the body, in the filter's
  // (δθ = Rᵀ δφ, δp); its position part inherited against the stage prior P_m (marginal over the
  // camera's components), its rotation part independent.
  void prepare_inherited_map_error(const State& x, const MatK& P_m) {
    if (views_ == 0) return;
    Matrix6 T = Matrix6::Identity();
    T.template topLeftCorner<3, 3>() = x.template get<nav::R_G_I>().transpose();
    Matrix6 C = T * (view_cov_G_ / static_cast<double>(views_)) * T.transpose();
    C = 0.5 * (C + C.transpose()).eval();
    P_view_rotation_.setZero();
    P_view_rotation_.template topLeftCorner<3, 3>() = C.template topLeftCorner<3, 3>();
    MatK P_inherited = MatK::Zero();
    P_inherited.template block<3, 3>(3, 3) = C.template bottomRightCorner<3, 3>();
    inherited_ready_ = inherited_.prepare(P_m, P_inherited);
  }

  // One Gauss–Newton step of the MAP problem on level l at x*, with the prior (x̂, P_m).
  bool gauss_newton_step(int l) {
    const std::vector<Factor>& fs = factors_[static_cast<std::size_t>(l)];
    if (fs.empty()) return false;
    const VecK d = local_minus(x_star_, x_hat_);
    MatK H = P_inv_;
    VecK g = P_inv_ * d;
    double cost = 0.0;
    MatK Hm = MatK::Zero();
    VecK gm = VecK::Zero();
    PatchGram<K> pg;
    double cost_m = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < fs.size(); ++i) {
      if (l == 0 && !alive_[i]) continue;
      if (!fs[i].linearize_gram(x_star_, pg)) continue;
      add_patch(pg, 1.0, Hm, gm, cost_m, nullptr);
      ++n;
    }
    if (n < config_.min_patches) return false;
    H += weight_ * (rows_projector_ * Hm * rows_projector_);
    g += weight_ * (rows_projector_ * gm);
    add_exposure_prior(x_star_, H, g, cost);
    const Eigen::LDLT<MatK> ldlt(H);
    const VecK step = -ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !step.allFinite()) return false;
    x_star_ = local_plus(x_star_, step);
    return step.template head<6>().cwiseAbs().maxCoeff() > 1e-6;
  }

  // The rows as a pose measurement against a map with pose error P_m (CameraChannelConfig::
  // map_error): information H → H (I + P_m H)⁻¹ = (H⁻¹ + P_m)⁻¹, gradient g → (I + H P_m)⁻¹ g
  // (both valid for a singular H; identity when P_m = 0).
  void with_map_error(MatK& H, VecK& g) const {
    if (!config_.map_error) return;
    const MatK I = MatK::Identity();
    const MatK A = (I + H * P_map_).partialPivLu().solve(I);  // (I + H P_m)⁻¹
    g = A * g;
    H = A * H;  // (I + H P_m)⁻¹ H = H (I + P_m H)⁻¹
    H = 0.5 * (H + H.transpose());
  }

  // τ = e_first / e_image as a pseudo-measurement (the recorded exposure as τ's prior).
  void add_exposure_prior(const State& x, MatK& H, VecK& g, double& cost) const {
    if constexpr (kEstimateExposure) {
      if (!std::isfinite(tau_rec_)) return;
      const double s = config_.recorded_exposure_sigma * tau_rec_;
      const double r = (x.template get<nav::inv_exposure>()(0) - tau_rec_) / s;
      H(K - 1, K - 1) += 1.0 / (s * s);
      g(K - 1) += r / s;
      cost += r * r;
    } else {
      (void)x, (void)H, (void)g, (void)cost;
    }
  }

  // Patches whose whitened residual stays above the outlier bound at x are dropped.
  void screen_outliers(const State& x) {
    FactorResidual<Factor> r;
    for (std::size_t i = 0; i < factors_[0].size(); ++i) {
      if (!alive_[i]) continue;
      if (!factors_[0][i].linearize(x, r, nullptr) ||
          screen_residual(r, config_.screen) != PatchRejection::kNone) {
        alive_[i] = false;
      }
    }
  }
  // Mean whitened r_k² over the level-0 patches alive at x.
  double mean_square_residual(const State& x) const {
    FactorResidual<Factor> r;
    double sum = 0.0;
    std::size_t rows = 0;
    for (std::size_t i = 0; i < factors_[0].size(); ++i) {
      if (!alive_[i] || !factors_[0][i].linearize(x, r, nullptr)) continue;
      sum += r.squaredNorm();
      rows += kPatchArea;
    }
    return rows > 0 ? sum / static_cast<double>(rows) : 1.0;
  }
  // The information of the level-0 patches alive at x (add_patch with the noise scale ns).
  MatK information_at(const State& x, double ns) const {
    PatchGram<K> pg;
    MatK H = MatK::Zero();
    VecK g = VecK::Zero();
    double cost = 0.0;
    for (std::size_t i = 0; i < factors_[0].size(); ++i) {
      if (!alive_[i] || !factors_[0][i].linearize_gram(x, pg)) continue;
      add_patch(pg, ns, H, g, cost, nullptr);
    }
    return H * weight_;
  }

  // One patch's rows with its nuisances (position, gain, offset) marginalised, from its Gram
  // matrix (patch_information.hpp; σ from the config); with `shift` the residual is first moved
  // to r + J·shift (the linearisation at x* carried to x).
  void add_patch(const PatchGram<K>& pg, double ns, MatK& H, VecK& g, double& cost,
                 const VecK* shift) const {
    const PatchNuisanceSigmas sigma{config_.patch_position_sigma_px,
                                    config_.patch_position_sigma_px, config_.patch_gain_sigma,
                                    config_.patch_offset_sigma_grey};
    add_patch_information(pg, sigma, ns, H, g, cost, shift);
  }
  std::size_t alive_count() const {
    return static_cast<std::size_t>(std::count(alive_.begin(), alive_.end(), true));
  }

  double current_tau(const State& x) const {
    if constexpr (kEstimateExposure) {
      return x.template get<nav::inv_exposure>()(0);
    } else {
      (void)x;
      return std::isfinite(tau_rec_) ? tau_rec_ : 1.0;
    }
  }

  // P's block over (δθ, δp[, δτ]) in Components order.
  static void marginal(const Covariance& P, MatK& P_m) {
    constexpr int r0 = State::template offset<nav::R_G_I>();
    constexpr int p0 = State::template offset<nav::p_G_I>();
    int idx[K];
    for (int i = 0; i < 3; ++i) idx[i] = r0 + i, idx[3 + i] = p0 + i;
    if constexpr (kEstimateExposure) idx[6] = State::template offset<nav::inv_exposure>();
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < K; ++j) P_m(i, j) = P(idx[i], idx[j]);
    }
  }
  // a ⊟ b over (δθ, δp[, δτ]) (right perturbation, docs/conventions.md).
  static VecK local_minus(const State& a, const State& b) {
    VecK d;
    const Mat3d dR = b.template get<nav::R_G_I>().transpose() * a.template get<nav::R_G_I>();
    d.template head<3>() = so3::Log(dR);
    d.template segment<3>(3) = a.template get<nav::p_G_I>() - b.template get<nav::p_G_I>();
    if constexpr (kEstimateExposure) {
      d(6) = a.template get<nav::inv_exposure>()(0) - b.template get<nav::inv_exposure>()(0);
    }
    return d;
  }
  static State local_plus(const State& a, const VecK& d) {
    Eigen::Matrix<double, State::kDof, 1> full = Eigen::Matrix<double, State::kDof, 1>::Zero();
    full.template segment<3>(State::template offset<nav::R_G_I>()) = d.template head<3>();
    full.template segment<3>(State::template offset<nav::p_G_I>()) = d.template segment<3>(3);
    if constexpr (kEstimateExposure) full(State::template offset<nav::inv_exposure>()) = d(6);
    return a.plus(full);
  }

  CameraChannelConfig config_;
  CameraRig rig_;
  PinholeCamera camera_;
  VisualMap vmap_;
  const VoxelMap* map_ = nullptr;
  double weight_ = 0.0;
  // This frame.
  ImagePyramid pyramid_;
  VisualDegeneracyResult reading_;
  double t_image_ = 0.0;
  double tau_rec_ = std::numeric_limits<double>::quiet_NaN();
  double first_exposure_s_ = 0.0;
  Eigen::Isometry3d T_Ie_C_ = Eigen::Isometry3d::Identity();
  std::vector<Vec3d> scan_Ie_;            // scan (and radar) points in I(t_e)
  std::vector<Vec3d> points_C_, view_C_;  // ... in C, and those in view
  std::vector<std::uint32_t> in_view_;    // indices of the points that project into the image
  double view_x_ = 1.0, view_y_ = 1.0;    // normalised-coordinate bound of the image's rays
  double view_nx_ = 1.0, view_ny_ = 1.0;  // √(1 + view_x_²), √(1 + view_y_²)
  std::vector<PointSource> scan_source_;
  std::vector<VisualCandidate> candidates_;
  std::vector<VoxelKey> keys_;
  const Image* image_ = nullptr;  // this frame's image (set in prepare, read in insert)
  ColourMap colour_map_{config_.colour_map};
  std::vector<Vec3d> colour_points_;
  std::size_t colour_images_ = 0;
  detail::VoxelTable<std::uint8_t> key_set_;  // keys_ seen (open addressing)
  GreyImage depth_;
  std::vector<VisibleVisualPoint> selected_;
  std::vector<VisualPointRef> last_refs_;
  std::vector<Factor> factors_[kVisualMaxLevels];
  std::vector<int> factor_of_;  // level-0 factor of each selected point (−1: none)
  std::vector<bool> alive_;     // level-0 factor not an outlier
  State x_hat_, x_star_;
  MatK P_map_ = MatK::Zero();  // the visual map's pose error P_m over (δθ, δp), τ none
  Matrix6 view_cov_G_ = Matrix6::Zero();    // Σ of the used views' errors at the body (G)
  std::size_t views_ = 0;                   // ... how many
  MatK P_view_rotation_ = MatK::Zero();     // their mean's rotation part (independent)
  InheritedMapError<K> inherited_;          // their mean's position part (inherited)
  bool inherited_ready_ = false;            // this image's rows go through inherited_
  MatK rows_projector_ = MatK::Identity();  // the rows' subspace (CameraChannelConfig::inform_tilt)
  MatK P_inv_ = MatK::Identity();
  double chi2_ = 0.0;
  double noise_scale_ = 1.0;  // σ² inflation from the residuals at x* (≥ 1)
  bool have_image_ = false, active_ = false, used_ = false;
  std::size_t final_used_ = 0;
  std::uint64_t frame_id_ = 0;
  std::string reason_;
  CameraChannelStats stats_;
  Matrix6 zero_ = Matrix6::Zero();
};

}  // namespace fire_livwo
