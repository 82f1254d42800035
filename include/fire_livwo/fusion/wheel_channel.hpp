#pragma once
/// @file The wheel channel of the odometry (paper §V-B, eq. (12)): the frame's wheel twists
/// interpolated to the frame end (or, when none brackets it, the newest at its own stamp through
/// the pose track), the non-holonomic constraint with per-axis noise and a lateral σ that grows
/// with the yaw rate (skid steering), an innovation gate against the predicted covariance (slip
/// bursts), and — when the state carries them (ExtendState<NavState, p_I_W, s_W>) — the lever arm
/// and the wheel scale estimated online as random-walk states (WheelCalibrationFactor).
///
/// Not geometric: its information never enters the detector's O_G (paper §V-C-2), and it writes
/// nothing into the map. Its job is the directions the geometry leaves free (the tunnel axis):
/// the LiDAR channel's degeneracy-aware update keeps the IMU-propagated σ there, and the wheel
/// shrinks it honestly.

#include <fire_livwo/core/component_sigmas.hpp>
#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/factors/wheel_factor.hpp>
#include <fire_livwo/fusion/channel.hpp>
#include <fire_livwo/fusion/stage_timer.hpp>
#include <fire_livwo/fusion/wheel_channel_config.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <type_traits>

namespace fire_livwo {

/// What the wheel channel saw over a run.
struct WheelChannelStats {
  std::size_t frames_with_twist = 0;  ///< frames with a usable twist
  std::size_t interpolated = 0;       ///< ... interpolated to the frame end
  std::size_t at_own_stamp = 0;       ///< ... the newest twist at its own stamp
  std::size_t stale = 0;              ///< frames whose newest twist was older than max_age_s
  std::size_t gated = 0;              ///< twists dropped by the innovation gate
  std::size_t non_finite = 0;         ///< twists with NaN/Inf values (never used)
};

/// The wheel NHC channel over states holding (R_G_I, v_G, b_g) and, optionally, (p_I_W, s_W).
template <class State>
class WheelChannel {
 public:
  static constexpr ChannelKind kKind = ChannelKind::kWheel;
  static constexpr UpdateStage kStage = UpdateStage::kVelocity;
  /// The state carries the lever arm and scale as augmented components.
  static constexpr bool kHasCalibration =
      State::template has<nav::p_I_W>() && State::template has<nav::s_W>();
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  /// @param config    validated here (throws std::invalid_argument naming the key and value)
  /// @param mounting  R_I_W, p_I_W and the nominal scale from the calibration
  WheelChannel(const WheelChannelConfig& config, const WheelMounting& mounting)
      : config_(validated(config)), mount_(checked(mounting)) {}

  /// "wheel".
  const char* name() const { return "wheel"; }
  /// The configuration in use.
  const WheelChannelConfig& config() const { return config_; }
  /// The mounting from the calibration.
  const WheelMounting& mounting() const { return mount_; }
  /// Counts over the run.
  const WheelChannelStats& stats() const { return stats_; }

  /// Initial values and prior σ of the augmented components this channel owns (Odometry calls
  /// it once at initialisation).
  void initialise(State& x, ComponentSigmas<State>& sigma0) const {
    if constexpr (kHasCalibration) {
      x.template get<nav::p_I_W>() = mount_.p_I_W;
      x.template get<nav::s_W>()(0) = mount_.scale;
      sigma0.template set<nav::p_I_W>(config_.lever_arm_prior_sigma_m);
      sigma0.template set<nav::s_W>(config_.scale_prior_sigma);
    } else {
      (void)x, (void)sigma0;
    }
  }
  /// Random-walk densities of those components (AugmentedProcessModel).
  void process_noise(ComponentSigmas<State>& rw) const {
    if constexpr (kHasCalibration) {
      const bool on = config_.estimate_calibration;
      rw.template set<nav::p_I_W>(on ? config_.lever_arm_random_walk_m : 0.0);
      rw.template set<nav::s_W>(on ? config_.scale_random_walk : 0.0);
    } else {
      (void)rw;
    }
  }

