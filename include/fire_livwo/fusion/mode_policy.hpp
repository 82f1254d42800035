#pragma once
/// @file The fusion-mode policy (paper §V-C-3): from the detectors' readings to channel weights,
/// with hysteresis so that modes do not chatter at a threshold. Pure and sensor-free: it sees
/// numbers, not measurements, and is tested alone.
///
///   nominal                 LIV   (LiDAR + camera; + radar and Doppler with radar_always, the
///                                  default)
///   D_V = 1                 LIVR  (radar geometry and Doppler on, the camera at
///                                  camera_weight_degraded: off by default, "disable visual
///                                  updates" of §V-C-1)
///   D_G = 1                 LIVW  (wheel on)
///   D_V = 1 and D_G = 1     LIVRW
/// Fixed modes (ablations, the paper's Table II rows) ignore the detectors: `lio`, `liv`/`base`,
/// `livr`, `livw`, `livrw`, `rio`, `all`. The detector flags are still computed and reported.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/fusion/channel.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fire_livwo {

/// The fusion modes; kAdaptive is the paper's switching system (`full`).
enum class FusionMode { kLio, kLiv, kLivr, kLivw, kLivrw, kRio, kAll, kAdaptive };

/// Name of a mode as on the command line ("lio", "full", ...).
inline const char* to_string(FusionMode m) {
  switch (m) {
    case FusionMode::kLio:
      return "lio";
    case FusionMode::kLiv:
      return "base";
    case FusionMode::kLivr:
      return "livr";
    case FusionMode::kLivw:
      return "livw";
    case FusionMode::kLivrw:
      return "livrw";
    case FusionMode::kRio:
      return "rio";
    case FusionMode::kAll:
      return "all";
    case FusionMode::kAdaptive:
      return "full";
  }
  return "?";
}

/// Parses a mode name ("lio", "base" or "liv", "livr", "livw", "livrw", "rio", "all", "full");
/// throws std::invalid_argument naming the value and the accepted names.
inline FusionMode parse_fusion_mode(const std::string& name) {
  for (FusionMode m :
       {FusionMode::kLio, FusionMode::kLiv, FusionMode::kLivr, FusionMode::kLivw,
        FusionMode::kLivrw, FusionMode::kRio, FusionMode::kAll, FusionMode::kAdaptive}) {
    if (name == to_string(m)) return m;
  }
  if (name == "liv") return FusionMode::kLiv;
  throw std::invalid_argument(
      "mode = '" + name + "': must be one of lio, base (liv), livr, livw, livrw, rio, all, full");
}

/// Weight of every channel kind (0: off), indexed by ChannelKind.
struct ChannelWeights {
  std::array<double, kChannelKinds> w{};  ///< weights, ChannelKind order
  /// The weight of kind k.
  double operator[](ChannelKind k) const { return w[static_cast<std::size_t>(k)]; }
  /// The weight of kind k.
  double& operator[](ChannelKind k) { return w[static_cast<std::size_t>(k)]; }
};

/// What the detectors said this frame (NaN: that detector had no input).
struct ObservabilityReadings {
  double o_v = std::numeric_limits<double>::quiet_NaN();  ///< visual observability O_V (eq. 17)
  double o_g = std::numeric_limits<double>::quiet_NaN();  ///< geometric score O_G (eq. 23)
  /// The threshold O_G is compared with, max(s_p^th, s_r^th) of the detector that produced it
  /// (GeometricDegeneracyConfig: one place for the thresholds).
  double o_g_threshold = std::numeric_limits<double>::quiet_NaN();
  int dropped_directions = 0;  ///< directions the geometric channels could not constrain
};

/// Settings of the policy; keys under `policy.` in docs/lio.md.
struct ModePolicyConfig {
  FusionMode mode = FusionMode::kLio;  ///< fixed mode, or kAdaptive
  double o_v_threshold = 0.4;          ///< D_V = 1 when O_V < this (paper: 0.4)
  /// Hysteresis: a flag set at the threshold clears only past threshold·(1 ∓ this) (fraction).
  double hysteresis = 0.2;
  int enter_frames = 3;   ///< consecutive frames beyond the threshold to set a flag
  int leave_frames = 10;  ///< consecutive frames back past the hysteresis band to clear it
  /// Camera weight while D_V = 1 (LIVR, LIVRW; the fixed `livr` / `livrw` rows too). 0 by default:
  /// the paper's "disable visual updates" (§V-C-1). On the simulated `mine` (docs/lio.md) a camera
  /// kept at 0.3 in Tunnel1's smoke turned the heading by 50 mrad with a σ of 0.4 mrad in `livrw`;
  /// at 0 `full` reaches AvgErr 0.438 m against 0.528 m without visual switching.
  double camera_weight_degraded = 0.0;
  /// `full`: D_V = 1 switches to LIVR / LIVRW (the paper). False: D_V is computed and reported, the
  /// mode follows D_G only (LIV / LIVW) — the camera stays on in the smoke.
  bool switch_on_visual = true;
  /// `full`: the radar channels (radar point-to-plane and Doppler) on in every mode, not only while
  /// D_V = 1 (beyond the paper: the Doppler velocity holds a corridor's unconstrained axis, which
  /// the LiDAR cannot, in clear air too). The mode reported stays the paper's LIV / LIVR / LIVW /
  /// LIVRW: the camera and the wheel still follow D_V and D_G. On the simulated `mine` and its two
  /// variants `full` reaches 0.415 / 0.101 / 0.214 m with it against 0.438 / 0.913 / 0.804 m
  /// without (docs/lio.md); false is the paper's policy.
  bool radar_always = true;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "ModePolicyConfig";
    detail::require(std::isfinite(o_v_threshold) && o_v_threshold > 0.0 && o_v_threshold < 1.0,
                    kOwner, "o_v_threshold", o_v_threshold, "must be in (0, 1)");
    detail::require(std::isfinite(hysteresis) && hysteresis >= 0.0 && hysteresis < 1.0, kOwner,
                    "hysteresis", hysteresis, "must be in [0, 1)");
    detail::require(enter_frames >= 1, kOwner, "enter_frames", enter_frames, "must be >= 1");
    detail::require(leave_frames >= 1, kOwner, "leave_frames", leave_frames, "must be >= 1");
    detail::require(std::isfinite(camera_weight_degraded) && camera_weight_degraded >= 0.0 &&
                        camera_weight_degraded <= 1.0,
                    kOwner, "camera_weight_degraded", camera_weight_degraded, "must be in [0, 1]");
  }
};

