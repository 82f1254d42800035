#pragma once
/// @file Visual degeneracy detector (paper §V-C-1, eqs. (13)–(17)), standalone.
///
/// Smoke follows the scattering model I = J·t + A·(1 − t), t = exp(−β·d)           (eq. 13)
/// and t is estimated per pixel with the dark channel prior (He et al. 2010):
///   dark(I)(x) = min_{y ∈ Ω(x)} min_c I_c(y)        (patch Ω, here a 15×15 min filter)
///   t̃(x) = 1 − ω·dark(I/A)(x),  ω = 0.95
///   O_V = (1/|U|) Σ_{x ∈ U} t̃(x)                                                  (eq. 15)
///   D_V = 1 iff O_V ≤ O_V^th  (paper: 0.4)                                          (eq. 17)
/// with the airlight A taken at the brightest 0.1 % of the dark channel of I.
///
/// Readings chosen where the paper is not explicit (also in docs/detect.md):
///  - A is the input pixel with the largest channel sum among the pixels whose dark channel lies
///    in the top `airlight_fraction` (He et al.'s rule; ties at the cut-off level are included).
///  - t̃ is clamped to [0, 1]. He et al.'s t₀ = 0.1 is a floor for recovering J, which this
///    detector does not do; the paper's 0.02 in its densest smoke shows O_V is not floored at t₀.
///  - U is a regular grid: every `sample_stride`-th row and column, starting half a stride in.
///  - The min filter is clipped at the image border (pixels outside the image are ignored).
///  - A channel whose airlight is below `min_airlight` leaves the min over channels (its ratio
///    I_c/A_c is undefined or meaningless); no usable channel at all is a black frame.
///
/// What the prior means here: it assumes clear scenes have dark pixels in every patch. A dark mine
/// wall lit by lamps is dark anyway, so a clear but dark frame reads high transmittance — wanted:
/// its texture is there and the photometric factor can use it. A bright textureless surface
/// filling the view (a white wall, a lamp's hotspot larger than a patch) has no dark pixels and
/// reads low transmittance: a false D_V = 1 the prior cannot tell from smoke.
///
/// The OpenCV-free entry point takes a fire_livwo::Image; visual_degeneracy_cv.hpp adds the
/// cv::Mat overload. Both are compiled into fire_livwo::detect_visual.

#include <fire_livwo/sensors/image.hpp>

#include <array>
#include <cstddef>
#include <string>

namespace fire_livwo {

/// Settings of the visual degeneracy detector (defaults: paper and He et al., REFERENCES.md).
struct VisualDegeneracyConfig {
  /// Side of the dark-channel patch Ω [px], odd (He et al.: 15).
  int patch_size = 15;
  /// ω of t̃ = 1 − ω·dark(I/A) [-], in (0, 1] (He et al.: 0.95; keeps a trace of haze).
  double omega = 0.95;
  /// Share of the brightest dark-channel pixels the airlight is chosen from [-] (He et al.: 0.001).
  double airlight_fraction = 0.001;
  /// Stride of the sample grid U in rows and columns [px] (1: every pixel).
  int sample_stride = 4;
  /// O_V^th of eq. (17) [-]: D_V = 1 when O_V ≤ threshold (paper: 0.4).
  double threshold = 0.4;
  /// Smallest usable airlight channel [fraction of full scale]; below it in every channel the
  /// frame is black and gives no reading.
  double min_airlight = 0.02;
  /// Smallest range max − min of the min-over-channels image [fraction of full scale]; a flatter
  /// frame carries no information (uniform, all black, all saturated) and gives no reading.
  double min_contrast = 0.01;
  /// Side of the window of a local airlight, as a fraction of the image's shorter side [-];
  /// 0: one global airlight (He et al., the paper). Beyond the paper: lamps on the robot light
  /// the smoke unevenly, and against one global A the darker parts of a dense veil read
  /// t̃ ≈ 1 − ω·0.5 (docs/detect.md).
  double airlight_window_fraction = 0.0;
  /// The local airlight is at least this fraction of the global one [-], so that a clear but
  /// dark region keeps its high transmittance.
  double local_airlight_floor = 0.5;
  /// Largest share of pixels clipped at full scale in every channel [-]; above it the frame is
  /// over-exposed and gives no reading.
  double max_saturated_fraction = 0.5;

  /// Throws std::invalid_argument naming the key and the value when a setting is impossible.
  void validate() const;
};

/// One frame's reading.
struct VisualDegeneracyResult {
  /// False when the frame gives no reading (see `reason`); O_V is then 0 and D_V is 1, so a caller
  /// that only looks at D_V skips the visual update.
  bool valid = false;
  /// Why there is no reading (empty when valid).
  std::string reason;
  /// O_V of eq. (15): mean estimated transmittance over U [-], in [0, 1].
  double observability = 0.0;
  /// D_V of eq. (17): O_V ≤ threshold (true when not valid).
  bool degenerate = true;
  /// O_V^th that O_V was compared with.
  double threshold = 0.4;
  /// Airlight A per channel, in the input's channel order and units (R,G,B for rgb8, B,G,R for
  /// bgr8 and cv::Mat; grey levels for 8-bit). Mono: the three entries are equal.
  std::array<double, 3> airlight{0.0, 0.0, 0.0};
  /// Colour channels used (1 or 3; an alpha channel is ignored).
  int channels = 0;
  /// |U|, pixels averaged into O_V.
  std::size_t samples = 0;
};

/// Scores one image (mono8, rgb8 or bgr8). Bad input (wrong size or format) gives valid = false
/// with a reason; throws std::invalid_argument only on a bad configuration.
VisualDegeneracyResult evaluate_visual_degeneracy(const Image& image,
                                                  const VisualDegeneracyConfig& config = {});

/// Visual degeneracy detector of paper §V-C-1; stateless apart from its configuration.
class VisualDegeneracyDetector {
 public:
  /// Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit VisualDegeneracyDetector(const VisualDegeneracyConfig& config = {}) : config_(config) {
    config_.validate();
  }

  /// The configuration in use (pass it to the cv::Mat overload of evaluate_visual_degeneracy).
  const VisualDegeneracyConfig& config() const { return config_; }

  /// Scores one image (see evaluate_visual_degeneracy).
  VisualDegeneracyResult evaluate(const Image& image) const {
    return evaluate_visual_degeneracy(image, config_);
  }

 private:
  VisualDegeneracyConfig config_;
};

}  // namespace fire_livwo
