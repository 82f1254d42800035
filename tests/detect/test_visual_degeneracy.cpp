// The visual degeneracy detector (paper §V-C-1, eqs. (13)–(17)) on images hazed with the
// scattering model I = J·t + A·(1 − t), t = exp(−β·d), at known β and per-pixel depth; its input
// paths (fire_livwo::Image, cv::Mat of every supported depth) and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/detect/visual_degeneracy_cv.hpp>

namespace fire_livwo {
namespace {

constexpr int kW = 320;
constexpr int kH = 256;

// A haze-free scene J (channels in [0, 1]) with its depth d [m] and the airlight A (B,G,R).
struct Scene {
  std::string name;
  std::vector<std::array<double, 3>> J;  // row-major, B,G,R
  std::vector<double> depth;             // [m]
  std::array<double, 3> A;               // [0, 1]
};

// Three textures with dark pixels in every 15×15 patch (the prior holds) and three depth layouts.
Scene make_scene(int kind, bool colour, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  s.J.resize(static_cast<std::size_t>(kW * kH));
  s.depth.resize(s.J.size());
  std::vector<double> block(static_cast<std::size_t>((kW / 8 + 1) * (kH / 8 + 1) * 3));
  for (double& b : block) b = 0.1 + 0.9 * u(rng);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      const auto i = static_cast<std::size_t>(r * kW + c);
      for (std::size_t k = 0; k < 3; ++k) {
        double v = 0.0;
        if (kind == 0) {  // per-pixel noise
          v = u(rng);
        } else if (kind == 1) {  // 8×8 blocks with a shadow pixel in every 6×6 cell
          v = block[static_cast<std::size_t>(((r / 8) * (kW / 8 + 1) + c / 8) * 3) + k];
          if (r % 6 == 2 && c % 6 == 3) v = 0.03 * u(rng);
        } else {  // stripes (period 12 px, phase per channel) with mild noise
          v = 0.5 + 0.45 * std::sin(2.0 * M_PI * (c + 3.0 * static_cast<double>(k)) / 12.0) +
              0.05 * (u(rng) - 0.5);
        }
        s.J[i][k] = std::clamp(v, 0.0, 1.0);
      }
      if (!colour) s.J[i][1] = s.J[i][2] = s.J[i][0];
      const double y = static_cast<double>(r) / (kH - 1);
      const double x = static_cast<double>(c) / (kW - 1);
      if (kind == 0) {
        s.depth[i] = 2.0 + 18.0 * (1.0 - y);  // floor ramp: near at the bottom
      } else if (kind == 1) {
        s.depth[i] = 1.0 + 14.0 * x;  // wall seen obliquely
      } else {                        // tunnel: far in the centre
        const double rad = std::hypot(x - 0.5, y - 0.5) / std::hypot(0.5, 0.5);
        s.depth[i] = 2.0 + 28.0 * (1.0 - rad);
      }
    }
  }
  s.name = kind == 0 ? "noise/floor" : kind == 1 ? "blocks/wall" : "stripes/tunnel";
  s.A = colour ? std::array<double, 3>{0.80, 0.86, 0.92} : std::array<double, 3>{0.88, 0.88, 0.88};
  return s;
}

