// Image pyramid and bilinear sampling: levels equal cv::pyrDown of the float grey image, the
// level-l coordinate of a level-0 pixel is uv / 2^l, colour formats convert to the same grey,
// bad input gives a reason instead of a crash, and the sampler's value and gradient are exact on
// a bilinear ramp and equal Ceres Jets.
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace fl = fire_livwo;

namespace {

fl::Image noise_image(int w, int h, fl::PixelFormat f, unsigned seed) {
  fl::Image img;
  img.width = w;
  img.height = h;
  img.format = f;
  img.t = 1.5;
  img.exposure_s = 0.004;
  img.data.resize(img.step() * static_cast<std::size_t>(h));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, 255);
  for (auto& b : img.data) b = static_cast<std::uint8_t>(d(rng));
  return img;
}

// Level-l centroid of a bright Gaussian blob (sub-pixel).
fl::Vec2d centroid(const fl::GreyImage& g) {
  double s = 0, su = 0, sv = 0;
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const double w = g.at(r, c);
      s += w;
      su += w * c;
      sv += w * r;
    }
  }
  return {su / s, sv / s};
}

}  // namespace

TEST(ImagePyramid, LevelsAreCvPyrDownOfTheGreyImage) {
  const fl::Image img = noise_image(321, 241, fl::PixelFormat::kMono8, 1);
  const fl::PyramidResult res = fl::build_image_pyramid(img, {3, 321, 241});
  ASSERT_TRUE(res.ok) << res.reason;
  ASSERT_EQ(res.pyramid.num_levels(), 3);
  EXPECT_EQ(res.pyramid.t, 1.5);
  EXPECT_EQ(res.pyramid.exposure_s, 0.004);
  cv::Mat m(241, 321, CV_8UC1, const_cast<std::uint8_t*>(img.data.data()));
  cv::Mat f;
  m.convertTo(f, CV_32F);
  const int sizes[3][2] = {{321, 241}, {161, 121}, {81, 61}};
  for (int l = 0; l < 3; ++l) {
    if (l > 0) {
      cv::Mat n;
      cv::pyrDown(f, n);
      f = n;
    }
    const fl::GreyImage& g = res.pyramid.levels[static_cast<std::size_t>(l)];
    ASSERT_EQ(g.width, sizes[l][0]);
    ASSERT_EQ(g.height, sizes[l][1]);
    double worst = 0.0;
    for (int r = 0; r < g.height; ++r) {
      for (int c = 0; c < g.width; ++c) {
        worst = std::max(worst, std::abs(double(g.at(r, c)) - f.at<float>(r, c)));
      }
    }
    EXPECT_EQ(worst, 0.0) << "level " << l;
  }
}

TEST(ImagePyramid, LevelCoordinatesAreLevelZeroOverTwoToTheL) {
  // A Gaussian blob at level-0 (100.3, 61.7) sits at (50.15, 30.85) on level 1 and at
  // (25.075, 15.425) on level 2: the convention PinholeCamera::in_image and the factor use.
  fl::GreyImage g(256, 192);
  const fl::Vec2d c0(100.3, 61.7);
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) {
      const double d2 = (fl::Vec2d(c, r) - c0).squaredNorm();
      g.at(r, c) = static_cast<float>(200.0 * std::exp(-d2 / (2.0 * 6.0 * 6.0)));
    }
  }
  const fl::PyramidResult res = fl::build_image_pyramid(g, {3, 0, 0});
  ASSERT_TRUE(res.ok) << res.reason;
  for (int l = 0; l < 3; ++l) {
    const fl::Vec2d expect = c0 * std::ldexp(1.0, -l);
    EXPECT_LT((centroid(res.pyramid.levels[static_cast<std::size_t>(l)]) - expect).norm(), 0.01)
        << "level " << l;
  }
}

TEST(ImagePyramid, ColourFormatsGiveTheSameGrey) {
  const fl::Image rgb = noise_image(64, 48, fl::PixelFormat::kRgb8, 2);
  fl::Image bgr = rgb;
  bgr.format = fl::PixelFormat::kBgr8;
  for (std::size_t i = 0; i < bgr.data.size(); i += 3) std::swap(bgr.data[i], bgr.data[i + 2]);
  const fl::PyramidResult a = fl::build_image_pyramid(rgb, {2, 64, 48});
  const fl::PyramidResult b = fl::build_image_pyramid(bgr, {2, 64, 48});
  ASSERT_TRUE(a.ok && b.ok) << a.reason << b.reason;
  for (std::size_t i = 0; i < a.pyramid.levels[1].pixels.size(); ++i) {
    ASSERT_NEAR(a.pyramid.levels[1].pixels[i], b.pyramid.levels[1].pixels[i], 1e-3);
  }
  // BT.601 weights on pixel (0, 0).
  const double expect = 0.299 * rgb.data[0] + 0.587 * rgb.data[1] + 0.114 * rgb.data[2];
  EXPECT_NEAR(a.pyramid.levels[0].at(0, 0), expect, 1e-3);
}

