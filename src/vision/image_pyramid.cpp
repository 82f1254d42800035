// Grey pyramid through OpenCV (cvtColor on float, pyrDown); see image_pyramid.hpp.
#include <fire_livwo/vision/image_pyramid.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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

// A cv::Mat header over a GreyImage's pixels, sized w×h (the buffer is resized, reused when big
// enough): OpenCV writes straight into the pyramid, no copy and no allocation per frame.
cv::Mat header(GreyImage& g, int w, int h) {
  g.width = w;
  g.height = h;
  g.pixels.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  return cv::Mat(h, w, CV_32FC1, g.pixels.data());
}

// Levels 1.. of a pyramid whose level 0 is filled.
void fill_levels(ImagePyramid& p, int levels) {
  for (int l = 1; l < levels; ++l) {
    GreyImage& src = p.levels[static_cast<std::size_t>(l - 1)];
    const cv::Mat s(src.height, src.width, CV_32FC1, src.pixels.data());
    cv::Mat d =
        header(p.levels[static_cast<std::size_t>(l)], (src.width + 1) / 2, (src.height + 1) / 2);
    cv::pyrDown(s, d, d.size());  // even pixels of the blurred level
  }
}

// Checks an Image; empty string when it can be converted.
std::string check_image(const Image& image, const PyramidOptions& options) {
  if (image.width <= 0 || image.height <= 0) {
    return "image has no pixels (" + size_text(image.width, image.height) + ")";
  }
  if (image.format != PixelFormat::kMono8 && image.format != PixelFormat::kRgb8 &&
      image.format != PixelFormat::kBgr8) {
    return "unknown pixel format " + std::to_string(static_cast<int>(image.format));
  }
  if (!image.valid()) {
    return "image buffer holds " + std::to_string(image.data.size()) + " bytes, " +
           size_text(image.width, image.height) + " at " +
           std::to_string(bytes_per_pixel(image.format)) + " byte(s) per pixel needs " +
           std::to_string(image.step() * static_cast<std::size_t>(image.height));
  }
  return check_size(image.width, image.height, options);
}

}  // namespace

bool rebuild_image_pyramid(const Image& image, const PyramidOptions& options, ImagePyramid& pyramid,
                           std::string* reason) {
  if (std::string e = check_image(image, options); !e.empty()) {
    if (reason != nullptr) *reason = std::move(e);
    return false;
  }
  pyramid.levels.resize(static_cast<std::size_t>(options.levels));
  pyramid.t = image.t;
  pyramid.exposure_s = image.exposure_s;
  cv::Mat level0 = header(pyramid.levels[0], image.width, image.height);
  const int type = image.format == PixelFormat::kMono8 ? CV_8UC1 : CV_8UC3;
  // Read only (convertTo): cv::Mat has no const-data constructor.
  const cv::Mat raw(image.height, image.width, type, const_cast<std::uint8_t*>(image.data.data()),
                    image.step());
  if (image.format == PixelFormat::kMono8) {
    raw.convertTo(level0, CV_32FC1);
  } else {
    cv::Mat colour;
    raw.convertTo(colour, CV_32FC3);
    cv::cvtColor(colour, level0,
                 image.format == PixelFormat::kRgb8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  }
  fill_levels(pyramid, options.levels);
  if (reason != nullptr) reason->clear();
  return true;
}

PyramidResult build_image_pyramid(const Image& image, const PyramidOptions& options) {
  PyramidResult r;
  r.ok = rebuild_image_pyramid(image, options, r.pyramid, &r.reason);
  if (!r.ok) r.pyramid = ImagePyramid{};
  return r;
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
  PyramidResult r;
  r.pyramid.levels.resize(static_cast<std::size_t>(options.levels));
  r.pyramid.levels[0] = std::move(level0);
  fill_levels(r.pyramid, options.levels);
  r.ok = true;
  return r;
}

}  // namespace fire_livwo
