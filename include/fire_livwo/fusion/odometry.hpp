#pragma once
/// @file The odometry over measurement channels (DESIGN.md): one iterated ESKF over a manifold
/// state and a std::tuple of channels (LiDAR now; radar, Doppler, wheel, camera arrive as new
/// channel types, never as edits of this file). process() follows the paper:
///   IMU in → forward propagation (eq. 1) → channels prepare at the predicted state (undistort,
///   associate) → detectors (O_G from the geometric channels' information only, eqs. 21–23) →
///   ModePolicy (channel weights, hysteresis) → one update (eq. 4) → health (tracking /
///   degraded / lost) → map insertion, only after a converged, consistent update.
/// See channel.hpp for the channel contract and tracking_monitor.hpp for the health rules.
///
/// Bad input never corrupts the state: a channel without data contributes nothing and says so,
/// a scan ending before the filter time or not covered by the IMU is refused untouched, IMU
/// samples that go backwards are refused by the propagator and counted, IMU gaps are reported.

#include <fire_livwo/core/augmented_process_model.hpp>
#include <fire_livwo/core/component_sigmas.hpp>
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/detect/geometric_degeneracy.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/lio_config.hpp>
#include <fire_livwo/fusion/lio_frame.hpp>
#include <fire_livwo/fusion/lio_result.hpp>
#include <fire_livwo/fusion/mode_policy.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>
#include <fire_livwo/fusion/tracking_monitor.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace fire_livwo {

/// The odometry; see the file comment. Not thread-safe.
template <class State, class... Channels>
class Odometry {
 public:
  using Filter = IteratedEskf<State>;
  using Result = OdometryFrameResult<State>;
  using Covariance = typename Filter::Covariance;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  /// @param config    validated here (throws std::invalid_argument naming the key and value)
  /// @param channels  the measurement channels, moved in
  explicit Odometry(const LioConfig& config, Channels... channels)
      : config_(validated(config)),
        initializer_(config.initializer),
        propagator_(ImuProcessModel(config.imu_noise), config.imu_max_gap_s),
        map_(config.map),
        detector_(config.detector),
        policy_(config.policy),
        monitor_(config.tracking),
        channels_(std::move(channels)...),
        model_(ImuProcessModel(config.imu_noise), random_walk_of(channels_)) {}

  /// Sets the start pose T_G_I used at initialisation (the paper's known start pose): position
  /// and yaw are taken from it, roll and pitch from gravity (or the whole attitude, see
  /// LioConfig::use_initial_tilt). Throws std::invalid_argument when the pose is not finite.
  void set_initial_pose(const Pose& T_G_I) {
    if (!T_G_I.R.allFinite() || !T_G_I.p.allFinite()) {
      throw std::invalid_argument("Odometry::set_initial_pose: the pose is not finite");
    }
    initial_pose_ = T_G_I;
  }

  /// Processes one frame (paper order, see the file comment).
  Result process(const LioFrame& frame) {
    Result result;
    {
      ScopedStageTimer total(result.timing.total_ms);
      prepared_ = false;
      process_into(frame, result);
    }
    if (prepared_) collect_counts(result);  // final matches and map insertions
    return result;
  }

  /// True once the IMU initialisation is done.
  bool initialised() const { return filter_ != nullptr; }
  /// The filter (valid when initialised()).
  const Filter& filter() const { return *filter_; }
  /// Filter time [s] (valid when initialised()).
  double time() const { return propagator_.time(); }
  /// The map.
  const VoxelMap& map() const { return map_; }
  /// The configuration in use.
  const LioConfig& config() const { return config_; }
  /// The IMU initialisation (valid when initialised()).
  const ImuInitialization& initialization() const { return initializer_.result(); }
  /// Frames processed.
  std::size_t frames() const { return frames_; }
  /// Tracking health.
  const TrackingMonitor& health() const { return monitor_; }
  /// The channel of type C.
  template <class C>
  const C& channel() const {
    return std::get<C>(channels_);
  }

 protected:
  /// The channel of type C (mutable, for derived facades).
  template <class C>
  C& channel_mut() {
    return std::get<C>(channels_);
  }

 private:
  static const LioConfig& validated(const LioConfig& c) {
    c.validate();
    return c;
  }
  template <class F>
  void for_each_channel(F&& f) {
    std::apply([&f](auto&... c) { (f(c), ...); }, channels_);
  }

