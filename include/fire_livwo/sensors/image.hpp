#pragma once
/// @file A camera image as a plain, OpenCV-free buffer (row-major, tightly packed).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fire_livwo {

/// Pixel layout of an Image.
enum class PixelFormat : std::uint8_t {
  kMono8 = 0,  ///< one byte per pixel (grey)
  kRgb8 = 1,   ///< three bytes per pixel, R G B
  kBgr8 = 2,   ///< three bytes per pixel, B G R (OpenCV's order)
};

/// Bytes per pixel of a format.
inline int bytes_per_pixel(PixelFormat format) { return format == PixelFormat::kMono8 ? 1 : 3; }

/// A stamped image. `data` holds height rows of width·bytes_per_pixel(format) bytes, no padding.
struct Image {
  double t = 0.0;                            ///< mid-exposure stamp [s]
  double exposure_s = 0.0;                   ///< exposure time [s]
  int width = 0;                             ///< columns [px]
  int height = 0;                            ///< rows [px]
  PixelFormat format = PixelFormat::kMono8;  ///< pixel layout
  std::vector<std::uint8_t> data;            ///< pixel bytes

  /// Bytes in one row.
  [[nodiscard]] std::size_t step() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(bytes_per_pixel(format));
  }
  /// True when the buffer size matches width, height and format.
  [[nodiscard]] bool valid() const {
    return width > 0 && height > 0 && data.size() == step() * static_cast<std::size_t>(height);
  }
  /// Grey value of a mono8 pixel (no bounds check).
  [[nodiscard]] std::uint8_t at(int row, int col) const {
    return data[static_cast<std::size_t>(row) * step() + static_cast<std::size_t>(col)];
  }
};

}  // namespace fire_livwo