// Hazes the scene (eq. 13) with σ = 1 grey level of sensor noise, 8-bit B,G,R or grey.
cv::Mat haze(const Scene& s, double beta, bool colour, double* mean_t, std::uint32_t seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  cv::Mat img(kH, kW, colour ? CV_8UC3 : CV_8UC1);
  double sum_t = 0.0;
  for (int r = 0; r < kH; ++r) {
    std::uint8_t* p = img.ptr<std::uint8_t>(r);
    for (int c = 0; c < kW; ++c) {
      const auto i = static_cast<std::size_t>(r * kW + c);
      const double t = std::exp(-beta * s.depth[i]);
      sum_t += t;
      for (int k = 0; k < (colour ? 3 : 1); ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const double v = 255.0 * (s.J[i][ks] * t + s.A[ks] * (1.0 - t)) + noise(rng);
        p[c * (colour ? 3 : 1) + k] =
            static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
  *mean_t = sum_t / static_cast<double>(kW * kH);
  return img;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

Image to_image(const cv::Mat& m, PixelFormat format) {
  Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.format = format;
  img.data.assign(m.datastart, m.dataend);
  return img;
}

const std::vector<double> kBetas{0.0, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.8};  // [1/m]

// O_V falls monotonically with β and tracks the true mean transmittance, grey and colour.
void sweep(bool colour) {
  std::vector<double> truth, measured;
  double max_abs = 0.0;
  for (int kind = 0; kind < 3; ++kind) {
    const Scene s = make_scene(kind, colour, 100U + static_cast<std::uint32_t>(kind));
    double previous = 2.0;
    for (const double beta : kBetas) {
      double t_bar = 0.0;
      const cv::Mat img = haze(s, beta, colour, &t_bar);
      const VisualDegeneracyResult r = evaluate_visual_degeneracy(img);
      ASSERT_TRUE(r.valid) << s.name << " β=" << beta << ": " << r.reason;
      EXPECT_LT(r.observability, previous) << s.name << " β=" << beta;
      previous = r.observability;
      truth.push_back(t_bar);
      measured.push_back(r.observability);
      max_abs = std::max(max_abs, std::abs(r.observability - t_bar));
      std::printf("%-6s %-15s β=%.2f  true t̄=%.3f  O_V=%.3f  A=(%.0f,%.0f,%.0f)  D_V=%d\n",
                  colour ? "colour" : "grey", s.name.c_str(), beta, t_bar, r.observability,
                  r.airlight[0], r.airlight[1], r.airlight[2], r.degenerate ? 1 : 0);
    }
  }
  const double rho = correlation(truth, measured);
  std::printf("%s: correlation(O_V, true t̄) = %.4f over %zu images, max |O_V − t̄| = %.3f\n",
              colour ? "colour" : "grey", rho, truth.size(), max_abs);
  EXPECT_GE(rho, 0.9);
  // t̃ ≈ ω·t + (1 − ω) where dark(J) ≈ 0: O_V over-reads t̄ by at most 1 − ω plus texture.
  EXPECT_LE(max_abs, 0.15);
}

TEST(VisualDegeneracy, GreyTracksTrueTransmittanceOverBeta) { sweep(false); }
TEST(VisualDegeneracy, ColourTracksTrueTransmittanceOverBeta) { sweep(true); }

// He et al.'s formulas written out per pixel, no shortcuts: dark channel of I over the clipped
// patch, A = the brightest pixel (channel sum, first in raster order) among the top
// airlight_fraction of it, then t̃ = 1 − ω·min_{patch} min_c I_c/A_c, clamped, over every pixel.
double naive_o_v(const cv::Mat& img, int patch, double omega, double fraction) {
  const int ch = img.channels();
  const int half = patch / 2;
  const auto at = [&](int r, int c, int k) {
    return static_cast<double>(img.ptr<std::uint8_t>(r)[c * ch + k]);
  };
  const auto patch_min = [&](int r, int c, const std::array<double, 3>& scale) {
    double v = std::numeric_limits<double>::infinity();
    for (int y = std::max(0, r - half); y <= std::min(img.rows - 1, r + half); ++y) {
      for (int x = std::max(0, c - half); x <= std::min(img.cols - 1, c + half); ++x) {
        for (int k = 0; k < ch; ++k)
          v = std::min(v, at(y, x, k) / scale[static_cast<std::size_t>(k)]);
      }
    }
    return v;
  };
  std::vector<double> dark;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) dark.push_back(patch_min(r, c, {1.0, 1.0, 1.0}));
  }
  std::vector<double> sorted = dark;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const auto n_top =
      static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(dark.size())));
  const double level = sorted[n_top - 1];
  std::array<double, 3> A{};
  double best = -1.0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      if (dark[static_cast<std::size_t>(r * img.cols + c)] < level) continue;
      double sum = 0.0;
      for (int k = 0; k < ch; ++k) sum += at(r, c, k);
      if (sum > best) {
        best = sum;
        for (int k = 0; k < 3; ++k) A[static_cast<std::size_t>(k)] = at(r, c, ch == 1 ? 0 : k);
      }
    }
  }
  double sum = 0.0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c)
      sum += std::clamp(1.0 - omega * patch_min(r, c, A), 0.0, 1.0);
  }
  return sum / static_cast<double>(img.total());
}

