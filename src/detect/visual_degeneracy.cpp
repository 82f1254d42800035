// Visual degeneracy detector: dark channel prior → O_V, D_V (paper §V-C-1, eqs. (13)–(17)).

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/detect/visual_degeneracy_cv.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fire_livwo {

void VisualDegeneracyConfig::validate() const {
  constexpr const char* kOwner = "VisualDegeneracyConfig";
  detail::require(patch_size >= 1 && patch_size % 2 == 1, kOwner, "patch_size", patch_size,
                  "must be odd and >= 1 [px]");
  detail::require(std::isfinite(omega) && omega > 0.0 && omega <= 1.0, kOwner, "omega", omega,
                  "must be in (0, 1]");
  detail::require(
      std::isfinite(airlight_fraction) && airlight_fraction > 0.0 && airlight_fraction <= 1.0,
      kOwner, "airlight_fraction", airlight_fraction, "must be in (0, 1]");
  detail::require(sample_stride >= 1, kOwner, "sample_stride", sample_stride, "must be >= 1 [px]");
  detail::require(std::isfinite(threshold) && threshold >= 0.0 && threshold <= 1.0, kOwner,
                  "threshold", threshold, "must be in [0, 1] (a transmittance)");
  detail::require(std::isfinite(min_airlight) && min_airlight > 0.0 && min_airlight < 1.0, kOwner,
                  "min_airlight", min_airlight, "must be in (0, 1) (fraction of full scale)");
  detail::require(std::isfinite(min_contrast) && min_contrast >= 0.0 && min_contrast < 1.0, kOwner,
                  "min_contrast", min_contrast, "must be in [0, 1) (fraction of full scale)");
  detail::require(std::isfinite(airlight_window_fraction) && airlight_window_fraction >= 0.0 &&
                      airlight_window_fraction <= 1.0,
                  kOwner, "airlight_window_fraction", airlight_window_fraction,
                  "must be in [0, 1] (0: one global airlight)");
  detail::require(std::isfinite(local_airlight_floor) && local_airlight_floor > 0.0 &&
                      local_airlight_floor <= 1.0,
                  kOwner, "local_airlight_floor", local_airlight_floor,
                  "must be in (0, 1] (fraction of the global airlight)");
  detail::require(std::isfinite(max_saturated_fraction) && max_saturated_fraction > 0.0 &&
                      max_saturated_fraction <= 1.0,
                  kOwner, "max_saturated_fraction", max_saturated_fraction, "must be in (0, 1]");
}

namespace {

VisualDegeneracyResult no_reading(const VisualDegeneracyConfig& config, std::string reason) {
  VisualDegeneracyResult r;
  r.threshold = config.threshold;
  r.reason = std::move(reason);
  return r;
}

template <typename... Parts>
std::string describe(const Parts&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

// Per-thread buffers, reused from frame to frame: a fresh 640×512 buffer costs more in page faults
// than the filtering itself. They only ever hold the detector's own pixels, never a header over
// the caller's image (so create() never writes into it).
struct Workspace {
  std::vector<cv::Mat> planes;  // colour planes (alpha dropped)
  cv::Mat converted;            // CV_16U input as CV_32F
  cv::Mat m;                    // min_c I_c
  cv::Mat dark;                 // dark(I)
  cv::Mat n;                    // ω·dark(I/A) before and after the min filter
  cv::Mat scaled;               // ω·I_c/A_c of one channel
  cv::Mat grid;                 // dark(I/A) on the sample grid (local airlight)
  cv::Mat grid_airlight;        // its local airlight
};

Workspace& workspace() {
  thread_local Workspace w;
  return w;
}

struct Range {
  double lo = 0.0;
  double hi = 0.0;
  std::size_t saturated = 0;  // pixels at full scale in every colour channel
};

template <typename T>
Range range_of(const cv::Mat& m, T full_scale) {
  T lo = m.at<T>(0, 0);
  T hi = lo;
  std::size_t saturated = 0;
  for (int r = 0; r < m.rows; ++r) {
    const T* p = m.ptr<T>(r);
    for (int c = 0, cols = m.cols; c < cols; ++c) {
      lo = std::min(lo, p[c]);
      hi = std::max(hi, p[c]);
      saturated += p[c] >= full_scale ? 1U : 0U;
    }
  }
  return {static_cast<double>(lo), static_cast<double>(hi), saturated};
}

// Level of the n_top-th brightest dark-channel pixel: the airlight candidates are dark ≥ level.
template <typename T>
T candidate_level(const cv::Mat& dark, std::size_t n_top) {
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    // Four interleaved histograms: the min filter's output comes in runs of equal values, and a
    // single histogram would serialise on incrementing the same bin.
    std::array<std::array<std::uint32_t, 256>, 4> hist{};
    const int rows = dark.rows, cols = dark.cols;
    for (int r = 0; r < rows; ++r) {
      const std::uint8_t* p = dark.ptr<std::uint8_t>(r);
      int c = 0;
      for (; c + 4 <= cols; c += 4) {
        ++hist[0][p[c]];
        ++hist[1][p[c + 1]];
        ++hist[2][p[c + 2]];
        ++hist[3][p[c + 3]];
      }
      for (; c < cols; ++c) ++hist[0][p[c]];
    }
    std::size_t above = 0;
    for (std::size_t v = 255; v > 0; --v) {
      above += std::size_t{hist[0][v]} + hist[1][v] + hist[2][v] + hist[3][v];
      if (above >= n_top) return static_cast<std::uint8_t>(v);
    }
    return 0;
  } else {
    std::vector<T> values;
    values.reserve(dark.total());
    for (int r = 0; r < dark.rows; ++r) {
      const T* p = dark.ptr<T>(r);
      values.insert(values.end(), p, p + dark.cols);
    }
    const auto kth = values.end() - static_cast<std::ptrdiff_t>(n_top);
    std::nth_element(values.begin(), kth, values.end());
    return *kth;
  }
}

// He et al.: among the brightest dark-channel pixels, the input pixel of highest intensity.
template <typename T>
std::array<double, 3> airlight_of(const cv::Mat& src, int colour, const cv::Mat& dark, T level) {
  constexpr int kBlock = 64;
  const int step = src.channels();
  double best = std::numeric_limits<double>::lowest();
  const T* best_pixel = nullptr;
  for (int r = 0; r < src.rows; ++r) {
    const T* p = src.ptr<T>(r);
    const T* d = dark.ptr<T>(r);
    for (int c = 0; c < src.cols; ++c) {
      if (c % kBlock == 0) {  // skip blocks without a candidate (the max vectorises)
        const int end = std::min(src.cols, c + kBlock);
        T block_max = d[c];
        for (int b = c + 1; b < end; ++b) block_max = std::max(block_max, d[b]);
        if (block_max < level) {
          c = end - 1;
          continue;
        }
      }
      if (d[c] < level) continue;
      const T* px = p + static_cast<std::ptrdiff_t>(c) * step;
      double sum = 0.0;
      for (int k = 0; k < colour; ++k) sum += static_cast<double>(px[k]);
      if (sum > best) {
        best = sum;
        best_pixel = px;
      }
    }
  }
  std::array<double, 3> A{0.0, 0.0, 0.0};
  for (int k = 0; k < 3; ++k) A[static_cast<std::size_t>(k)] = best_pixel[colour == 1 ? 0 : k];
  return A;
}

// Sum of ω·dark(I/A) over U (eq. 15), each term clamped to [0, 1] so that t̃ ∈ [0, 1];
// n_at(row, col) gives ω·dark(I/A) at a pixel.
template <typename At>
double sum_over_grid(int rows, int cols, int stride, const At& n_at, std::size_t& count) {
  const int r0 = stride / 2 < rows ? stride / 2 : 0;
  const int c0 = stride / 2 < cols ? stride / 2 : 0;
  double sum = 0.0;
  count = 0;
  for (int r = r0; r < rows; r += stride) {
    for (int c = c0; c < cols; c += stride, ++count) sum += std::clamp(n_at(r, c), 0.0, 1.0);
  }
  return sum;
}

// 1 − mean over U of ω·dark(I/A) (eq. 15). ω·I_c/A_c is clamped at 1 (t̃ = 0) before the min
// filter: the min over a patch commutes with any non-decreasing map, so clamping first changes
// nothing and lets 8-bit input stay in 16 bits (1 = 65535). A channel with A_c below the floor is
// left out of the min over channels.
template <typename T>
double mean_transmittance(const std::vector<cv::Mat>& planes, const cv::Mat& dark,
                          const std::array<double, 3>& A, double floor, double omega,
                          const cv::Mat& kernel, int stride, Workspace& ws, std::size_t& count) {
  constexpr bool k8U = std::is_same_v<T, std::uint8_t>;
  constexpr double kOne = k8U ? 65535.0 : 1.0;
  const int rows = dark.rows, cols = dark.cols;
  bool same = true;  // every channel used, all with the same A: dark(I/A) = dark(I)/A
  for (std::size_t k = 0; k < planes.size(); ++k) same = same && A[k] >= floor && A[k] == A[0];

  double sum = 0.0;
  if (same) {  // no second filter; only the samples are mapped
    if constexpr (k8U) {
      std::array<double, 256> lut{};
      for (std::size_t v = 0; v < 256; ++v) {
        lut[v] = std::min(omega * static_cast<double>(v) / A[0], 1.0);
      }
      sum = sum_over_grid(
          rows, cols, stride, [&](int r, int c) { return lut[dark.ptr<std::uint8_t>(r)[c]]; },
          count);
    } else {
      sum = sum_over_grid(
          rows, cols, stride,
          [&](int r, int c) { return omega * static_cast<double>(dark.ptr<float>(r)[c]) / A[0]; },
          count);
    }
  } else {
    // n = min_c min(ω·I_c/A_c, 1): convertTo scales and saturates at 65535 (8-bit input) in SIMD.
    cv::Mat& n = ws.n;
    bool first = true;
    for (std::size_t k = 0; k < planes.size(); ++k) {
      if (A[k] < floor) continue;
      planes[k].convertTo(first ? n : ws.scaled, k8U ? CV_16U : CV_32F, kOne * omega / A[k]);
      if (!first) cv::min(n, ws.scaled, n);
      first = false;
    }
    if constexpr (!k8U) cv::min(n, 1.0, n);
    cv::erode(n, n, kernel);
    sum = sum_over_grid(
        rows, cols, stride,
        [&](int r, int c) {
          if constexpr (k8U) {
            return n.ptr<std::uint16_t>(r)[c] / kOne;
          } else {
            return static_cast<double>(n.ptr<float>(r)[c]);
          }
        },
        count);
  }
  return 1.0 - sum / static_cast<double>(count);
}

// 1 − mean over U of ω·min(d/A_loc, 1) with a spatially varying airlight (lamp-lit smoke: the
// light sources ride on the robot, so the veil is brightest near the lamp's axis and darker
// towards the image edges; a single A makes the darker veil read as transmittance ≈ 1 − ω·0.5).
// d = dark(I/A) with the global A (≤ 1 at the airlight pixel), sampled on U; A_loc is the
// largest d within a square window of `window` px (max filter on the grid), floored at
// `floor_fraction` of the global airlight so that a clear but dark region (small d everywhere)
// keeps its high transmittance. With a smooth A_loc, dark(I/A_loc) ≈ dark(I)/A_loc.
double mean_transmittance_local(const std::vector<cv::Mat>& planes, const std::array<double, 3>& A,
                                double floor, double omega, const cv::Mat& kernel, int stride,
                                int window, double floor_fraction, Workspace& ws,
                                std::size_t& count) {
  cv::Mat& n = ws.n;
  bool first = true;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (A[k] < floor) continue;
    planes[k].convertTo(first ? n : ws.scaled, CV_32F, 1.0 / A[k]);
    if (!first) cv::min(n, ws.scaled, n);
    first = false;
  }
  cv::min(n, 1.0, n);
  cv::erode(n, n, kernel);
  const int r0 = stride / 2 < n.rows ? stride / 2 : 0;
  const int c0 = stride / 2 < n.cols ? stride / 2 : 0;
  const int grid_rows = (n.rows - r0 + stride - 1) / stride;
  const int grid_cols = (n.cols - c0 + stride - 1) / stride;
  cv::Mat& d = ws.grid;
  d.create(grid_rows, grid_cols, CV_32F);
  for (int r = 0; r < grid_rows; ++r) {
    const float* src = n.ptr<float>(r0 + r * stride);
    float* dst = d.ptr<float>(r);
    for (int c = 0; c < grid_cols; ++c) dst[c] = src[c0 + c * stride];
  }
  const int w = std::max(1, (window / stride) | 1);
  cv::Mat& a_loc = ws.grid_airlight;
  cv::dilate(d, a_loc, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(w, w)));
  cv::max(a_loc, floor_fraction, a_loc);
  double sum = 0.0;
  for (int r = 0; r < grid_rows; ++r) {
    const float* dr = d.ptr<float>(r);
    const float* ar = a_loc.ptr<float>(r);
    for (int c = 0; c < grid_cols; ++c) {
      sum += std::clamp(omega * static_cast<double>(dr[c]) / static_cast<double>(ar[c]), 0.0, 1.0);
    }
  }
  count = static_cast<std::size_t>(grid_rows) * static_cast<std::size_t>(grid_cols);
  return 1.0 - sum / static_cast<double>(count);
}