  /// Picks the twist for the frame end, builds the measurement and gates it at the predicted
  /// state. Returns false when the frame holds no usable twist.
  bool prepare(const ChannelContext<State>& ctx, ChannelReport& report) {
    ScopedStageTimer timer(report.prepare_ms);
    report.kind = kKind;
    report.weight = weight_;
    active_ = false;
    used_ = false;
    report.chi2 = std::numeric_limits<double>::quiet_NaN();
    if (!select(*ctx.frame, *ctx.track, ctx.frame->t_end)) return false;
    ++stats_.frames_with_twist;
    report.has_data = true;
    report.offered = 1;
    if (!(weight_ > 0.0)) return true;
    const Vec3d omega = m_.timing.omega_m - ctx.x->template get<nav::b_g>();
    set_sigmas(omega);
    // Innovation gate: d² = rᵀ (J P Jᵀ + I)⁻¹ r on the whitened rows at the predicted state.
    if (ctx.P != nullptr) {
      Eigen::Matrix<double, 3, State::kDof> J;
      const Vec3d r = full_jacobian(*ctx.x, J);
      const Mat3d S = J * (*ctx.P) * J.transpose() + Mat3d::Identity();
      const Eigen::LDLT<Mat3d> ldlt(S);
      const double d2 = r.dot(ldlt.solve(r));
      report.chi2 = d2;
      if (!std::isfinite(d2) || d2 > config_.gate_chi2) {
        ++stats_.gated;
        report.suppressed = true;
        return true;
      }
    }
    report.matched_first = 1;
    active_ = true;
    return true;
  }

  /// Weight from the mode policy (0 switches the channel off); σ grows as 1/√w.
  void set_weight(double w) { weight_ = w; }
  /// Current weight.
  double weight() const { return weight_; }

  /// Measurement model of IteratedEskf::update(): the NHC rows (and the yaw-rate row when on)
  /// linearised at iterate x.
  void accumulate(const State& x, int /*iteration*/, InformationAccumulator<State>& acc) {
    if (!active_ || !(weight_ > 0.0)) return;
    with_factor([&](const auto& f) { add_rows(f, x, acc); });
    if (config_.use_yaw_rate && yaw_rate_) {
      acc.add(WheelYawRateFactor(*yaw_rate_, yaw_sigma_, m_.timing.omega_m, m_.R_I_W), x);
    }
  }

  /// After the update: the final count.
  void finish(const State& /*x*/, ChannelReport& report) { report.matched = used_ ? 1 : 0; }

  /// True when the channel added rows to the last update.
  bool contributed() const { return used_; }
  /// Never: a twist that contradicts the prediction is gated in prepare(), not the whole frame.
  bool inconsistent() const { return false; }
  /// No geometric information (the detector never reads it; not a geometric stage).
  const Matrix6& prior_information() const { return zero_; }
  /// Writes nothing into the map.
  std::size_t insert(VoxelMap& /*map*/, const State& /*x*/, const Matrix6& /*P_pose*/) { return 0; }
  /// The measurement of the last frame (valid after a prepare() that returned true).
  const WheelMeasurement& measurement() const { return m_; }

 private:
  static const WheelChannelConfig& validated(const WheelChannelConfig& c) {
    c.validate();
    return c;
  }
  static const WheelMounting& checked(const WheelMounting& m) {
    detail::require(m.R_I_W.allFinite() && m.p_I_W.allFinite(), "WheelMounting", "R_I_W/p_I_W",
                    "non-finite", "must be finite");
    detail::require(std::isfinite(m.scale) && m.scale > 0.0, "WheelMounting", "scale", m.scale,
                    "must be finite and > 0");
    return m;
  }

  // The factor's rows; without inform_heading the rotation columns lose the world-yaw direction
  // u = R_G_Iᵀ e_z (J_θ ← J_θ (I − u uᵀ)): see WheelChannelConfig::inform_heading.
  template <class F>
  void add_rows(const F& f, const State& x, InformationAccumulator<State>& acc) {
    if (config_.inform_heading) {
      used_ = acc.add(f, x) || used_;
      return;
    }
    using Components = typename F::Components;
    FactorResidual<F> r;
    FactorJacobian<F> J;
    if (!f.linearize(x, r, &J) || !std::isfinite(r.sum() + J.sum())) return;
    // Both wheel factors list R_G_I first: its columns are J's first three.
    const Vec3d u = x.template get<nav::R_G_I>().transpose() * Vec3d::UnitZ();
    J.template leftCols<3>() =
        (J.template leftCols<3>() * (Mat3d::Identity() - u * u.transpose())).eval();
    constexpr int K = Components::kDof;
    const Eigen::Matrix<double, K, K> H = J.transpose() * J;
    const Eigen::Matrix<double, K, 1> g = J.transpose() * r;
    acc.template add_information<Components>(H, g, r.squaredNorm(), 1, F::kResidualDim);
    used_ = true;
  }