TEST(VisualDegeneracy, MatchesANaivePerPixelImplementation) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const bool colour = trial % 2 == 1;
    const int rows = 30 + trial * 3, cols = 50 - trial;
    const std::array<double, 3> A{150.0 + 100.0 * u(rng), 150.0 + 100.0 * u(rng),
                                  150.0 + 100.0 * u(rng)};
    const double beta = 0.05 + 0.3 * u(rng);
    cv::Mat img(rows, cols, colour ? CV_8UC3 : CV_8UC1);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        const double t = std::exp(-beta * (1.0 + 10.0 * c / cols));
        for (int k = 0; k < img.channels(); ++k) {
          img.ptr<std::uint8_t>(r)[c * img.channels() + k] = static_cast<std::uint8_t>(
              std::lround(255.0 * u(rng) * t + A[static_cast<std::size_t>(k)] * (1.0 - t)));
        }
      }
    }
    VisualDegeneracyConfig cfg;
    cfg.sample_stride = 1;
    cfg.patch_size = 3 + 2 * (trial % 5);
    cfg.omega = 0.8 + 0.2 * u(rng);
    cfg.airlight_fraction = trial < 6 ? 0.001 : 0.02;
    const VisualDegeneracyResult r = evaluate_visual_degeneracy(img, cfg);
    ASSERT_TRUE(r.valid) << r.reason;
    // 1e-4: colour frames with unequal A go through 16-bit fixed point (1/65535 per step).
    EXPECT_NEAR(r.observability, naive_o_v(img, cfg.patch_size, cfg.omega, cfg.airlight_fraction),
                1e-4)
        << "trial " << trial;
  }
}

TEST(VisualDegeneracy, AirlightIsRecoveredInDenseHaze) {
  const Scene s = make_scene(2, true, 5);
  double t_bar = 0.0;
  const VisualDegeneracyResult r = evaluate_visual_degeneracy(haze(s, 0.3, true, &t_bar));
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.channels, 3);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(r.airlight[k], 255.0 * s.A[k], 6.0) << k;
}

TEST(VisualDegeneracy, DegeneracyFlagSwitchesAtTheThreshold) {
  const Scene s = make_scene(0, false, 11);
  // Over the sweep D_V goes 0 → 1 exactly once (O_V is monotone) and agrees with the truth
  // away from the threshold: clear (t̄ > 0.6) → 0, dense (t̄ < 0.25) → 1.
  int switches = 0;
  bool last = false;
  for (const double beta : kBetas) {
    double t_bar = 0.0;
    const VisualDegeneracyResult r = evaluate_visual_degeneracy(haze(s, beta, false, &t_bar));
    ASSERT_TRUE(r.valid);
    if (r.degenerate != last) ++switches;
    last = r.degenerate;
    if (t_bar > 0.6) {
      EXPECT_FALSE(r.degenerate) << "β=" << beta;
    }
    if (t_bar < 0.25) {
      EXPECT_TRUE(r.degenerate) << "β=" << beta;
    }
  }
  EXPECT_EQ(switches, 1);
  EXPECT_TRUE(last);

  // Eq. (17) is O_V ≤ O_V^th: equality is degenerate, a hair below is not.
  double t_bar = 0.0;
  const cv::Mat img = haze(s, 0.1, false, &t_bar);
  const double o_v = evaluate_visual_degeneracy(img).observability;
  VisualDegeneracyConfig cfg;
  cfg.threshold = o_v;
  EXPECT_TRUE(evaluate_visual_degeneracy(img, cfg).degenerate);
  EXPECT_DOUBLE_EQ(evaluate_visual_degeneracy(img, cfg).threshold, o_v);
  cfg.threshold = o_v - 1e-6;
  EXPECT_FALSE(evaluate_visual_degeneracy(img, cfg).degenerate);
}

