// The visual degeneracy detector on the simulated `mine`'s own camera frames (lamp-lit coal,
// auto-exposure): where the dark channel prior holds and where it does not (docs/detect.md,
// "On the `mine`'s frames"). FIRE_LIVWO_PRINT_CAMERA=1 prints the table of docs/detect.md.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/detect/visual_degeneracy_cv.hpp>
#include <fire_livwo/sim/camera_model.hpp>
#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {
namespace {

struct Reading {
  double s = 0.0;
  double true_t = 0.0;        // CameraTruth::mean_transmittance
  double dark_over_mean = 0;  // mean dark(I) / mean I (15×15 patches)
  double dark_pixels = 0.0;   // share of patches whose minimum is below half their mean
  double contrast = 0.0;      // std / mean of I
  double o_v_global = 0.0;    // He et al.'s airlight (the paper)
  double o_v_local = 0.0;     // the camera channel's default (window 0.25)
};

/// Renders `mine`'s camera at each s for 0.8 s (the auto-exposure settles) and reads the last
/// frame.
template <std::size_t N>
std::array<Reading, N> read_mine(const std::array<double, N>& places) {
  const Scenario sc = resolve_scenario("mine");
  const Trajectory traj(sc);
  const World world(sc);
  const SmokeField smoke(sc.smoke);
  CameraSimulator cam(sc, world, smoke, traj.centre_line());
  VisualDegeneracyConfig global;
  VisualDegeneracyConfig local;
  local.airlight_window_fraction = 0.25;  // CameraChannelConfig::lamp_lit_detector()
  std::array<Reading, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    Reading& r = out[k];
    r.s = places[k];
    const double t0 = traj.time_at_s(r.s);
    Image img;
    CameraTruth truth;
    for (int f = 0; f < 8; ++f) img = cam.render(traj.at(t0 + 0.1 * f), f == 7 ? &truth : nullptr);
    r.true_t = truth.mean_transmittance;
    const cv::Mat I(img.height, img.width, CV_8UC1, img.data.data());
    cv::Mat dark, mean;
    cv::erode(I, dark, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(15, 15)));
    cv::blur(I, mean, cv::Size(15, 15));
    r.dark_over_mean = cv::mean(dark)[0] / cv::mean(I)[0];
    int n = 0, low = 0;
    for (int y = 0; y < I.rows; y += 4) {
      for (int x = 0; x < I.cols; x += 4, ++n) {
        low += dark.at<std::uint8_t>(y, x) < 0.5 * mean.at<std::uint8_t>(y, x) ? 1 : 0;
      }
    }
    r.dark_pixels = static_cast<double>(low) / n;
    cv::Scalar mu, sd;
    cv::meanStdDev(I, mu, sd);
    r.contrast = sd[0] / mu[0];
    r.o_v_global = evaluate_visual_degeneracy(img, global).observability;
    r.o_v_local = evaluate_visual_degeneracy(img, local).observability;
    if (std::getenv("FIRE_LIVWO_PRINT_CAMERA") != nullptr) {
      std::printf("| %.1f | %.3f | %.2f | %.1f %% | %.2f | %.3f | %.3f |\n", r.s, r.true_t,
                  r.dark_over_mean, 100.0 * r.dark_pixels, r.contrast, r.o_v_global, r.o_v_local);
    }
  }
  return out;
}

TEST(VisualDegeneracyOnMine, ThePriorFailsOnLampLitCoalSoHazeAndClearAirReadAlike) {
  // Clear start, entering, densest, leaving, lingering haze, clear Tunnel2.
  const auto r = read_mine(std::array<double, 6>{2.0, 10.5, 24.0, 40.5, 50.0, 96.0});
  const Reading &clear = r[0], &entering = r[1], &dense = r[2], &leaving = r[3], &haze = r[4],
                &tunnel2 = r[5];
  // The truth runs as the scenario says: clear, entering, dense, leaving, haze, clear.
  EXPECT_GT(clear.true_t, 0.85);
  EXPECT_LT(dense.true_t, 0.06);
  EXPECT_GT(tunnel2.true_t, 0.99);
  EXPECT_LT(entering.true_t, leaving.true_t);
  EXPECT_LT(leaving.true_t, haze.true_t);
  // What works: the densest smoke reads lowest and clear air highest with either airlight, and
  // the local airlight sets D_V (O_V ≤ 0.4) in the dense smoke where the global one cannot.
  for (const Reading& x : r) {
    if (&x == &dense) continue;
    EXPECT_GT(x.o_v_local, dense.o_v_local) << "s = " << x.s;
    EXPECT_GT(x.o_v_global, dense.o_v_global) << "s = " << x.s;
  }
  EXPECT_GT(clear.o_v_local, 0.5);
  EXPECT_LT(dense.o_v_local, 0.25);
  EXPECT_GT(dense.o_v_global, 0.4);
  // Why leaving the smoke is late (docs/detect.md): a clear coal patch has hardly a dark pixel
  // (patch minimum ≥ 0.6 of the mean), so the dark channel is nearly as high in clear air as in
  // smoke, and O_V does not follow the truth's order: the lingering haze (true t ≈ 0.66) reads
  // below the entry (true t ≈ 0.32) and below the threshold's clear band (0.48).
  EXPECT_GT(tunnel2.dark_over_mean, 0.6);
  for (const Reading& x : {entering, dense, leaving, haze}) EXPECT_GT(x.dark_over_mean, 0.8);
  EXPECT_LT(haze.o_v_local, entering.o_v_local);
  EXPECT_LT(haze.o_v_local, 0.48);
}

}  // namespace
}  // namespace fire_livwo