  void process_into(const LioFrame& frame, Result& result) {
    ++frames_;
    feed_imu(frame, result);  // IMU in (static initialisation first)
    if (!accept_frame(frame, result)) return;
    if (!propagate(frame, result)) return;  // eq. (1), pose track for undistortion
    prepare_channels(frame, result);        // undistort, associate at the predicted state
    detect_and_decide(result);              // O_G (eqs. 21–23), O_V → ModePolicy → weights
    if (!map_built_) return build_map(result);
    update(result);     // one iterated update over the channels (eq. 4)
    judge(result);      // usable? tracking / degraded / lost
    write_map(result);  // only after a converged, consistent update
  }

  void feed_imu(const LioFrame& frame, Result& result) {
    for (const ImuSample& s : frame.imu) {
      if (!initialised()) {
        const int skipped = initializer_.skipped_samples();
        const ImuInitStatus st = initializer_.add(s);
        result.imu_rejected += initializer_.skipped_samples() - skipped;
        if (st == ImuInitStatus::kReady) {
          initialise_filter();
          ImuSample scaled = s;
          scaled.acc *= acc_scale_;
          propagator_.reset(initializer_.result().t, scaled);
        }
        continue;
      }
      ImuSample scaled = s;
      scaled.acc *= acc_scale_;
      if (!propagator_.add(scaled)) ++result.imu_rejected;
    }
  }

  // Refuses frames that cannot be processed, leaving the filter untouched.
  bool accept_frame(const LioFrame& frame, Result& result) {
    result.counts.points_in = frame.scan.points.size();
    if (!initialised()) {
      result.status = LioStatus::kInitialising;
      return false;
    }
    fill_state(result);
    // Scans that began inside the static window are part of the initialisation.
    if (!map_built_ && !(frame.scan.t >= initializer_.result().t)) {
      result.status = LioStatus::kInitialising;
      return false;
    }
    result.status = LioStatus::kNoUpdate;
    if (!std::isfinite(frame.t_end) || !(frame.t_end > propagator_.time())) {
      result.reason = LioNoUpdateReason::kStampBackwards;
      return false;
    }
    if (!frame.imu_covers_end) {
      result.reason = LioNoUpdateReason::kImuMissing;
      return false;
    }
    return true;
  }

  bool propagate(const LioFrame& frame, Result& result) {
    {
      ScopedStageTimer timer(result.timing.propagate_ms);
      result.propagation = propagator_.propagate_to(*filter_, model_, frame.t_end, &track_);
    }
    result.imu_gap = result.propagation.gap_exceeded;
    fill_state(result);
    if (!result.propagation.reached_target) {
      result.reason = LioNoUpdateReason::kPropagationFailed;
      result.tracking = monitor_.update(FrameVerdict{false, false, false, "propagation failed"});
      return false;
    }
    return true;
  }

  void prepare_channels(const LioFrame& frame, Result& result) {
    ScopedStageTimer timer(result.timing.prepare_ms);
    ChannelContext<State> ctx;
    ctx.frame = &frame;
    ctx.track = &track_;
    ctx.x = &filter_->state();
    ctx.P_pose = pose_covariance();
    ctx.P = &filter_->covariance();
    ctx.map = &map_;
    ctx.widen_search = monitor_.state() == TrackingState::kLost;
    for_each_channel([&](auto& c) {
      ChannelReport& report = result.channels[static_cast<std::size_t>(c.kKind)];
      c.prepare(ctx, report);
    });
    prepared_ = true;
    collect_counts(result);  // the no-update reasons read the point counts
  }

  // The LiDAR point counts of the channel that has them.
  void collect_counts(Result& result) const {
    std::apply(
        [&result](const auto&... c) {
          (
              [&] {
                if constexpr (has_lidar_counts<std::decay_t<decltype(c)>>::value) {
                  result.counts = c.counts();
                }
              }(),
              ...);
        },
        channels_);
  }

