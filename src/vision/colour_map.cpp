// The coloured point-cloud map (see colour_map.hpp).
#include <fire_livwo/vision/colour_map.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {

ColourMap::ColourMap(const ColourMapConfig& config) : config_(config) { config_.validate(); }

namespace {

/// The colour of pixel (row, col) as r g b.
Eigen::Vector3f pixel_rgb(const Image& im, int row, int col) {
  const std::size_t at =
      static_cast<std::size_t>(row) * im.step() +
      static_cast<std::size_t>(col) * static_cast<std::size_t>(bytes_per_pixel(im.format));
  const std::uint8_t* px = &im.data[at];
  switch (im.format) {
    case PixelFormat::kRgb8:
      return {static_cast<float>(px[0]), static_cast<float>(px[1]), static_cast<float>(px[2])};
    case PixelFormat::kBgr8:
      return {static_cast<float>(px[2]), static_cast<float>(px[1]), static_cast<float>(px[0])};
    default:
      return Eigen::Vector3f::Constant(static_cast<float>(px[0]));
  }
}

}  // namespace

void ColourMap::add(const std::vector<Vec3d>& points_G, const Image& image,
                    const PinholeCamera& camera, const Eigen::Isometry3d& T_G_C,
                    const GreyImage* depth, const PatchScreenOptions& screen) {
  if (!image.valid() || image.width != camera.width() || image.height != camera.height()) {
    ++stats_.images_refused;
    return;
  }
  ++stats_.images;
  const Eigen::Isometry3d T_C_G = T_G_C.inverse();
  const GreyImageView depth_view =
      depth != nullptr && depth->width == camera.width() && depth->height == camera.height()
          ? depth->view()
          : GreyImageView{};
  for (const Vec3d& p_G : points_G) {
    ++stats_.points;
    const Vec3d p_C = T_C_G * p_G;
    if (!p_C.allFinite() || !PinholeCamera::is_in_front(p_C) || p_C.norm() > config_.max_depth_m) {
      ++stats_.not_in_view;
      continue;
    }
    const Vec2d uv = camera.project(p_C, nullptr);
    if (!camera.in_image(uv, 0.0)) {
      ++stats_.not_in_view;
      continue;
    }
    if (depth_view.data != nullptr &&
        screen_occlusion(depth_view, uv, p_C.z(), screen) != PatchRejection::kNone) {
      ++stats_.occluded;
      continue;
    }
    const VoxelKey key = voxel_key_of(p_G, config_.cell_m);
    const std::uint32_t* at = index_.find(key);
    if (at == nullptr) {
      if (cells_.size() >= static_cast<std::size_t>(config_.max_cells)) {
        ++stats_.cells_refused;
        continue;
      }
      at = index_.try_emplace(key, static_cast<std::uint32_t>(cells_.size())).first;
      cells_.emplace_back();
    }
    Cell& c = cells_[*at];
    c.p_sum += p_G;
    c.rgb_sum += pixel_rgb(image, static_cast<int>(std::lround(uv.y())),
                           static_cast<int>(std::lround(uv.x())));
    ++c.n;
    ++stats_.coloured;
  }
}

std::vector<ColouredPoint> ColourMap::points() const {
  std::vector<ColouredPoint> out;
  out.reserve(cells_.size());
  for (const Cell& c : cells_) {
    const double inv = 1.0 / static_cast<double>(c.n);
    ColouredPoint q;
    q.p_G = (c.p_sum * inv).cast<float>();
    const Eigen::Vector3f rgb = c.rgb_sum * static_cast<float>(inv);
    const auto u8 = [](float v) {
      return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    };
    q.r = u8(rgb.x());
    q.g = u8(rgb.y());
    q.b = u8(rgb.z());
    q.samples = c.n;
    out.push_back(q);
  }
  return out;
}

}  // namespace fire_livwo