  // The twist at t_e: interpolated between the twists around it, else the newest at its stamp.
  bool select(const Frame& frame, const PoseTrack& track, double t_e) {
    const WheelTwist* before = nullptr;
    const WheelTwist* after = nullptr;
    double t_before = 0.0, t_after = 0.0;
    for (const WheelTwist& w : frame.wheel) {
      const double t = w.t + config_.time_offset_s;
      const bool finite =
          std::isfinite(t) && w.v_W.allFinite() && (!w.yaw_rate || std::isfinite(*w.yaw_rate));
      if (!finite) {
        ++stats_.non_finite;
        continue;
      }
      if (t <= t_e) {
        before = &w, t_before = t;
      } else if (after == nullptr) {
        after = &w, t_after = t;
      }
    }
    if (track.empty() || (before == nullptr && after == nullptr)) return false;
    m_ = WheelMeasurement{};
    m_.R_I_W = mount_.R_I_W;
    m_.p_I_W = mount_.p_I_W;
    m_.scale = mount_.scale;
    yaw_rate_.reset();
    if (before != nullptr && after != nullptr &&
        t_after - t_before <= config_.max_interpolation_gap_s) {
      const double a = (t_e - t_before) / (t_after - t_before);
      m_.v_W = (1.0 - a) * before->v_W + a * after->v_W;
      if (before->yaw_rate && after->yaw_rate) {
        yaw_rate_ = (1.0 - a) * *before->yaw_rate + a * *after->yaw_rate;
      }
      m_.timing = stamp_motion(track, t_e, t_e);
      ++stats_.interpolated;
      return true;
    }
    if (before != nullptr && t_e - t_before <= config_.max_age_s) {
      m_.v_W = before->v_W;
      yaw_rate_ = before->yaw_rate;
      m_.timing = stamp_motion(track, t_before, t_e);
      ++stats_.at_own_stamp;
      return true;
    }
    ++stats_.stale;
    return false;
  }

  // σ per axis: forward noise + a fraction of the speed, lateral inflated by the yaw rate
  // (skid steering), all grown by 1/√w.
  void set_sigmas(const Vec3d& omega_I) {
    const double inv_sqrt_w = 1.0 / std::sqrt(weight_);
    const double v = std::abs(m_.v_W.x());
    const double yaw = std::abs((mount_.R_I_W.transpose() * omega_I).z());
    const double sf = std::hypot(config_.sigma_forward_mps, config_.sigma_forward_relative * v);
    const double sl =
        std::hypot(config_.sigma_lateral_mps, config_.lateral_sigma_per_yaw_rate * yaw);
    m_.sigma_mps = Vec3d(sf, sl, config_.sigma_vertical_mps) * inv_sqrt_w;
    yaw_sigma_ = config_.sigma_yaw_rate_radps * inv_sqrt_w;
  }

  // Calls fn with this frame's NHC factor: the calibration factor when the state carries the
  // lever arm and scale and they are estimated, the fixed one otherwise.
  template <class Fn>
  void with_factor(Fn&& fn) const {
    if constexpr (kHasCalibration) {
      if (config_.estimate_calibration) return fn(WheelCalibrationFactor(m_));
    }
    fn(WheelFactor(m_));
  }

  // Whitened residual and its Jacobian over the whole tangent at x (the factor's blocks
  // scattered into place).
  Vec3d full_jacobian(const State& x, Eigen::Matrix<double, 3, State::kDof>& J) const {
    J.setZero();
    Vec3d r = Vec3d::Zero();
    with_factor([&](const auto& f) {
      using F = std::decay_t<decltype(f)>;
      using Layout = detail::ComponentLayout<State, typename F::Components>;
      FactorResidual<F> rf;
      FactorJacobian<F> Jf;
      f.linearize(x, rf, &Jf);
      r = rf;
      for (int a = 0; a < Layout::kCount; ++a) {
        J.middleCols(Layout::kGlobal[a], Layout::kDof[a]) =
            Jf.middleCols(Layout::kLocal[a], Layout::kDof[a]);
      }
    });
    return r;
  }

  WheelChannelConfig config_;
  WheelMounting mount_;
  WheelMeasurement m_;
  std::optional<double> yaw_rate_;
  double yaw_sigma_ = 0.05;
  double weight_ = 0.0;
  bool active_ = false;  // a gated-in measurement for this frame's update
  bool used_ = false;    // it entered the update
  WheelChannelStats stats_;
  Matrix6 zero_ = Matrix6::Zero();
};

}  // namespace fire_livwo