  void detect_and_decide(Result& result) {
    ScopedStageTimer timer(result.timing.detect_ms);
    Matrix6 H = Matrix6::Zero();
    bool any = false;
    // Only the information the update would take: a channel the policy switched off (weight 0,
    // e.g. the radar in LIV) must not mask or raise O_G, and a down-weighted one counts with its
    // weight. The weights are the previous frame's decision (detect → decide → update).
    for_each_channel([&](auto& c) {
      if constexpr (geometric_v<std::decay_t<decltype(c)>>) {
        if (result.channels[static_cast<std::size_t>(c.kKind)].has_data && c.weight() > 0.0) {
          H += c.weight() * c.prior_information();
          any = true;
        }
      }
    });
    ObservabilityReadings readings;
    if (any) {
      result.geometric = detector_.evaluate(H);
      result.geometric_evaluated = true;
      readings.o_g = result.geometric.observability;
      readings.o_g_threshold = result.geometric.threshold;
    }
    // O_V (eq. 17) of this frame's image, read by the camera channel in prepare() whatever its
    // weight (the policy must see the image clear again to leave LIVR); NaN without an image.
    readings.o_v = result.channels[static_cast<std::size_t>(ChannelKind::kCamera)].observability;
    result.decision = policy_.decide(readings);
    for_each_channel([&](auto& c) {
      const double w = result.decision.weights[c.kKind];
      c.set_weight(w);
      result.channels[static_cast<std::size_t>(c.kKind)].weight = w;
    });
  }

  // The first frame with geometric data builds the map at the start pose; without it waits.
  void build_map(Result& result) {
    bool any = false;
    for_each_channel([&](auto& c) {
      if constexpr (geometric_v<std::decay_t<decltype(c)>>) {
        any = any || result.channels[static_cast<std::size_t>(c.kKind)].has_data;
      }
    });
    if (!any) {
      result.reason = no_update_reason(result);
      return;
    }
    ScopedStageTimer timer(result.timing.map_ms);
    write_channels(result);
    map_built_ = true;
    result.status = LioStatus::kMapInitialised;
    result.usable = true;
  }

  // Three stages, each an iterated update (eq. 4) over its channels on the previous posterior:
  //  1. the geometric channels (LiDAR, radar point-to-plane): the pose against the map. The
  //     LiDAR channel's inherited map error (lidar_channel.hpp) shapes its information against
  //     the prediction alone, so it must see the predicted prior, not one already sharpened by
  //     other sensors — jointly, a velocity channel's information along the heading diluted the
  //     map's pull and the heading drifted 126 mrad in 36 m of corridor (wheel_corridor clip).
  //  2. the velocity / calibration channels (wheel NHC, Doppler) on the stage-1 posterior: they
  //     shrink what the geometry left free (the corridor axis) and bound the drift when the
  //     geometry gives nothing or is rejected.
  //  3. the appearance channels (camera) last, as FAST-LIVO2 updates its camera after the LiDAR.
  //     The camera keeps the covariance by default (camera_channel_config.hpp); in a stage of
  //     its own that holds whichever velocity channels act with it (in a stage shared with the
  //     wheel, the wheel's information had forced the camera's in too: `all` on smoke 0.58 m,
  //     NEES 1.2e5).
  //  Channels with begin_update() see their stage's prior first (the camera selects its map
  //  points and runs its coarse pyramid levels against it).
  void update(Result& result) {
    ScopedStageTimer timer(result.timing.update_ms);
    const State x_prior = filter_->state();
    const Covariance P_prior = filter_->covariance();
    result.update = update_stage<UpdateStage::kGeometric>();
    bool inconsistent = false;
    for_each_channel([&](auto& c) {
      if constexpr (in_stage_v<std::decay_t<decltype(c)>, UpdateStage::kGeometric>) {
        c.finish(filter_->state(), result.channels[static_cast<std::size_t>(c.kKind)]);
        inconsistent = inconsistent || c.inconsistent();
      }
    });
    if (result.update.updated && inconsistent) {
      filter_->reset(x_prior, P_prior);  // the χ² check failed: keep the prediction
      result.update.updated = false;
      result.reason = LioNoUpdateReason::kInconsistent;
    }
    later_stage<UpdateStage::kVelocity>(result, result.velocity_update);
    later_stage<UpdateStage::kAppearance>(result, result.appearance_update);
    if (result.update.updated) {
      result.status = LioStatus::kOk;
      result.reason =
          result.update.converged ? LioNoUpdateReason::kNone : LioNoUpdateReason::kNotConverged;
    } else if (result.reason != LioNoUpdateReason::kInconsistent) {
      result.reason = no_update_reason(result);
    }
    // Only a later stage updated: the state moved, the pose is not anchored (judge()).
    if (result.velocity_update.updated || result.appearance_update.updated) {
      result.status = LioStatus::kOk;
    }
    fill_state(result);
  }

