// The coloured point-cloud map (vision/colour_map.hpp): colours from the pixel each point projects
// to, per cell the mean, occlusion against the scan's depth image, bounds and bad input counted.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include <fire_livwo/vision/colour_map.hpp>

namespace fire_livwo {
namespace {

// A 64×48 camera without distortion, looking along +z of G (T_G_C = identity).
PinholeCamera test_camera() {
  CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  K.fx = K.fy = 50.0;
  K.cx = 31.5;
  K.cy = 23.5;
  return PinholeCamera(K);
}

// Pixel (row, col) holds r = 4·col, g = 5·row, b = 77 (so a colour names its pixel).
Image coded_image(PixelFormat format) {
  Image im;
  im.width = 64;
  im.height = 48;
  im.format = format;
  im.data.resize(im.step() * static_cast<std::size_t>(im.height));
  for (int r = 0; r < im.height; ++r) {
    for (int c = 0; c < im.width; ++c) {
      std::uint8_t* px =
          &im.data[static_cast<std::size_t>(r) * im.step() +
                   static_cast<std::size_t>(c) * (format == PixelFormat::kMono8 ? 1 : 3)];
      const auto red = static_cast<std::uint8_t>(4 * c), green = static_cast<std::uint8_t>(5 * r);
      if (format == PixelFormat::kMono8) {
        px[0] = red;
      } else if (format == PixelFormat::kRgb8) {
        px[0] = red, px[1] = green, px[2] = 77;
      } else {
        px[0] = 77, px[1] = green, px[2] = red;
      }
    }
  }
  return im;
}

// The point at depth z that projects to pixel (row, col).
Vec3d at_pixel(const PinholeCamera& cam, int row, int col, double z) {
  return cam.ray(Vec2d(col, row)) * z;
}

TEST(ColourMap, EachPointTakesTheColourOfItsPixelInEveryFormat) {
  const PinholeCamera cam = test_camera();
  for (const PixelFormat f : {PixelFormat::kRgb8, PixelFormat::kBgr8, PixelFormat::kMono8}) {
    ColourMapConfig c;
    c.cell_m = 0.01;  // one point per cell
    ColourMap map(c);
    const std::vector<Vec3d> pts = {at_pixel(cam, 10, 20, 5.0), at_pixel(cam, 40, 3, 3.0)};
    map.add(pts, coded_image(f), cam, Eigen::Isometry3d::Identity(), nullptr);
    const std::vector<ColouredPoint> out = map.points();
    ASSERT_EQ(out.size(), 2u);
    EXPECT_EQ(out[0].r, 80);
    EXPECT_EQ(out[1].r, 12);
    if (f == PixelFormat::kMono8) {
      EXPECT_EQ(out[0].g, 80);
      EXPECT_EQ(out[0].b, 80);
    } else {
      EXPECT_EQ(out[0].g, 50);
      EXPECT_EQ(out[0].b, 77);
      EXPECT_EQ(out[1].g, 200);
    }
    EXPECT_LT((out[0].p_G.cast<double>() - pts[0]).norm(), 1e-6);
    EXPECT_EQ(map.stats().coloured, 2u);
    EXPECT_EQ(map.stats().images, 1u);
  }
}

TEST(ColourMap, ACellAveragesItsPointsAndTheirColours) {
  const PinholeCamera cam = test_camera();
  ColourMapConfig c;
  c.cell_m = 10.0;  // everything in one cell
  ColourMap map(c);
  const std::vector<Vec3d> pts = {at_pixel(cam, 10, 10, 2.0), at_pixel(cam, 10, 20, 2.0)};
  map.add(pts, coded_image(PixelFormat::kRgb8), cam, Eigen::Isometry3d::Identity(), nullptr);
  const std::vector<ColouredPoint> out = map.points();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].r, 60);  // (40 + 80) / 2
  EXPECT_EQ(out[0].samples, 2u);
  EXPECT_LT((out[0].p_G.cast<double>() - 0.5 * (pts[0] + pts[1])).norm(), 1e-6);
}