TEST(VisualDegeneracy, GreyAndColourReadingsAreConsistent) {
  // Three equal channels: exactly the mono reading.
  const Scene s = make_scene(1, false, 21);
  double t_bar = 0.0;
  const cv::Mat grey = haze(s, 0.1, false, &t_bar);
  cv::Mat bgr;
  cv::Mat planes[] = {grey, grey, grey};
  cv::merge(planes, 3, bgr);
  const VisualDegeneracyResult rg = evaluate_visual_degeneracy(grey);
  const VisualDegeneracyResult rc = evaluate_visual_degeneracy(bgr);
  ASSERT_TRUE(rg.valid && rc.valid);
  EXPECT_EQ(rg.channels, 1);
  EXPECT_EQ(rc.channels, 3);
  EXPECT_DOUBLE_EQ(rg.observability, rc.observability);
  EXPECT_EQ(rg.samples, rc.samples);
  EXPECT_DOUBLE_EQ(rg.airlight[0], rc.airlight[2]);

  // A colour scene and its luminance: the grey image has fewer dark pixels (the min over
  // channels is gone), so it reads somewhat lower, but both follow β the same way.
  const Scene sc = make_scene(0, true, 22);
  for (const double beta : {0.0, 0.05, 0.2, 0.5}) {
    const cv::Mat col = haze(sc, beta, true, &t_bar);
    cv::Mat lum(col.rows, col.cols, CV_8UC1);
    for (int r = 0; r < col.rows; ++r) {
      for (int c = 0; c < col.cols; ++c) {
        const cv::Vec3b p = col.at<cv::Vec3b>(r, c);
        lum.at<std::uint8_t>(r, c) =
            static_cast<std::uint8_t>(std::lround(0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]));
      }
    }
    const double o_col = evaluate_visual_degeneracy(col).observability;
    const double o_lum = evaluate_visual_degeneracy(lum).observability;
    std::printf("colour vs luminance, β=%.2f: t̄=%.3f O_V colour %.3f, grey %.3f\n", beta, t_bar,
                o_col, o_lum);
    EXPECT_NEAR(o_col, o_lum, 0.12) << "β=" << beta;
  }
}

TEST(VisualDegeneracy, ImageFormatsAndDepthsAgree) {
  const Scene s = make_scene(2, true, 31);
  double t_bar = 0.0;
  const cv::Mat bgr = haze(s, 0.1, true, &t_bar);
  const VisualDegeneracyResult ref = evaluate_visual_degeneracy(bgr);
  ASSERT_TRUE(ref.valid);

  // fire_livwo::Image bgr8 = cv::Mat; rgb8 (bytes swapped) = same O_V, airlight reversed.
  const VisualDegeneracyResult rb = evaluate_visual_degeneracy(to_image(bgr, PixelFormat::kBgr8));
  EXPECT_DOUBLE_EQ(rb.observability, ref.observability);
  cv::Mat rgb = bgr.clone();
  for (int r = 0; r < rgb.rows; ++r) {
    for (int c = 0; c < rgb.cols; ++c)
      std::swap(rgb.at<cv::Vec3b>(r, c)[0], rgb.at<cv::Vec3b>(r, c)[2]);
  }
  const VisualDegeneracyDetector det;
  const VisualDegeneracyResult rr = det.evaluate(to_image(rgb, PixelFormat::kRgb8));
  ASSERT_TRUE(rr.valid);
  EXPECT_DOUBLE_EQ(rr.observability, ref.observability);
  EXPECT_DOUBLE_EQ(rr.airlight[0], ref.airlight[2]);
  EXPECT_DOUBLE_EQ(rr.airlight[2], ref.airlight[0]);

  // CV_16U (×257), CV_32F (/255) and BGRA: the same reading up to float rounding.
  cv::Mat u16, f32, bgra;
  bgr.convertTo(u16, CV_16UC3, 257.0);
  bgr.convertTo(f32, CV_32FC3, 1.0 / 255.0);
  cv::Mat alpha(bgr.rows, bgr.cols, CV_8UC1, cv::Scalar(3));
  cv::Mat planes[] = {bgr, alpha};
  cv::merge(planes, 2, bgra);
  ASSERT_EQ(bgra.channels(), 4);
  const VisualDegeneracyResult r16 = evaluate_visual_degeneracy(u16);
  const VisualDegeneracyResult r32 = evaluate_visual_degeneracy(f32);
  const VisualDegeneracyResult r4 = evaluate_visual_degeneracy(bgra);
  ASSERT_TRUE(r16.valid && r32.valid && r4.valid) << r16.reason << r32.reason << r4.reason;
  EXPECT_NEAR(r16.observability, ref.observability, 1e-4);
  EXPECT_NEAR(r32.observability, ref.observability, 1e-4);
  EXPECT_DOUBLE_EQ(r4.observability, ref.observability);
  EXPECT_NEAR(r16.airlight[1], 257.0 * ref.airlight[1], 1e-3 * 65535.0);  // input units
  EXPECT_NEAR(r32.airlight[1], ref.airlight[1] / 255.0, 1e-6);

  // A non-contiguous ROI works like a copy of it.
  const cv::Rect roi(17, 9, 200, 150);
  EXPECT_DOUBLE_EQ(evaluate_visual_degeneracy(bgr(roi)).observability,
                   evaluate_visual_degeneracy(bgr(roi).clone()).observability);
}