// The detector on a CV_8U or CV_32F image (full scale 255 or 1), colour = 1 or 3 channels used.
template <typename T>
VisualDegeneracyResult run(const cv::Mat& src, int colour, double full_scale, double to_input,
                           const VisualDegeneracyConfig& config) {
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(config.patch_size, config.patch_size));
  Workspace& ws = workspace();
  std::vector<cv::Mat> mono;  // a mono image is its own plane and min over channels
  if (colour == 1 && src.channels() == 1) mono.push_back(src);
  if (mono.empty()) {
    cv::split(src, ws.planes);  // SIMD de-interleave
    ws.planes.resize(3);
    cv::min(ws.planes[0], ws.planes[1], ws.m);
    cv::min(ws.m, ws.planes[2], ws.m);
  }
  const std::vector<cv::Mat>& planes = mono.empty() ? ws.planes : mono;
  const cv::Mat& m = mono.empty() ? ws.m : src;  // min_c I_c
  cv::Mat& dark = ws.dark;
  cv::erode(m, dark, kernel);  // dark(I): min filter over Ω (border pixels ignored)

  const std::size_t pixels = src.total();
  const auto n_top = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::ceil(config.airlight_fraction * static_cast<double>(pixels))),
      1, pixels);
  const std::array<double, 3> A =
      airlight_of<T>(src, colour, dark, candidate_level<T>(dark, n_top));

  VisualDegeneracyResult r;
  r.threshold = config.threshold;
  r.channels = colour;
  for (std::size_t k = 0; k < 3; ++k) r.airlight[k] = A[k] * to_input;

  const double floor = config.min_airlight * full_scale;
  const double a_max = std::max(A[0], std::max(A[1], A[2]));
  if (a_max < floor) {
    r.reason = describe("black frame: airlight ", a_max * to_input, " below min_airlight ",
                        floor * to_input);
    return r;
  }
  const Range range = range_of<T>(m, static_cast<T>(full_scale));
  const double saturated = static_cast<double>(range.saturated) / static_cast<double>(pixels);
  if (saturated > config.max_saturated_fraction) {
    r.reason = describe("saturated frame: ", saturated, " of the pixels clipped, above ",
                        "max_saturated_fraction ", config.max_saturated_fraction);
    return r;
  }
  if (range.hi - range.lo < config.min_contrast * full_scale) {
    r.reason = describe("no contrast: min-channel range ", (range.hi - range.lo) * to_input,
                        " below min_contrast ", config.min_contrast * full_scale * to_input);
    return r;
  }

  if (config.airlight_window_fraction > 0.0) {
    const int window = static_cast<int>(
        std::lround(config.airlight_window_fraction * std::min(src.rows, src.cols)));
    r.observability =
        mean_transmittance_local(planes, A, floor, config.omega, kernel, config.sample_stride,
                                 window, config.local_airlight_floor, ws, r.samples);
  } else {
    r.observability = mean_transmittance<T>(planes, dark, A, floor, config.omega, kernel,
                                            config.sample_stride, ws, r.samples);  // eq. (15)
  }
  r.degenerate = r.observability <= config.threshold;  // eq. (17)
  r.valid = true;
  return r;
}

}  // namespace