TEST(ColourMap, ThePoseMovesThePointsIntoTheCamera) {
  const PinholeCamera cam = test_camera();
  ColourMap map;
  Eigen::Isometry3d T_G_C = Eigen::Isometry3d::Identity();
  T_G_C.translation() = Eigen::Vector3d(100.0, -3.0, 2.0);
  T_G_C.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Vec3d p_G = T_G_C * at_pixel(cam, 30, 50, 4.0);
  map.add({p_G}, coded_image(PixelFormat::kRgb8), cam, T_G_C, nullptr);
  ASSERT_EQ(map.size(), 1u);
  EXPECT_EQ(map.points()[0].r, 200);
  EXPECT_EQ(map.points()[0].g, 150);
}

TEST(ColourMap, OccludedFarAndOutOfViewPointsGetNoColour) {
  const PinholeCamera cam = test_camera();
  ColourMapConfig c;
  c.max_depth_m = 10.0;
  ColourMap map(c);
  GreyImage depth(64, 48, 0.0f);
  depth.at(10, 20) = 2.0f;  // a scan point 2 m away in front of the 6 m one below
  const std::vector<Vec3d> pts = {at_pixel(cam, 10, 20, 6.0),  // occluded
                                  at_pixel(cam, 10, 20, 2.0),  // the occluder itself: visible
                                  Vec3d(0.0, 0.0, -3.0),       // behind
                                  at_pixel(cam, 5, 5, 12.0),   // beyond max_depth_m
                                  Vec3d(50.0, 0.0, 1.0),       // outside the image
                                  Vec3d(std::nan(""), 0.0, 3.0)};
  map.add(pts, coded_image(PixelFormat::kRgb8), cam, Eigen::Isometry3d::Identity(), &depth);
  const ColourMapStats& s = map.stats();
  EXPECT_EQ(s.points, 6u);
  EXPECT_EQ(s.coloured, 1u);
  EXPECT_EQ(s.occluded, 1u);
  EXPECT_EQ(s.not_in_view, 4u);
  EXPECT_EQ(map.size(), 1u);
}

TEST(ColourMap, MaxCellsBoundsTheMemoryAndCountsWhatItRefuses) {
  const PinholeCamera cam = test_camera();
  ColourMapConfig c;
  c.cell_m = 0.01;
  c.max_cells = 2;
  ColourMap map(c);
  std::vector<Vec3d> pts;
  for (int col = 10; col < 20; ++col) pts.push_back(at_pixel(cam, 20, col, 3.0));
  map.add(pts, coded_image(PixelFormat::kRgb8), cam, Eigen::Isometry3d::Identity(), nullptr);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.stats().cells_refused, 8u);
  // Points of the existing cells still add their samples.
  map.add({pts[0]}, coded_image(PixelFormat::kRgb8), cam, Eigen::Isometry3d::Identity(), nullptr);
  EXPECT_EQ(map.points()[0].samples, 2u);
}

TEST(ColourMap, AnImageOfAnotherSizeIsRefusedAndCounted) {
  const PinholeCamera cam = test_camera();
  ColourMap map;
  Image im = coded_image(PixelFormat::kRgb8);
  im.width = 32;  // data no longer matches either
  map.add({at_pixel(cam, 10, 10, 3.0)}, im, cam, Eigen::Isometry3d::Identity(), nullptr);
  EXPECT_EQ(map.stats().images_refused, 1u);
  EXPECT_EQ(map.stats().images, 0u);
  EXPECT_EQ(map.size(), 0u);
}

TEST(ColourMap, ConfigurationErrorsNameTheKey) {
  const auto message = [](const ColourMapConfig& c) {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  ColourMapConfig c;
  c.cell_m = 0.0;
  EXPECT_NE(message(c).find("cell_m"), std::string::npos);
  c = ColourMapConfig{};
  c.max_depth_m = std::nan("");
  EXPECT_NE(message(c).find("max_depth_m"), std::string::npos);
  c = ColourMapConfig{};
  c.image_stride = 0;
  EXPECT_NE(message(c).find("image_stride"), std::string::npos);
  c = ColourMapConfig{};
  c.max_cells = 0;
  EXPECT_NE(message(c).find("max_cells"), std::string::npos);
  EXPECT_THROW(ColourMap{c}, std::invalid_argument);
}

}  // namespace
}  // namespace fire_livwo