TEST(VisualDegeneracy, SampleGridAndStride) {
  const Scene s = make_scene(0, false, 41);
  double t_bar = 0.0;
  const cv::Mat img = haze(s, 0.1, false, &t_bar);
  VisualDegeneracyConfig cfg;
  const VisualDegeneracyResult r4 = evaluate_visual_degeneracy(img, cfg);
  EXPECT_EQ(r4.samples, static_cast<std::size_t>((kW / 4) * (kH / 4)));
  cfg.sample_stride = 1;
  const VisualDegeneracyResult r1 = evaluate_visual_degeneracy(img, cfg);
  EXPECT_EQ(r1.samples, static_cast<std::size_t>(kW * kH));
  EXPECT_NEAR(r1.observability, r4.observability, 0.01);
  cfg.sample_stride = 1000;  // larger than the image: one sample, still a reading
  const VisualDegeneracyResult rbig = evaluate_visual_degeneracy(img, cfg);
  EXPECT_TRUE(rbig.valid);
  EXPECT_EQ(rbig.samples, 1U);
}

TEST(VisualDegeneracy, ClearDarkFramesReadHighBrightTextureLessLow) {
  // A lamp-lit mine wall: dark texture (0–40 grey levels) with a lamp-lit patch, no smoke. The
  // prior reads it as clear — wanted, its texture is usable.
  std::mt19937 rng(51);
  std::uniform_int_distribution<int> dark(0, 40);
  cv::Mat wall(kH, kW, CV_8UC1);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) wall.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(dark(rng));
  }
  cv::Mat(wall, cv::Rect(100, 80, 60, 40)).setTo(cv::Scalar(230));  // lamp hotspot
  const VisualDegeneracyResult rw = evaluate_visual_degeneracy(wall);
  ASSERT_TRUE(rw.valid) << rw.reason;
  EXPECT_GT(rw.observability, 0.8);
  EXPECT_FALSE(rw.degenerate);

  // A bright textureless surface (220 ± 3 grey levels) has no dark pixels: it reads like dense
  // smoke (a false D_V = 1 the prior cannot avoid; docs/detect.md).
  std::uniform_int_distribution<int> bright(217, 223);
  cv::Mat white(kH, kW, CV_8UC1);
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c)
      white.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(bright(rng));
  }
  const VisualDegeneracyResult rb = evaluate_visual_degeneracy(white);
  ASSERT_TRUE(rb.valid) << rb.reason;
  EXPECT_LT(rb.observability, 0.15);
  EXPECT_TRUE(rb.degenerate);
}

void expect_no_reading(const VisualDegeneracyResult& r, const std::string& what) {
  EXPECT_FALSE(r.valid) << what;
  EXPECT_TRUE(r.degenerate) << what;
  EXPECT_EQ(r.observability, 0.0) << what;
  EXPECT_NE(r.reason.find(what), std::string::npos) << "reason '" << r.reason << "'";
}