VisualDegeneracyResult evaluate_visual_degeneracy(const cv::Mat& image,
                                                  const VisualDegeneracyConfig& config) {
  config.validate();
  if (image.empty()) return no_reading(config, "empty image");
  if (image.dims != 2)
    return no_reading(config, describe("image has ", image.dims, " dims, not 2"));
  const int channels = image.channels();
  if (channels != 1 && channels != 3 && channels != 4) {
    return no_reading(config, describe("unsupported channel count ", channels, " (1, 3 or 4)"));
  }
  const int colour = channels == 1 ? 1 : 3;
  try {  // OpenCV reports allocation failures as exceptions: a frame without a reading, no throw
    switch (image.depth()) {
      case CV_8U:
        return run<std::uint8_t>(image, colour, 255.0, 1.0, config);
      case CV_16U: {
        cv::Mat& f = workspace().converted;
        image.convertTo(f, CV_MAKETYPE(CV_32F, channels), 1.0 / 65535.0);
        return run<float>(f, colour, 1.0, 65535.0, config);
      }
      case CV_32F:
        if (!cv::checkRange(image, true)) return no_reading(config, "non-finite pixel values");
        return run<float>(image, colour, 1.0, 1.0, config);
      default:
        return no_reading(
            config, describe("unsupported depth ", image.depth(), " (CV_8U, CV_16U or CV_32F)"));
    }
  } catch (const cv::Exception& e) {
    return no_reading(config, describe("OpenCV error: ", e.what()));
  }
}

VisualDegeneracyResult evaluate_visual_degeneracy(const Image& image,
                                                  const VisualDegeneracyConfig& config) {
  config.validate();
  int type = 0;
  switch (image.format) {
    case PixelFormat::kMono8:
      type = CV_8UC1;
      break;
    case PixelFormat::kRgb8:
    case PixelFormat::kBgr8:
      type = CV_8UC3;
      break;
    default:
      return no_reading(config,
                        describe("unsupported pixel format ", static_cast<int>(image.format)));
  }
  if (image.width <= 0 || image.height <= 0 || image.data.empty()) {
    return no_reading(config, describe("empty image (", image.width, "x", image.height, ", ",
                                       image.data.size(), " bytes)"));
  }
  if (!image.valid()) {
    return no_reading(
        config, describe("data size ", image.data.size(), " does not match width*height*bpp = ",
                         image.step() * static_cast<std::size_t>(image.height)));
  }
  // A header over the caller's bytes, read only: no copy.
  const cv::Mat view(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()),
                     image.step());
  return evaluate_visual_degeneracy(view, config);
}

}  // namespace fire_livwo
