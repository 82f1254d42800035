// The visual degeneracy detector (paper §V-C-1) on one 640×512 hazed frame, grey and colour (BGR),
// single-threaded OpenCV. Baselines in the same run: OpenCV's 15×15 erosion of the grey frame
// alone (the floor of any dark channel) and a naive per-pixel dark channel (min over channels and
// over the 15×15 patch at every pixel) followed by the same airlight and mean.
#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/detect/visual_degeneracy_cv.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace fl = fire_livwo;

namespace {

constexpr int kW = 640;
constexpr int kH = 512;

// Random texture seen through smoke: I = J·t + A·(1 − t), t = exp(−β·d), β = 0.1 1/m, a depth
// ramp 2–20 m, A = (204, 219, 235) (eq. 13).
cv::Mat hazed_frame(bool colour) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double A[3] = {204.0, 219.0, 235.0};
  cv::Mat img(kH, kW, colour ? CV_8UC3 : CV_8UC1);
  const int ch = colour ? 3 : 1;
  for (int r = 0; r < kH; ++r) {
    const double t = std::exp(-0.1 * (2.0 + 18.0 * (1.0 - static_cast<double>(r) / (kH - 1))));
    std::uint8_t* p = img.ptr<std::uint8_t>(r);
    for (int c = 0; c < kW * ch; ++c) {
      p[c] = static_cast<std::uint8_t>(std::lround(255.0 * u(rng) * t + A[c % ch] * (1.0 - t)));
    }
  }
  return img;
}

void BM_VisualDegeneracy(benchmark::State& state) {
  const cv::Mat img = hazed_frame(state.range(0) == 3);
  const fl::VisualDegeneracyConfig cfg;
  fl::VisualDegeneracyResult r;
  for (auto _ : state) {
    r = fl::evaluate_visual_degeneracy(img, cfg);
    benchmark::DoNotOptimize(r.observability);
  }
  state.SetLabel(r.valid ? "O_V=" + std::to_string(r.observability) : r.reason);
}
BENCHMARK(BM_VisualDegeneracy)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);

// The same through fire_livwo::Image (bgr8): the wrapping costs nothing.
void BM_VisualDegeneracyImage(benchmark::State& state) {
  const cv::Mat img = hazed_frame(true);
  fl::Image image;
  image.width = kW;
  image.height = kH;
  image.format = fl::PixelFormat::kBgr8;
  image.data.assign(img.datastart, img.dataend);
  const fl::VisualDegeneracyDetector det;
  for (auto _ : state) benchmark::DoNotOptimize(det.evaluate(image).observability);
}
BENCHMARK(BM_VisualDegeneracyImage)->Unit(benchmark::kMicrosecond);

// Baseline: the 15×15 erosion alone on the grey frame.
void BM_ErodeOnly(benchmark::State& state) {
  const cv::Mat img = hazed_frame(false);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(15, 15));
  cv::Mat dark;
  for (auto _ : state) {
    cv::erode(img, dark, kernel);
    benchmark::DoNotOptimize(dark.data);
  }
}
BENCHMARK(BM_ErodeOnly)->Unit(benchmark::kMicrosecond);

// Baseline: naive dark channel (per pixel: min over channels and the clipped 15×15 patch), the
// airlight as the brightest pixel among the top 0.1 % of it, and the mean of 1 − ω·dark/A over
// the same stride-4 grid.
void BM_NaiveDarkChannel(benchmark::State& state) {
  const cv::Mat img = hazed_frame(state.range(0) == 3);
  const int ch = img.channels();
  constexpr int kHalf = 7;
  std::vector<std::uint8_t> m(static_cast<std::size_t>(kW * kH)), dark(m.size());
  double o_v = 0.0;
  for (auto _ : state) {
    for (int r = 0; r < kH; ++r) {
      const std::uint8_t* p = img.ptr<std::uint8_t>(r);
      for (int c = 0; c < kW; ++c) {
        std::uint8_t v = p[c * ch];
        for (int k = 1; k < ch; ++k) v = std::min(v, p[c * ch + k]);
        m[static_cast<std::size_t>(r * kW + c)] = v;
      }
    }
    for (int r = 0; r < kH; ++r) {
      for (int c = 0; c < kW; ++c) {
        std::uint8_t v = 255;
        for (int y = std::max(0, r - kHalf); y <= std::min(kH - 1, r + kHalf); ++y) {
          for (int x = std::max(0, c - kHalf); x <= std::min(kW - 1, c + kHalf); ++x) {
            v = std::min(v, m[static_cast<std::size_t>(y * kW + x)]);
          }
        }
        dark[static_cast<std::size_t>(r * kW + c)] = v;
      }
    }
    std::vector<std::uint8_t> sorted = dark;
    const auto kth = sorted.end() - static_cast<std::ptrdiff_t>(sorted.size() / 1000);
    std::nth_element(sorted.begin(), kth, sorted.end());
    double A = 1.0;
    for (std::size_t i = 0; i < dark.size(); ++i) {
      if (dark[i] >= *kth) A = std::max(A, static_cast<double>(m[i]));
    }
    double sum = 0.0;
    int n = 0;
    for (int r = 2; r < kH; r += 4) {
      for (int c = 2; c < kW; c += 4, ++n) {
        sum += std::clamp(1.0 - 0.95 * dark[static_cast<std::size_t>(r * kW + c)] / A, 0.0, 1.0);
      }
    }
    o_v = sum / n;
    benchmark::DoNotOptimize(o_v);
  }
  state.SetLabel("O_V=" + std::to_string(o_v));
}
BENCHMARK(BM_NaiveDarkChannel)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core: the target is per core, OpenCV's pool would spread erode
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