TEST(VisualDegeneracy, BadInputGivesNoReadingWithReason) {
  expect_no_reading(evaluate_visual_degeneracy(Image{}), "empty image");
  expect_no_reading(evaluate_visual_degeneracy(cv::Mat()), "empty image");

  Image wrong;
  wrong.width = 640;
  wrong.height = 512;
  wrong.format = PixelFormat::kRgb8;
  wrong.data.assign(640 * 512, 100);  // mono-sized buffer for an rgb8 header
  expect_no_reading(evaluate_visual_degeneracy(wrong), "does not match");
  wrong.format = static_cast<PixelFormat>(7);
  expect_no_reading(evaluate_visual_degeneracy(wrong), "unsupported pixel format");

  expect_no_reading(evaluate_visual_degeneracy(cv::Mat(8, 8, CV_8UC2, cv::Scalar(9, 200))),
                    "unsupported channel count");
  expect_no_reading(evaluate_visual_degeneracy(cv::Mat(8, 8, CV_64FC1, cv::Scalar(0.5))),
                    "unsupported depth");
  cv::Mat nan(8, 8, CV_32FC1, cv::Scalar(0.5));
  nan.at<float>(3, 3) = std::numeric_limits<float>::quiet_NaN();
  expect_no_reading(evaluate_visual_degeneracy(nan), "non-finite");

  // Black, saturated and uniform frames, grey and colour.
  for (const int type : {CV_8UC1, CV_8UC3}) {
    expect_no_reading(evaluate_visual_degeneracy(cv::Mat(kH, kW, type, cv::Scalar::all(0))),
                      "black frame");
    expect_no_reading(evaluate_visual_degeneracy(cv::Mat(kH, kW, type, cv::Scalar::all(255))),
                      "saturated");
    expect_no_reading(evaluate_visual_degeneracy(cv::Mat(kH, kW, type, cv::Scalar::all(128))),
                      "no contrast");
  }
  // Near-black noise (0–3 grey levels): airlight below 2 % of full scale.
  cv::Mat noise(kH, kW, CV_8UC1);
  cv::randu(noise, 0, 4);
  expect_no_reading(evaluate_visual_degeneracy(noise), "black frame");
  // 70 % of the frame clipped white, the rest textured: over-exposed.
  cv::Mat clipped(kH, kW, CV_8UC1);
  cv::randu(clipped, 0, 200);
  cv::Mat(clipped, cv::Rect(0, 0, kW * 7 / 10, kH)).setTo(255);
  expect_no_reading(evaluate_visual_degeneracy(clipped), "saturated");

  // Random small images of every shape and content: a reading in [0, 1] or a reason, never NaN.
  std::mt19937 rng(61);
  std::uniform_int_distribution<int> size(1, 40);
  const int types[] = {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_32FC1, CV_32FC3};
  for (int i = 0; i < 300; ++i) {
    cv::Mat m(size(rng), size(rng), types[i % 7]);
    cv::randu(m, cv::Scalar::all(i % 3 == 0 ? -1.0 : 0.0), cv::Scalar::all(i % 2 ? 256.0 : 4.0));
    const VisualDegeneracyResult r = evaluate_visual_degeneracy(m);
    EXPECT_TRUE(std::isfinite(r.observability));
    EXPECT_GE(r.observability, 0.0);
    EXPECT_LE(r.observability, 1.0);
    EXPECT_EQ(r.valid, r.reason.empty()) << r.reason;
    if (r.valid) {
      EXPECT_GE(r.samples, 1U);
    }
  }
}

// Lamp-lit smoke: a dense veil (t ≈ 0.05) whose airlight falls from the lamp's axis (top
// centre) to half of it at the image edges. One global airlight reads the darker veil as clear
// (t̃ ≈ 1 − ω·A(x)/A_max, mean ≈ 0.4, above the paper's 0.4 or just at it); a local airlight
// reads it as the dense smoke it is, and still reads the clear scenes as clear.
cv::Mat lamp_lit_veil(double beta, double* mean_t) {
  const Scene s = make_scene(1, false, 77U);
  std::mt19937 rng(78);
  std::normal_distribution<double> noise(0.0, 1.0);
  cv::Mat img(kH, kW, CV_8UC1);
  double sum_t = 0.0;
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      const auto i = static_cast<std::size_t>(r * kW + c);
      const double x = static_cast<double>(c) / (kW - 1) - 0.5;
      const double y = static_cast<double>(r) / (kH - 1);
      const double A = 0.9 * (1.0 - 0.5 * std::min(1.0, std::hypot(2.0 * x, y)));
      const double t = std::exp(-beta * s.depth[i]);
      sum_t += t;
      const double v = 255.0 * (s.J[i][0] * t * A / 0.9 + A * (1.0 - t)) + noise(rng);
      img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  }
  *mean_t = sum_t / static_cast<double>(kW * kH);
  return img;
}