TEST(ImagePyramid, BadInputGivesAReasonNotACrash) {
  const auto reason = [](const fl::PyramidResult& r) { return r.ok ? std::string() : r.reason; };
  fl::Image img = noise_image(64, 48, fl::PixelFormat::kMono8, 3);
  EXPECT_NE(reason(fl::build_image_pyramid(img, {3, 640, 512})).find("expects 640x512"),
            std::string::npos);
  fl::Image short_buf = img;
  short_buf.data.resize(100);
  EXPECT_NE(reason(fl::build_image_pyramid(short_buf, {})).find("100 bytes"), std::string::npos);
  fl::Image rgb_claims = img;  // mono bytes labelled rgb8: a third of what rgb8 needs
  rgb_claims.format = fl::PixelFormat::kRgb8;
  EXPECT_NE(reason(fl::build_image_pyramid(rgb_claims, {})).find("needs"), std::string::npos);
  fl::Image bad_format = img;
  bad_format.format = static_cast<fl::PixelFormat>(7);
  EXPECT_NE(reason(fl::build_image_pyramid(bad_format, {})).find("format"), std::string::npos);
  EXPECT_NE(reason(fl::build_image_pyramid(fl::Image{}, {})).find("no pixels"), std::string::npos);
  EXPECT_NE(reason(fl::build_image_pyramid(img, {5, 0, 0})).find("too small"), std::string::npos);
  EXPECT_NE(reason(fl::build_image_pyramid(img, {0, 0, 0})).find("levels"), std::string::npos);
  fl::GreyImage g(10, 10);
  g.pixels.pop_back();
  EXPECT_NE(reason(fl::build_image_pyramid(g, {1, 0, 0})).find("needs 100"), std::string::npos);
  EXPECT_TRUE(fl::build_image_pyramid(img, {3, 64, 48}).ok);
}

TEST(BilinearSample, ExactOnABilinearSurfaceAndEqualToJets) {
  // I = 3 + 2u − 0.5v + 0.25uv is its own bilinear interpolant.
  fl::GreyImage g(20, 15);
  const auto f = [](double u, double v) { return 3.0 + 2.0 * u - 0.5 * v + 0.25 * u * v; };
  for (int r = 0; r < g.height; ++r) {
    for (int c = 0; c < g.width; ++c) g.at(r, c) = static_cast<float>(f(c, r));
  }
  using Jet = ceres::Jet<double, 2>;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> du(0.0, 19.0), dv(0.0, 14.0);
  for (int i = 0; i < 200; ++i) {
    const double u = du(rng), v = dv(rng);
    Eigen::Vector2d grad;
    const double I = fl::sample_bilinear(g.view(), u, v, &grad);
    EXPECT_NEAR(I, f(u, v), 1e-9);
    EXPECT_NEAR(grad.x(), 2.0 + 0.25 * v, 1e-9);
    EXPECT_NEAR(grad.y(), -0.5 + 0.25 * u, 1e-9);
    const Jet Ij = fl::sample_bilinear<Jet>(g.view(), Jet(u, 0), Jet(v, 1));
    EXPECT_NEAR(Ij.a, I, 1e-12);
    EXPECT_NEAR(Ij.v(0), grad.x(), 1e-12);
    EXPECT_NEAR(Ij.v(1), grad.y(), 1e-12);
  }
  // The last row and column are reachable (x0 clamps to w − 2), and far outside stays in the
  // buffer.
  EXPECT_NEAR(fl::sample_bilinear(g.view(), 19.0, 14.0, nullptr), f(19, 14), 1e-9);
  EXPECT_NEAR(fl::sample_bilinear(g.view(), 0.0, 0.0, nullptr), f(0, 0), 1e-9);
  EXPECT_TRUE(std::isfinite(fl::sample_bilinear(g.view(), -1e6, 1e6, nullptr)));
}

TEST(ImagePyramid, RebuildReusesBuffersAndEqualsBuild) {
  // Frame after frame into the same pyramid: same pixels as a fresh build, no reallocation once
  // the size is stable, and a bad frame in between only returns its reason.
  fl::ImagePyramid p;
  std::string reason;
  for (unsigned seed = 10; seed < 13; ++seed) {
    const fl::Image img = noise_image(96, 64, fl::PixelFormat::kBgr8, seed);
    ASSERT_TRUE(fl::rebuild_image_pyramid(img, {3, 96, 64}, p, &reason)) << reason;
    const float* level2 = p.levels[2].pixels.data();
    ASSERT_TRUE(fl::rebuild_image_pyramid(img, {3, 96, 64}, p, &reason)) << reason;
    EXPECT_EQ(p.levels[2].pixels.data(), level2);
    const fl::PyramidResult fresh = fl::build_image_pyramid(img, {3, 96, 64});
    ASSERT_TRUE(fresh.ok);
    for (int l = 0; l < 3; ++l) {
      EXPECT_EQ(p.levels[static_cast<std::size_t>(l)].pixels,
                fresh.pyramid.levels[static_cast<std::size_t>(l)].pixels);
    }
    fl::Image bad = img;
    bad.width = 95;
    EXPECT_FALSE(fl::rebuild_image_pyramid(bad, {3, 96, 64}, p, &reason));
    EXPECT_NE(reason.find("buffer"), std::string::npos) << reason;
  }
}