  // One stage after the geometric one (no-op when no channel belongs to it).
  template <UpdateStage S>
  void later_stage(Result& result, UpdateResult<State::kDof>& stage_result) {
    if constexpr ((... || in_stage_v<Channels, S>)) {
      for_each_channel([&](auto& c) {  // the stage's prior, for channels that select against it
        using C = std::decay_t<decltype(c)>;
        if constexpr (in_stage_v<C, S> && has_begin_update<C>::value) {
          c.begin_update(filter_->state(), filter_->covariance());
        }
      });
      const State x_stage = filter_->state();
      const Covariance P_stage = filter_->covariance();
      stage_result = update_stage<S>();
      // A stage whose every contributing channel keeps the covariance (the camera by default:
      // camera_channel_config.hpp) moves the state only; P stays the stage's prior.
      bool any = false, all_keep = true;
      for_each_channel([&](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (in_stage_v<C, S>) {
          if (c.contributed()) {
            any = true;
            if constexpr (has_keeps_covariance<C>::value) {
              all_keep = all_keep && c.keeps_covariance();
            } else {
              all_keep = false;
            }
          }
        }
      });
      if (stage_result.updated && any && all_keep) {
        filter_->reset(measured_part_of_step(x_stage, stage_result), P_stage);
      }
      for_each_channel([&](auto& c) {
        if constexpr (in_stage_v<std::decay_t<decltype(c)>, S>) {
          c.finish(filter_->state(), result.channels[static_cast<std::size_t>(c.kKind)]);
        }
      });
    } else {
      (void)result;
      (void)stage_result;
    }
  }