TEST(VisualDegeneracy, LocalAirlightReadsLampLitSmoke) {
  VisualDegeneracyConfig local;
  local.airlight_window_fraction = 0.25;
  double t_dense = 0.0;
  const cv::Mat dense = lamp_lit_veil(1.0, &t_dense);
  const VisualDegeneracyResult g = evaluate_visual_degeneracy(dense);
  const VisualDegeneracyResult l = evaluate_visual_degeneracy(dense, local);
  ASSERT_TRUE(g.valid && l.valid) << g.reason << l.reason;
  std::printf("lamp-lit veil, true t̄=%.3f: O_V global %.3f, local %.3f\n", t_dense, g.observability,
              l.observability);
  EXPECT_GT(g.observability, 0.3);  // the global airlight's failure this option addresses
  EXPECT_LT(l.observability, 0.2);
  EXPECT_TRUE(l.degenerate);
  double t_clear = 0.0;
  const VisualDegeneracyResult c = evaluate_visual_degeneracy(lamp_lit_veil(0.0, &t_clear), local);
  ASSERT_TRUE(c.valid) << c.reason;
  EXPECT_GT(c.observability, 0.8);
  // The clear scenes of the sweep stay clear, and O_V still falls with β.
  double max_under = 0.0;
  for (int kind = 0; kind < 3; ++kind) {
    const Scene s = make_scene(kind, false, 100U + static_cast<std::uint32_t>(kind));
    double previous = 2.0;
    for (const double beta : kBetas) {
      double t_bar = 0.0;
      const VisualDegeneracyResult r =
          evaluate_visual_degeneracy(haze(s, beta, false, &t_bar), local);
      ASSERT_TRUE(r.valid) << r.reason;
      if (beta == 0.0) {
        EXPECT_GT(r.observability, 0.8) << s.name;
      }
      EXPECT_LE(r.observability, previous + 0.02) << s.name << " β=" << beta;
      // The local airlight over-reads the haze where it is mild (the largest dark-channel
      // value in a window is not the airlight unless the window holds dense haze).
      EXPECT_LE(r.observability, t_bar + 0.1) << s.name << " β=" << beta;
      EXPECT_GE(r.observability, t_bar - 0.4) << s.name << " β=" << beta;
      max_under = std::max(max_under, t_bar - r.observability);
      previous = r.observability;
    }
  }
  std::printf("local airlight: largest under-reading of t̄ %.3f\n", max_under);
}

TEST(VisualDegeneracy, ConfigurationErrorsNameTheKey) {
  const auto expect_throw = [](VisualDegeneracyConfig cfg, const std::string& key) {
    try {
      VisualDegeneracyDetector det(cfg);
      ADD_FAILURE() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("VisualDegeneracyConfig." + key + " = "),
                std::string::npos)
          << e.what();
    }
    EXPECT_THROW(evaluate_visual_degeneracy(cv::Mat(4, 4, CV_8UC1), cfg), std::invalid_argument);
  };
  VisualDegeneracyConfig c;
  EXPECT_NO_THROW(c.validate());
  c = {}, c.patch_size = 14, expect_throw(c, "patch_size");
  c = {}, c.patch_size = 0, expect_throw(c, "patch_size");
  c = {}, c.omega = 0.0, expect_throw(c, "omega");
  c = {}, c.omega = 1.2, expect_throw(c, "omega");
  c = {}, c.airlight_fraction = 0.0, expect_throw(c, "airlight_fraction");
  c = {}, c.sample_stride = 0, expect_throw(c, "sample_stride");
  c = {}, c.threshold = std::numeric_limits<double>::quiet_NaN(), expect_throw(c, "threshold");
  c = {}, c.threshold = 1.5, expect_throw(c, "threshold");
  c = {}, c.min_airlight = 0.0, expect_throw(c, "min_airlight");
  c = {}, c.min_contrast = -0.1, expect_throw(c, "min_contrast");
  c = {}, c.max_saturated_fraction = 0.0, expect_throw(c, "max_saturated_fraction");
  c = {}, c.airlight_window_fraction = -0.1, expect_throw(c, "airlight_window_fraction");
  c = {}, c.airlight_window_fraction = 1.5, expect_throw(c, "airlight_window_fraction");
  c = {}, c.local_airlight_floor = 0.0, expect_throw(c, "local_airlight_floor");
}

}  // namespace
}  // namespace fire_livwo