/// The policy's output for one frame.
struct ModeDecision {
  FusionMode mode = FusionMode::kLio;  ///< the mode in force (never kAdaptive)
  ChannelWeights weights;              ///< channel weights of that mode
  bool visual_degenerate = false;      ///< D_V after hysteresis
  bool geometric_degenerate = false;   ///< D_G after hysteresis
  bool switched = false;               ///< the mode differs from the previous frame's
};

/// A flag with enter/leave counts and a hysteresis band (no chattering at a noisy boundary).
class HysteresisFlag {
 public:
  /// Feeds one frame: `beyond` the threshold, or `back` past the band; NaN readings hold.
  bool update(bool beyond, bool back, int enter_frames, int leave_frames) {
    if (!on_) {
      enter_ = beyond ? enter_ + 1 : 0;
      if (enter_ >= enter_frames) on_ = true, enter_ = 0, leave_ = 0;
    } else {
      leave_ = back ? leave_ + 1 : 0;
      if (leave_ >= leave_frames) on_ = false, enter_ = 0, leave_ = 0;
    }
    return on_;
  }
  /// The flag.
  bool on() const { return on_; }

 private:
  bool on_ = false;
  int enter_ = 0;
  int leave_ = 0;
};

/// The mode policy; see the file comment.
class ModePolicy {
 public:
  /// Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit ModePolicy(const ModePolicyConfig& config = {}) : config_(config) { config_.validate(); }

  /// The configuration in use.
  const ModePolicyConfig& config() const { return config_; }

  /// Weights of a fixed mode.
  ChannelWeights weights_of(FusionMode m) const {
    ChannelWeights w;
    const auto on = [&w](ChannelKind k, double v = 1.0) { w[k] = v; };
    switch (m) {
      case FusionMode::kLio:
        on(ChannelKind::kLidar);
        break;
      case FusionMode::kLiv:
        on(ChannelKind::kLidar), on(ChannelKind::kCamera);
        break;
      case FusionMode::kLivr:
        on(ChannelKind::kLidar), on(ChannelKind::kRadar), on(ChannelKind::kDoppler);
        on(ChannelKind::kCamera, config_.camera_weight_degraded);
        break;
      case FusionMode::kLivw:
        on(ChannelKind::kLidar), on(ChannelKind::kCamera), on(ChannelKind::kWheel);
        break;
      case FusionMode::kLivrw:
        on(ChannelKind::kLidar), on(ChannelKind::kRadar), on(ChannelKind::kDoppler);
        on(ChannelKind::kWheel), on(ChannelKind::kCamera, config_.camera_weight_degraded);
        break;
      case FusionMode::kRio:
        on(ChannelKind::kRadar), on(ChannelKind::kDoppler);
        break;
      case FusionMode::kAll:
      case FusionMode::kAdaptive:
        for (int k = 0; k < kChannelKinds; ++k) w.w[static_cast<std::size_t>(k)] = 1.0;
        break;
    }
    return w;
  }

  /// One frame: updates the flags from the readings and returns the mode and weights.
  ModeDecision decide(const ObservabilityReadings& r) {
    const double th_v = config_.o_v_threshold, th_g = r.o_g_threshold;
    const double h = config_.hysteresis;
    // NaN (no input, or no threshold) neither sets nor clears a flag.
    d_v_.update(r.o_v<th_v, r.o_v> th_v * (1.0 + h), config_.enter_frames, config_.leave_frames);
    d_g_.update(r.o_g >= th_g, r.o_g < th_g * (1.0 - h), config_.enter_frames,
                config_.leave_frames);
    ModeDecision d;
    d.visual_degenerate = d_v_.on();
    d.geometric_degenerate = d_g_.on();
    d.mode = config_.mode;
    if (config_.mode == FusionMode::kAdaptive) {
      const bool visual = d.visual_degenerate && config_.switch_on_visual;
      d.mode = visual ? (d.geometric_degenerate ? FusionMode::kLivrw : FusionMode::kLivr)
                      : (d.geometric_degenerate ? FusionMode::kLivw : FusionMode::kLiv);
    }
    d.weights = weights_of(d.mode);
    if (config_.mode == FusionMode::kAdaptive && config_.radar_always) {
      d.weights[ChannelKind::kRadar] = 1.0;
      d.weights[ChannelKind::kDoppler] = 1.0;
    }
    d.switched = has_previous_ && d.mode != previous_;
    previous_ = d.mode;
    has_previous_ = true;
    return d;
  }

 private:
  ModePolicyConfig config_;
  HysteresisFlag d_v_, d_g_;
  FusionMode previous_ = FusionMode::kLio;
  bool has_previous_ = false;
};

}  // namespace fire_livwo
