// The run report's PNG figures on synthetic runs: the files exist with the documented size, the
// estimate's and the truth's colours lie at the projected positions of known points, a failed run
// stops at its failure and marks it, the interval of a switched mode is shaded where it was, and
// NaN/inf rows, a single frame and an empty run draw without a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "run_figures.hpp"

namespace fire_livwo::app {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

fs::path out_dir() {
  const fs::path d = fs::temp_directory_path() / "fire_livwo_test_run_figures";
  fs::create_directories(d);
  return d;
}

/// True when a pixel within ±r of (x, y) has exactly colour c.
bool colour_near(const cv::Mat& img, double x, double y, Bgr c, int r = 2) {
  const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
  for (int v = cy - r; v <= cy + r; ++v) {
    for (int u = cx - r; u <= cx + r; ++u) {
      if (u < 0 || v < 0 || u >= img.cols || v >= img.rows) continue;
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      if (p[0] == c.b && p[1] == c.g && p[2] == c.r) return true;
    }
  }
  return false;
}

bool colour_at(const cv::Mat& img, const PlotAxes& a, double x, double y, Bgr c, int r = 2) {
  return colour_near(img, a.px_x(x), a.px_y(y), c, r);
}

cv::Mat read(const fs::path& p) {
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(img.empty()) << p;
  if (!img.empty()) {
    EXPECT_EQ(img.cols, kFigureWidth);
    EXPECT_EQ(img.rows, kFigureHeight);
  }
  return img;
}

/// 100 s along x at 1 m/s (s = x = t); the estimate drifts: x̂ = 1.04 t, ŷ = 0.04 t.
/// Mode base, livw for t in [30, 50); degraded tracking for t in [35, 45).
FigureRun synthetic_run(bool with_truth = true) {
  FigureRun run;
  run.mode = "full";
  run.source = "synthetic";
  run.avg_err_m = 1.234;
  for (int i = 0; i <= 1000; ++i) {
    FigureFrame f;
    f.t = 0.1 * i;
    f.p = Eigen::Vector3d(1.04 * f.t, 0.04 * f.t, 0.0);
    if (with_truth) {
      f.s = f.t;
      f.p_true = Eigen::Vector3d(f.t, 0.0, 0.0);
    }
    const bool corridor = f.t >= 30.0 && f.t < 50.0;
    f.mode = corridor ? "livw" : "base";
    f.tracking = f.t >= 35.0 && f.t < 45.0 ? "degraded" : "tracking";
    f.o_g = corridor ? 200.0 : 20.0;
    f.o_g_threshold = 40.0;
    f.d_g = corridor ? 1 : 0;
    f.o_v = 0.8;
    run.frames.push_back(f);
  }
  return run;
}

TEST(RunFigures, ModeIntervalsEndWhereTheNextBegins) {
  const FigureRun run = synthetic_run();
  const std::vector<ModeInterval> iv = mode_intervals(run.frames);
  ASSERT_EQ(iv.size(), 3u);
  EXPECT_EQ(iv[0].mode, "base");
  EXPECT_EQ(iv[1].mode, "livw");
  EXPECT_EQ(iv[2].mode, "base");
  EXPECT_DOUBLE_EQ(iv[0].t_start, 0.0);
  EXPECT_NEAR(iv[0].t_end, 30.0, 1e-9);
  EXPECT_NEAR(iv[1].t_start, 30.0, 1e-9);
  EXPECT_NEAR(iv[1].s_end, 50.0, 1e-9);
  EXPECT_NEAR(iv[2].t_end, 100.0, 1e-9);
  EXPECT_EQ(iv[0].frames + iv[1].frames + iv[2].frames, run.frames.size());
  EXPECT_EQ(iv[1].first, 300u);
  EXPECT_EQ(nominal_mode(run.frames), "base");
  EXPECT_TRUE(mode_intervals({}).empty());
}

TEST(RunFigures, TrajectoryDrawsTruthAndEstimateWhereTheyAre) {
  const fs::path p = out_dir() / "trajectory.png";
  const TrajectoryFigure fig = write_trajectory_png(p.string(), synthetic_run());
  EXPECT_TRUE(fig.note.empty()) << fig.note;
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  // Equal scale in the top view: a metre is as many pixels along x as along y.
  const PlotAxes& a = fig.top_view;
  EXPECT_NEAR(a.px_x(1.0) - a.px_x(0.0), a.px_y(0.0) - a.px_y(1.0), 1e-9);
  for (double t : {20.0, 50.0, 75.0}) {
    EXPECT_TRUE(colour_at(img, a, t, 0.0, FigureColours::kTruth)) << "truth at t = " << t;
    EXPECT_TRUE(colour_at(img, a, 1.04 * t, 0.04 * t, FigureColours::kEstimate))
        << "estimate at t = " << t;
    EXPECT_FALSE(colour_at(img, a, t, 0.0, FigureColours::kEstimate, 1)) << t;
    EXPECT_TRUE(colour_at(img, fig.x_t, t, t, FigureColours::kTruth)) << t;
    EXPECT_TRUE(colour_at(img, fig.x_t, t, 1.04 * t, FigureColours::kEstimate)) << t;
    EXPECT_TRUE(colour_at(img, fig.y_t, t, 0.0, FigureColours::kTruth)) << t;
    EXPECT_TRUE(colour_at(img, fig.y_t, t, 0.04 * t, FigureColours::kEstimate)) << t;
  }
  // No failure, no ×.
  EXPECT_FALSE(colour_at(img, a, 104.0, 4.0, FigureColours::kFailure, 4));
}

TEST(RunFigures, AFailedRunStopsAtItsFailureAndMarksIt) {
  FigureRun run = synthetic_run();
  run.failed = true;
  run.failure_t = 60.0;
  run.failure_reason = "position error above max";
  const fs::path p = out_dir() / "trajectory_failed.png";
  const TrajectoryFigure fig = write_trajectory_png(p.string(), run);
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  EXPECT_TRUE(colour_at(img, fig.top_view, 1.04 * 60.0, 0.04 * 60.0, FigureColours::kFailure));
  EXPECT_TRUE(colour_at(img, fig.top_view, 1.04 * 40.0, 0.04 * 40.0, FigureColours::kEstimate));
  // After the failure: the truth goes on, the estimate does not.
  EXPECT_TRUE(colour_at(img, fig.top_view, 90.0, 0.0, FigureColours::kTruth));
  EXPECT_FALSE(colour_at(img, fig.top_view, 1.04 * 90.0, 0.04 * 90.0, FigureColours::kEstimate, 3));
  EXPECT_FALSE(colour_at(img, fig.y_t, 90.0, 0.04 * 90.0, FigureColours::kEstimate, 3));

  const DegeneracyFigure deg =
      write_degeneracy_png((out_dir() / "degeneracy_failed.png").string(), run);
  const cv::Mat dimg = read(out_dir() / "degeneracy_failed.png");
  ASSERT_FALSE(dimg.empty());
  EXPECT_TRUE(colour_at(dimg, deg.o_g, 60.0, std::pow(10.0, 0.5 * (deg.o_g.y_min + deg.o_g.y_max)),
                        FigureColours::kFailure));
  // O_G stops at the failure.
  EXPECT_TRUE(colour_at(dimg, deg.o_g, 55.0, 20.0, FigureColours::kOg));
  EXPECT_FALSE(colour_at(dimg, deg.o_g, 80.0, 20.0, FigureColours::kOg, 3));
}

TEST(RunFigures, DegeneracyShadesTheSwitchedIntervalAndMarksTracking) {
  const fs::path p = out_dir() / "degeneracy.png";
  const DegeneracyFigure fig = write_degeneracy_png(p.string(), synthetic_run());
  EXPECT_TRUE(fig.note.empty()) << fig.note;
  EXPECT_TRUE(fig.against_s);
  ASSERT_EQ(fig.shaded.size(), 1u);
  EXPECT_EQ(fig.shaded[0].mode, "livw");
  ASSERT_TRUE(fig.o_v.valid());
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  const Bgr shade = mode_shade("livw");
  // Low in the O_G panel, away from the lines: shaded inside [30, 50] m only.
  const double y_low = std::pow(10.0, fig.o_g.y_min + 0.1 * (fig.o_g.y_max - fig.o_g.y_min));
  EXPECT_TRUE(colour_at(img, fig.o_g, 40.0, y_low, shade));
  EXPECT_TRUE(colour_at(img, fig.o_v, 40.0, 0.15, shade));
  EXPECT_FALSE(colour_at(img, fig.o_g, 15.0, y_low, shade, 4));
  EXPECT_FALSE(colour_at(img, fig.o_g, 70.0, y_low, shade, 4));
  // The scores where they are, the thresholds as dashed red lines.
  EXPECT_TRUE(colour_at(img, fig.o_g, 10.0, 20.0, FigureColours::kOg));
  EXPECT_TRUE(colour_at(img, fig.o_g, 40.0, 200.0, FigureColours::kOg));
  EXPECT_TRUE(colour_at(img, fig.o_v, 70.0, 0.8, FigureColours::kOv));
  EXPECT_TRUE(colour_at(img, fig.o_g, 20.0, 40.0, FigureColours::kThreshold, 12));
  EXPECT_TRUE(colour_at(img, fig.o_v, 20.0, 0.4, FigureColours::kThreshold, 12));
  // Tracking strip: degraded in [35, 45), tracking elsewhere.
  EXPECT_TRUE(colour_at(img, fig.tracking, 40.0, 0.5, FigureColours::kDegraded));
  EXPECT_TRUE(colour_at(img, fig.tracking, 80.0, 0.5, FigureColours::kTracking));
  EXPECT_FALSE(colour_at(img, fig.tracking, 80.0, 0.5, FigureColours::kDegraded, 3));
}

TEST(RunFigures, TheSimulatorsTruthIsABarAlongTheBottomOfItsPanel) {
  FigureRun run = synthetic_run();
  PathInterval corridor, smoke;
  corridor.s_start = 28.0, corridor.s_end = 52.0;
  smoke.s_start = 60.0, smoke.s_end = 70.0;
  run.truth_degenerate = {corridor};
  run.truth_smoke = {smoke};
  const fs::path p = out_dir() / "degeneracy_truth.png";
  const DegeneracyFigure fig = write_degeneracy_png(p.string(), run);
  EXPECT_EQ(fig.truth_bars, 2);
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  const Bgr bar = FigureColours::kTruthBar;
  const auto bottom = [](const PlotAxes& a) { return a.top + a.height - 4; };
  // O_G panel: the bar under [28, 52] m only; O_V panel: under [60, 70] m only.
  EXPECT_TRUE(colour_near(img, fig.o_g.px_x(40.0), bottom(fig.o_g), bar, 1));
  EXPECT_TRUE(colour_near(img, fig.o_g.px_x(29.0), bottom(fig.o_g), bar, 1));
  EXPECT_FALSE(colour_near(img, fig.o_g.px_x(20.0), bottom(fig.o_g), bar, 3));
  EXPECT_FALSE(colour_near(img, fig.o_g.px_x(65.0), bottom(fig.o_g), bar, 3));
  EXPECT_TRUE(colour_near(img, fig.o_v.px_x(65.0), bottom(fig.o_v), bar, 1));
  EXPECT_FALSE(colour_near(img, fig.o_v.px_x(40.0), bottom(fig.o_v), bar, 3));
  // Above the bar the panel is as before (the livw shading at 40 m).
  const double y_low = std::pow(10.0, fig.o_g.y_min + 0.1 * (fig.o_g.y_max - fig.o_g.y_min));
  EXPECT_TRUE(colour_at(img, fig.o_g, 40.0, y_low, mode_shade("livw")));
  // Against time (no ground truth) there is no path position to draw them at.
  FigureRun no_s = synthetic_run(false);
  no_s.truth_degenerate = {corridor};
  EXPECT_EQ(write_degeneracy_png((out_dir() / "deg_truth_t.png").string(), no_s).truth_bars, 0);
}

TEST(RunFigures, WithoutGroundTruthTheEstimateAloneAgainstTime) {
  const FigureRun run = synthetic_run(false);
  const fs::path p = out_dir() / "trajectory_no_truth.png";
  const TrajectoryFigure fig = write_trajectory_png(p.string(), run);
  EXPECT_TRUE(fig.note.empty()) << fig.note;
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  EXPECT_TRUE(colour_at(img, fig.top_view, 52.0, 2.0, FigureColours::kEstimate));
  EXPECT_FALSE(colour_at(img, fig.top_view, 50.0, 0.0, FigureColours::kTruth, 1));
  const DegeneracyFigure deg = write_degeneracy_png((out_dir() / "deg_no_truth.png").string(), run);
  EXPECT_FALSE(deg.against_s);
  EXPECT_NEAR(deg.o_g.x_max, 100.0, 1.0);  // time axis
}

TEST(RunFigures, NonFiniteRowsAreSkipped) {
  FigureRun run = synthetic_run();
  run.frames[100].p = Eigen::Vector3d(kNaN, 0.0, 0.0);
  run.frames[200].p = Eigen::Vector3d::Constant(kInf);
  run.frames[300].p_true = Eigen::Vector3d::Constant(kNaN);
  run.frames[400].s = kNaN;
  run.frames[500].o_g = kInf;  // fully degenerate: drawn at the top edge
  run.frames[600].o_g = kNaN;
  run.frames[700].o_v = kNaN;
  run.frames[800].o_g = -1.0;  // not a score: skipped on the log axis
  const TrajectoryFigure fig = write_trajectory_png((out_dir() / "traj_nan.png").string(), run);
  // The inf row did not stretch the axes.
  EXPECT_LT(fig.top_view.x_max, 200.0);
  EXPECT_GT(fig.top_view.x_min, -100.0);
  const DegeneracyFigure deg = write_degeneracy_png((out_dir() / "deg_nan.png").string(), run);
  EXPECT_LE(deg.o_g.y_max, 8.0);
  const cv::Mat img = read(out_dir() / "traj_nan.png");
  ASSERT_FALSE(img.empty());
  EXPECT_TRUE(colour_at(img, fig.top_view, 1.04 * 75.0, 0.04 * 75.0, FigureColours::kEstimate));
}

TEST(RunFigures, OneFrameAndAnEmptyRunDrawWithoutCrash) {
  FigureRun one = synthetic_run();
  one.frames.resize(1);
  const TrajectoryFigure f1 = write_trajectory_png((out_dir() / "traj_one.png").string(), one);
  EXPECT_TRUE(f1.top_view.valid());
  EXPECT_LT(f1.top_view.x_min, 0.0);
  EXPECT_GT(f1.top_view.x_max, 0.0);
  write_degeneracy_png((out_dir() / "deg_one.png").string(), one);
  read(out_dir() / "traj_one.png");

  FigureRun empty;
  empty.mode = "lio";
  const TrajectoryFigure fe = write_trajectory_png((out_dir() / "traj_empty.png").string(), empty);
  EXPECT_EQ(fe.note, "no frames: nothing to plot");
  const DegeneracyFigure de = write_degeneracy_png((out_dir() / "deg_empty.png").string(), empty);
  EXPECT_EQ(de.note, "no frames: nothing to plot");
  read(out_dir() / "traj_empty.png");
  read(out_dir() / "deg_empty.png");
  const TrajectoryFigure fm = write_trajectories_png((out_dir() / "trajs_empty.png").string(), {});
  EXPECT_FALSE(fm.note.empty());
}

TEST(RunFigures, TrajectoriesDrawsEveryModeInItsColour) {
  std::vector<FigureRun> runs;
  for (const char* mode : {"full", "lio", "rio"}) {
    FigureRun r = synthetic_run();
    r.mode = mode;
    const double k = mode == std::string("full") ? 0.0 : mode == std::string("lio") ? 0.06 : -0.06;
    for (FigureFrame& f : r.frames) f.p = Eigen::Vector3d(f.t, k * f.t, 0.0);
    if (r.mode == "rio") r.failed = true, r.failure_t = 50.0;
    runs.push_back(r);
  }
  const fs::path p = out_dir() / "trajectories.png";
  const TrajectoryFigure fig = write_trajectories_png(p.string(), runs);
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  EXPECT_TRUE(colour_at(img, fig.top_view, 80.0, 0.0, mode_colour("full")));
  EXPECT_TRUE(colour_at(img, fig.top_view, 80.0, 0.06 * 80.0, mode_colour("lio")));
  EXPECT_TRUE(colour_at(img, fig.top_view, 30.0, -0.06 * 30.0, mode_colour("rio")));
  EXPECT_FALSE(colour_at(img, fig.top_view, 80.0, -0.06 * 80.0, mode_colour("rio"), 3));
  EXPECT_NE(mode_colour("full"), mode_colour("lio"));
}

// Eight modes with their scores (the main job's `--all-modes`) do not fit in one legend row of
// the 1400 px figure: the legend wraps instead of running off the right edge (it cut `all` off),
// and the plots move down below it.
TEST(RunFigures, ALegendOfEveryModeWrapsInsideTheFigure) {
  std::vector<FigureRun> runs;
  int k = 0;
  for (const char* mode : {"full", "base", "lio", "livw", "livr", "livrw", "rio", "all"}) {
    FigureRun r = synthetic_run();
    r.mode = mode;
    r.avg_err_m = 1.234;
    for (FigureFrame& f : r.frames) f.p = Eigen::Vector3d(f.t, 0.01 * k * f.t, 0.0);
    if (k == 2 || k == 6) r.failed = true, r.failure_t = 50.0;
    runs.push_back(r);
    ++k;
  }
  const fs::path p = out_dir() / "trajectories_all_modes.png";
  const TrajectoryFigure fig = write_trajectories_png(p.string(), runs);
  const cv::Mat img = read(p);
  ASSERT_FALSE(img.empty());
  // Nothing drawn in the right margin of the legend rows (above the plots).
  const int legend_bottom = fig.top_view.top - 10;
  ASSERT_GT(legend_bottom, 64);
  const cv::Mat margin = img(cv::Rect(img.cols - 12, 0, 12, legend_bottom));
  for (int y = 0; y < margin.rows; ++y) {
    for (int x = 0; x < margin.cols; ++x) {
      ASSERT_EQ(margin.at<cv::Vec3b>(y, x), cv::Vec3b(255, 255, 255)) << "at x " << x << " y " << y;
    }
  }
  // The last mode's colour is in the legend (its line), below the first row.
  bool all_in_legend = false;
  const Bgr c = mode_colour("all");
  for (int y = 64 + 10; y < legend_bottom && !all_in_legend; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      if (img.at<cv::Vec3b>(y, x) == cv::Vec3b(c.b, c.g, c.r)) {
        all_in_legend = true;
        break;
      }
    }
  }
  EXPECT_TRUE(all_in_legend);
  EXPECT_TRUE(colour_at(img, fig.top_view, 80.0, 0.0, mode_colour("full")));
}

TEST(RunFigures, OutputIsDeterministic) {
  const auto bytes = [](const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const FigureRun run = synthetic_run();
  write_degeneracy_png((out_dir() / "det_a.png").string(), run);
  write_degeneracy_png((out_dir() / "det_b.png").string(), run);
  EXPECT_EQ(bytes(out_dir() / "det_a.png"), bytes(out_dir() / "det_b.png"));
}

TEST(RunFigures, AnUnwritablePathIsNamed) {
  const std::string bad = (out_dir() / "no_such_dir" / "x.png").string();
  try {
    write_trajectory_png(bad, synthetic_run());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fire_livwo::app