  // A stage that keeps P corrects only the components its rows measured (the camera: attitude,
  // position, τ). Moving the others (velocity, biases, the wheel's lever arm and scale) through
  // the prior's correlations, with P left as it was, repeats that move frame after frame without
  // the information that would justify it: `livw` over FullOdometry on smoke, the camera's
  // correlated moves drove the wheel lever arm to 0.27 m (0.06 m without the camera).
  State measured_part_of_step(const State& x_stage, const UpdateResult<State::kDof>& r) const {
    typename State::Tangent step = filter_->state().minus(x_stage);
    constexpr auto offsets = State::offsets();
    constexpr auto dofs = State::dofs();
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const bool measured =
          r.information.diagonal().segment(offsets[i], dofs[i]).cwiseAbs().maxCoeff() > 0.0;
      if (!measured) step.segment(offsets[i], dofs[i]).setZero();
    }
    return x_stage.plus(step);
  }

  // A stand-in for a channel outside the current stage.
  struct OutOfStage {
    void accumulate(const State&, int, InformationAccumulator<State>&) {}
  };
  template <class C, UpdateStage S>
  static constexpr bool in_stage_v = C::kStage == S;
  template <class C>
  static constexpr bool geometric_v = in_stage_v<C, UpdateStage::kGeometric>;
  // The channel that models the map's pose error, and those that hand it their pose
  // information (channel.hpp).
  template <class C, class = void>
  struct models_map_error : std::false_type {};
  template <class C>
  struct models_map_error<C, std::void_t<decltype(std::declval<const C&>().models_map_error()),
                                         decltype(std::declval<C&>().accumulate(
                                             std::declval<const State&>(), 0,
                                             std::declval<InformationAccumulator<State>&>(),
                                             static_cast<const PoseInformation*>(nullptr)))>>
      : std::true_type {};
  template <class C, class = void>
  struct shares_map_error : std::false_type {};
  template <class C>
  struct shares_map_error<C,
                          std::void_t<decltype(std::declval<C&>().pose_information(
                              std::declval<const State&>(), 0, std::declval<PoseInformation&>()))>>
      : std::true_type {};
  template <class C>
  static constexpr bool in_map_group_v = geometric_v<C> &&
                                         (models_map_error<C>::value || shares_map_error<C>::value);
  static constexpr bool kSharedMapError =
      (... || (geometric_v<Channels> && models_map_error<Channels>::value)) &&
      (... || (geometric_v<Channels> && shares_map_error<Channels>::value));

  // One map, one map error. The LiDAR channel counts the map's pose error once for its scan
  // (inherited, map-relative: lidar_channel.hpp), which bounds its information by what the map
  // allows. The radar points match the same map; added on their own, with the planes' pose error
  // as independent noise per point, they measured the pose as if the map were exact beside the
  // bounded LiDAR block: on smoke the radar took a large share of the update, `livr` 0.25 m with
  // NEES 1.9e3 (0.02 m without the radar points). So their block goes into the LiDAR's before
  // the map-error model, and when no LiDAR scan is in use this frame they add it themselves.
  struct SharedMapError {
    Odometry* self;
    void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc) {
      const bool modelled = self->map_error_modelled();
      PoseInformation shared;
      self->for_each_channel([&](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (geometric_v<C> && shares_map_error<C>::value && !models_map_error<C>::value) {
          if (modelled) {
            c.pose_information(x, iteration, shared);
          } else {
            c.accumulate(x, iteration, acc);
          }
        }
      });
      bool handed = false;  // to the first channel that models the map error
      self->for_each_channel([&](auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (geometric_v<C> && models_map_error<C>::value) {
          const bool take = modelled && !handed && c.models_map_error();
          c.accumulate(x, iteration, acc, take ? &shared : nullptr);
          handed = handed || take;
        }
      });
    }
  };

  // A geometric channel models the map's error this frame (the LiDAR scan is in use).
  bool map_error_modelled() {
    bool modelled = false;
    for_each_channel([&](auto& c) {
      using C = std::decay_t<decltype(c)>;
      if constexpr (geometric_v<C> && models_map_error<C>::value) {
        modelled = modelled || c.models_map_error();
      }
    });
    return modelled;
  }

  template <UpdateStage S, class C>
  static decltype(auto) in_stage(C& c) {
    if constexpr (in_stage_v<C, S> && !(kSharedMapError && in_map_group_v<C>)) {
      return (c);
    } else {
      return OutOfStage{};
    }
  }
  template <UpdateStage S>
  UpdateResult<State::kDof> update_stage() {
    return std::apply(
        [this](auto&... c) {
          if constexpr (S == UpdateStage::kGeometric && kSharedMapError) {
            return filter_->update(config_.ieskf, SharedMapError{this}, in_stage<S>(c)...);
          } else {
            return filter_->update(config_.ieskf, in_stage<S>(c)...);
          }
        },
        channels_);
  }

  LioNoUpdateReason no_update_reason(const Result& result) const {
    if (result.update.solver_failed) return LioNoUpdateReason::kSolverFailed;
    const LidarPointCounts& c = result.counts;
    if (c.points_in > 0 || c.valid > 0) {
      if (c.valid == 0) return LioNoUpdateReason::kEmptyScan;
      if (c.valid < static_cast<std::size_t>(config_.lidar.min_scan_points)) {
        return LioNoUpdateReason::kTooSparse;
      }
    } else {
      bool any = false;
      for (const ChannelReport& r : result.channels) any = any || r.has_data;
      if (!any) return LioNoUpdateReason::kEmptyScan;
    }
    return LioNoUpdateReason::kTooFewMatches;
  }

  void judge(Result& result) {
    const State& x = filter_->state();
    const bool diverged = x.template get<nav::b_a>().norm() > config_.tracking.max_acc_bias_m_s2 ||
                          x.template get<nav::b_g>().norm() > config_.tracking.max_gyro_bias_rad_s;
    bool dropped = false;
    for (const ChannelReport& r : result.channels) dropped = dropped || r.dropped_directions > 0;
    // Usable means anchored to the map: a velocity-only update (wheel, Doppler) bounds the drift
    // but does not make the pose fit for map insertion or count as tracking.
    bool anchored = false;
    for_each_channel([&](auto& c) {
      if constexpr (geometric_v<std::decay_t<decltype(c)>>) anchored = anchored || c.contributed();
    });
    const bool anchored_update = result.update.updated && result.update.converged && anchored;
    // Only the velocity stage constrained the frame (see TrackingConfig::velocity_only_usable).
    const bool velocity_only = !anchored && result.velocity_update.updated &&
                               result.velocity_update.converged &&
                               config_.tracking.velocity_only_usable;
    result.usable = (anchored_update || velocity_only) && !diverged;
    FrameVerdict v;
    v.usable_update = result.usable;
    v.degenerate = dropped || velocity_only ||
                   (result.geometric_evaluated && result.decision.geometric_degenerate);
    v.diverged = diverged;
    v.why = to_string(result.reason);
    result.tracking = monitor_.update(v);
    if (monitor_.entered_lost()) inflate_for_relocalisation();
  }

  void write_map(Result& result) {
    if (!result.usable || result.tracking == TrackingState::kLost) return;
    ScopedStageTimer timer(result.timing.map_ms);
    write_channels(result);
  }

  void write_channels(Result& result) {
    const Matrix6 P_pose = pose_covariance();
    std::size_t inserted = 0;
    // A channel the mode policy switched off writes nothing either: in `full` the radar is off
    // outside LIVR / LIVRW, and its points (10× the LiDAR's range noise) would otherwise enter the
    // planes the LiDAR matches (on the LIV clip: 20,900 radar points in the map, AvgErr 0.045 m
    // against LIV's 0.036 m with the same channels on).
    // Radar points go in only while no LiDAR scan is in use, unless radar.insert_beside_lidar
    // (radar_channel_config.hpp).
    const bool modelled = map_error_modelled();
    for_each_channel([&](auto& c) {
      using C = std::decay_t<decltype(c)>;
      bool beside = true;
      if constexpr (kSharedMapError && geometric_v<C> && shares_map_error<C>::value &&
                    !models_map_error<C>::value) {
        beside = !modelled || c.inserts_beside_map_model();
      }
      if (c.weight() > 0.0 && beside) inserted += c.insert(map_, filter_->state(), P_pose);
    });
    map_.update_local_map(filter_->state().template get<nav::p_G_I>());
    result.map_written = true;
    result.map_inserted = inserted;
  }

  // Lost: the pose may be off by more than its covariance says; grow it so the widened
  // association (find_plane_within over 3σ) can reach the right planes again.
  void inflate_for_relocalisation() {
    Covariance P = filter_->covariance();
    constexpr int r0 = State::template offset<nav::R_G_I>();
    constexpr int p0 = State::template offset<nav::p_G_I>();
    const double sa = config_.tracking.lost_inflate_attitude_rad;
    const double sp = config_.tracking.lost_inflate_position_m;
    P.template block<3, 3>(r0, r0) += Eigen::Matrix3d::Identity() * sa * sa;
    P.template block<3, 3>(p0, p0) += Eigen::Matrix3d::Identity() * sp * sp;
    filter_->reset(filter_->state(), P);
  }

  Matrix6 pose_covariance() const {
    constexpr int r0 = State::template offset<nav::R_G_I>();
    constexpr int p0 = State::template offset<nav::p_G_I>();
    static_assert(p0 == r0 + 3, "the pose block (δθ, δp) must be contiguous in the state");
    return filter_->covariance().template block<6, 6>(r0, r0);
  }

  void initialise_filter() {
    const ImuInitialization& init = initializer_.result();
    State x;
    const NavState nav0 = init.state();
    x.template get<nav::R_G_I>() = nav0.get<nav::R_G_I>();
    x.template get<nav::p_G_I>() = nav0.get<nav::p_G_I>();
    x.template get<nav::v_G>() = nav0.get<nav::v_G>();
    x.template get<nav::b_g>() = nav0.get<nav::b_g>();
    x.template get<nav::b_a>() = nav0.get<nav::b_a>();
    x.template get<nav::g_G>() = nav0.get<nav::g_G>();
    if (initial_pose_) {
      x.template get<nav::p_G_I>() = initial_pose_->p;
      // Roll and pitch from gravity, yaw from the given pose ...
      const Mat3d& R_tilt = init.R_G_I;
      const double dyaw = yaw_of(initial_pose_->R) - yaw_of(R_tilt);
      x.template get<nav::R_G_I>() = so3::Exp(Vec3d(0.0, 0.0, dyaw)) * R_tilt;
      if (config_.use_initial_tilt) {
        // ... or the whole given attitude, the static specific-force residual being the bias:
        // at rest a_m = R_G_Iᵀ·(−g_G) + b_a, and the mean a_m points along R_tiltᵀ·z.
        const Vec3d acc_mean = R_tilt.transpose() * Vec3d::UnitZ() * init.measured_gravity_m_s2;
        const Vec3d b_a = acc_mean + initial_pose_->R.transpose() * init.gravity_G;
        if (b_a.norm() <= config_.max_initial_acc_bias_m_s2) {
          x.template get<nav::R_G_I>() = initial_pose_->R;
          x.template get<nav::b_a>() = b_a;
        }
      }
    }
    const LioInitialSigmas& s = config_.initial;
    // Augmented components: values and prior σ from the channels that own them (unit σ, the
    // identity value otherwise).
    ComponentSigmas<State> sigma0(1.0);
    for_each_channel([&](auto& c) {
      if constexpr (has_initialise<std::decay_t<decltype(c)>>::value) c.initialise(x, sigma0);
    });
    Covariance P = sigma0.covariance();
    const auto set = [&P](int offset, double sigma) {
      P.template block<3, 3>(offset, offset) = Mat3d::Identity() * sigma * sigma;
    };
    set(State::template offset<nav::R_G_I>(), s.attitude_rad);
    set(State::template offset<nav::p_G_I>(), s.position_m);
    set(State::template offset<nav::v_G>(), s.velocity_mps);
    set(State::template offset<nav::b_g>(), s.gyro_bias_rad_s);
    set(State::template offset<nav::b_a>(), s.acc_bias_m_s2);
    set(State::template offset<nav::g_G>(), s.gravity_m_s2);
    filter_ = std::make_unique<Filter>(x, P);
    acc_scale_ = init.acc_unit_scale;
  }

  void fill_state(Result& result) const {
    const State& x = filter_->state();
    result.t = propagator_.time();
    result.state = x;
    result.covariance = filter_->covariance();
    result.T_G_I = Pose{x.template get<nav::R_G_I>(), x.template get<nav::p_G_I>()};
    result.tracking = monitor_.state();
  }

  static double yaw_of(const Mat3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

  template <class C, class = void>
  struct has_initialise : std::false_type {};
  template <class C>
  struct has_initialise<C, std::void_t<decltype(std::declval<const C&>().initialise(
                               std::declval<State&>(), std::declval<ComponentSigmas<State>&>()))>>
      : std::true_type {};
  template <class C, class = void>
  struct has_begin_update : std::false_type {};
  template <class C>
  struct has_begin_update<C, std::void_t<decltype(std::declval<C&>().begin_update(
                                 std::declval<const State&>(), std::declval<const Covariance&>()))>>
      : std::true_type {};
  template <class C, class = void>
  struct has_keeps_covariance : std::false_type {};
  template <class C>
  struct has_keeps_covariance<C, std::void_t<decltype(std::declval<const C&>().keeps_covariance())>>
      : std::true_type {};
  template <class C, class = void>
  struct has_process_noise : std::false_type {};
  template <class C>
  struct has_process_noise<C, std::void_t<decltype(std::declval<const C&>().process_noise(
                                  std::declval<ComponentSigmas<State>&>()))>> : std::true_type {};

  // The random walk of the augmented components, from the channels that own them.
  static ComponentSigmas<State> random_walk_of(const std::tuple<Channels...>& channels) {
    ComponentSigmas<State> rw(0.0);
    std::apply(
        [&rw](const auto&... c) {
          (
              [&] {
                if constexpr (has_process_noise<std::decay_t<decltype(c)>>::value) {
                  c.process_noise(rw);
                }
              }(),
              ...);
        },
        channels);
    return rw;
  }

  template <class C, class = void>
  struct has_lidar_counts : std::false_type {};
  template <class C>
  struct has_lidar_counts<C, std::void_t<decltype(std::declval<const C&>().counts())>>
      : std::true_type {};

  LioConfig config_;
  std::optional<Pose> initial_pose_;
  ImuInitializer initializer_;
  ImuPropagator propagator_;
  std::unique_ptr<Filter> filter_;
  VoxelMap map_;
  GeometricDegeneracyDetector detector_;
  ModePolicy policy_;
  TrackingMonitor monitor_;
  std::tuple<Channels...> channels_;
  AugmentedProcessModel<State> model_;  // IMU kinematics (eq. 1) + random walks of extras
  PoseTrack track_;
  bool map_built_ = false;
  bool prepared_ = false;  // the channels prepared the current frame
  std::size_t frames_ = 0;
  double acc_scale_ = 1.0;
};

}  // namespace fire_livwo
