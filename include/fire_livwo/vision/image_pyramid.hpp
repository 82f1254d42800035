#pragma once
/// @file Float grey images, their pyramid and bilinear sampling (paper §V-A-3; FAST-LIVO2 runs
/// its patches coarse to fine over 3–4 levels).
///
/// Level 0 is the camera image converted to float grey levels (0–255, no rounding; rgb8/bgr8
/// through OpenCV's BT.601 weights); level l + 1 is cv::pyrDown of level l (5×5 Gaussian, then the
/// even rows and columns), so a level-0 pixel uv sits at uv / 2^l on level l. Pixel centres are at
/// integer coordinates (OpenCV). The pyramid is built in a compiled source (OpenCV stays out of
/// this header); sampling is here, templated on the scalar so the photometric factor's residual
/// runs on ceres::Jet.
///
/// Bilinear sampling at s = (u, v): with x0 = ⌊u⌋, a = u − x0 (likewise y0, b),
///   I(s) = (1−b)[(1−a) I00 + a I10] + b[(1−a) I01 + a I11],
///   ∂I/∂u = (1−b)(I10 − I00) + b(I11 − I01),   ∂I/∂v = (1−a)(I01 − I00) + a(I11 − I10),
/// the exact derivative of the interpolant (what autodiff of the same formula gives), not a
/// central difference of neighbouring pixels as in FAST-LIVO2. The cell indices are clamped into
/// the image, so a sample outside it never reads outside the buffer (its value extrapolates the
/// edge cell, meaningless but finite); callers test PinholeCamera::in_image() first.

#include <fire_livwo/sensors/image.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace fire_livwo {

namespace detail {
/// The value part of a scalar: itself for arithmetic types, `.a` for ceres::Jet (without
/// including Ceres here).
template <typename T>
double scalar_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;
  }
}
}  // namespace detail

/// A non-owning view of a row-major float grey image (valid while its GreyImage lives).
struct GreyImageView {
  const float* data = nullptr;  ///< first pixel
  int width = 0;                ///< columns
  int height = 0;               ///< rows
  std::ptrdiff_t stride = 0;    ///< floats per row

  /// Pixel (row, col), no bounds check.
  [[nodiscard]] float at(int row, int col) const {
    return data[static_cast<std::ptrdiff_t>(row) * stride + col];
  }
  /// True when the view has at least 2×2 pixels (what bilinear sampling needs).
  [[nodiscard]] bool samplable() const { return data != nullptr && width >= 2 && height >= 2; }
};

/// A row-major float grey image owning its pixels.
struct GreyImage {
  int width = 0;              ///< columns
  int height = 0;             ///< rows
  std::vector<float> pixels;  ///< height·width grey levels

  GreyImage() = default;
  /// An image of the given size filled with `value`.
  GreyImage(int w, int h, float value = 0.0f)
      : width(w),
        height(h),
        pixels(static_cast<std::size_t>(std::max(w, 0)) * static_cast<std::size_t>(std::max(h, 0)),
               value) {}
  /// Pixel (row, col), no bounds check.
  [[nodiscard]] float& at(int row, int col) {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(col)];
  }
  /// Pixel (row, col), no bounds check.
  [[nodiscard]] float at(int row, int col) const {
    return pixels[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                  static_cast<std::size_t>(col)];
  }
  /// A view of the pixels.
  [[nodiscard]] GreyImageView view() const {
    return GreyImageView{pixels.data(), width, height, width};
  }
};

/// The levels of an image pyramid with the frame's stamp and exposure.
struct ImagePyramid {
  std::vector<GreyImage> levels;  ///< level 0 = full resolution
  double t = 0.0;                 ///< stamp of the image [s]
  double exposure_s = 0.0;        ///< exposure time of the image [s] (0: unknown)

  /// Number of levels.
  [[nodiscard]] int num_levels() const { return static_cast<int>(levels.size()); }
  /// A view of level l (0 ≤ l < num_levels()).
  [[nodiscard]] GreyImageView level(int l) const {
    return levels[static_cast<std::size_t>(l)].view();
  }
};

/// What build_image_pyramid() checks and builds.
struct PyramidOptions {
  int levels = 3;           ///< levels to build (≥ 1; FAST-LIVO2: 3–4)
  int expected_width = 0;   ///< required image width (the calibration's), 0: any
  int expected_height = 0;  ///< required image height, 0: any
};

/// A pyramid, or no pyramid and the reason (bad input never throws and never crashes).
struct PyramidResult {
  ImagePyramid pyramid;  ///< valid when ok
  bool ok = false;       ///< false: `reason` says why
  std::string reason;    ///< empty when ok
};

/// Grey pyramid of a camera image (mono8, rgb8, bgr8). Fails with a reason on an empty or
/// inconsistent buffer, an unknown format, a size other than the expected one, invalid options or
/// an image too small for the requested levels (the coarsest level must keep ≥ 8×8 pixels).
PyramidResult build_image_pyramid(const Image& image, const PyramidOptions& options = {});

/// Pyramid over a float grey level 0 (rendered or already converted images), same checks.
PyramidResult build_image_pyramid(GreyImage level0, const PyramidOptions& options = {});

/// build_image_pyramid() into an existing pyramid, reusing its buffers (no allocation per frame
/// once the size is stable: on a 2-core VM fresh 1.3 MB buffers cost more in page faults than
/// the filtering). Returns false with `reason` on bad input; the pyramid is then unspecified.
bool rebuild_image_pyramid(const Image& image, const PyramidOptions& options, ImagePyramid& pyramid,
                           std::string* reason = nullptr);

/// Bilinear sample of `img` at (u, v) on any scalar (see the file comment); img.samplable().
template <typename T>
T sample_bilinear(const GreyImageView& img, const T& u, const T& v) {
  const int x0 = std::clamp(static_cast<int>(std::floor(detail::scalar_of(u))), 0, img.width - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(detail::scalar_of(v))), 0, img.height - 2);
  const T a = u - T(static_cast<double>(x0));
  const T b = v - T(static_cast<double>(y0));
  const float* p = img.data + static_cast<std::ptrdiff_t>(y0) * img.stride + x0;
  const double i00 = p[0], i10 = p[1], i01 = p[img.stride], i11 = p[img.stride + 1];
  return (T(1.0) - b) * ((T(1.0) - a) * T(i00) + a * T(i10)) +
         b * ((T(1.0) - a) * T(i01) + a * T(i11));
}

/// Bilinear sample at (u, v) and its exact gradient (∂I/∂u, ∂I/∂v); img.samplable().
inline double sample_bilinear(const GreyImageView& img, double u, double v,
                              Eigen::Vector2d* gradient) {
  const int x0 = std::clamp(static_cast<int>(std::floor(u)), 0, img.width - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(v)), 0, img.height - 2);
  const double a = u - x0, b = v - y0;
  const float* p = img.data + static_cast<std::ptrdiff_t>(y0) * img.stride + x0;
  const double i00 = p[0], i10 = p[1], i01 = p[img.stride], i11 = p[img.stride + 1];
  const double top = i00 + a * (i10 - i00);
  const double bottom = i01 + a * (i11 - i01);
  if (gradient != nullptr) {
    gradient->x() = (1.0 - b) * (i10 - i00) + b * (i11 - i01);
    gradient->y() = bottom - top;
  }
  return top + b * (bottom - top);
}

}  // namespace fire_livwo
