// Grey pyramid through OpenCV (cvtColor on float, pyrDown); see image_pyramid.hpp.
#include <fire_livwo/vision/image_pyramid.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <string>
#include <utility>

namespace fire_livwo {
namespace {

// The coarsest level keeps at least one 8×8 patch.
constexpr int kMinLevelSize = 8;

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

PyramidResult fail(std::string reason) {
  PyramidResult r;
  r.reason = std::move(reason);
  return r;
}

// Checks options against a level-0 size; empty string when fine.
std::string check_size(int w, int h, const PyramidOptions& o) {
  if (o.levels < 1 || o.levels > 16) {
    return "pyramid levels must be in [1, 16], got " + std::to_string(o.levels);
  }
  if ((o.expected_width > 0 && w != o.expected_width) ||
      (o.expected_height > 0 && h != o.expected_height)) {
    return "image is " + size_text(w, h) + ", the camera expects " +
           size_text(o.expected_width, o.expected_height);
  }
  int lw = w, lh = h;
  for (int l = 1; l < o.levels; ++l) {
    lw = (lw + 1) / 2;
    lh = (lh + 1) / 2;
  }
  if (lw < kMinLevelSize || lh < kMinLevelSize) {
    return "image " + size_text(w, h) + " is too small for " + std::to_string(o.levels) +
           " pyramid levels (coarsest " + size_text(lw, lh) + " < 8x8)";
  }
  return {};
}

GreyImage to_grey(const cv::Mat& m) {
  GreyImage g(m.cols, m.rows);
  for (int r = 0; r < m.rows; ++r) {
    std::memcpy(&g.at(r, 0), m.ptr<float>(r), static_cast<std::size_t>(m.cols) * sizeof(float));
  }
  return g;
}

PyramidResult build_levels(cv::Mat level0, const PyramidOptions& o, double t, double exposure) {
  PyramidResult out;
  out.pyramid.t = t;
  out.pyramid.exposure_s = exposure;
  out.pyramid.levels.reserve(static_cast<std::size_t>(o.levels));
  cv::Mat current = std::move(level0);
  for (int l = 0; l < o.levels; ++l) {
    if (l > 0) {
      cv::Mat next;
      cv::pyrDown(current, next);  // ⌈n/2⌉ per axis, even pixels of the blurred level
      current = next;
    }
    out.pyramid.levels.push_back(to_grey(current));
  }
  out.ok = true;
  return out;
}

}  // namespace

PyramidResult build_image_pyramid(const Image& image, const PyramidOptions& options) {
  if (image.width <= 0 || image.height <= 0) {
    return fail("image has no pixels (" + size_text(image.width, image.height) + ")");
  }
  if (image.format != PixelFormat::kMono8 && image.format != PixelFormat::kRgb8 &&
      image.format != PixelFormat::kBgr8) {
    return fail("unknown pixel format " + std::to_string(static_cast<int>(image.format)));
  }
  if (!image.valid()) {
    return fail("image buffer holds " + std::to_string(image.data.size()) + " bytes, " +
                size_text(image.width, image.height) + " at " +
                std::to_string(bytes_per_pixel(image.format)) + " byte(s) per pixel needs " +
                std::to_string(image.step() * static_cast<std::size_t>(image.height)));
  }
  if (std::string e = check_size(image.width, image.height, options); !e.empty()) {
    return fail(std::move(e));
  }
  const int type = image.format == PixelFormat::kMono8 ? CV_8UC1 : CV_8UC3;
  // cv::Mat does not write through a const buffer here: it is only read (convertTo).
  const cv::Mat raw(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()),
                    image.step());
  cv::Mat f;
  raw.convertTo(f, type == CV_8UC1 ? CV_32FC1 : CV_32FC3);
  if (image.format != PixelFormat::kMono8) {
    cv::Mat grey;
    cv::cvtColor(f, grey,
                 image.format == PixelFormat::kRgb8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
    f = grey;
  }
  return build_levels(f, options, image.t, image.exposure_s);
}

PyramidResult build_image_pyramid(GreyImage level0, const PyramidOptions& options) {
  if (level0.width <= 0 || level0.height <= 0) {
    return fail("image has no pixels (" + size_text(level0.width, level0.height) + ")");
  }
  if (level0.pixels.size() !=
      static_cast<std::size_t>(level0.width) * static_cast<std::size_t>(level0.height)) {
    return fail("grey buffer holds " + std::to_string(level0.pixels.size()) + " pixels, " +
                size_text(level0.width, level0.height) + " needs " +
                std::to_string(static_cast<std::size_t>(level0.width) *
                               static_cast<std::size_t>(level0.height)));
  }
  if (std::string e = check_size(level0.width, level0.height, options); !e.empty()) {
    return fail(std::move(e));
  }
  const cv::Mat f(level0.height, level0.width, CV_32FC1, level0.pixels.data());
  return build_levels(f.clone(), options, 0.0, 0.0);
}

}  // namespace fire_livwo
