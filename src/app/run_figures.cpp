// The run report as PNG figures (see run_figures.hpp).
#include "run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fire_livwo::app {

std::vector<ModeInterval> mode_intervals(const std::vector<FigureFrame>& frames) {
  std::vector<ModeInterval> out;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const FigureFrame& f = frames[i];
    if (out.empty() || out.back().mode != f.mode) {
      if (!out.empty()) {
        out.back().t_end = f.t;
        out.back().s_end = f.s;
      }
      ModeInterval m;
      m.mode = f.mode;
      m.t_start = f.t;
      m.s_start = f.s;
      m.first = i;
      out.push_back(m);
    }
    ++out.back().frames;
  }
  if (!out.empty()) {
    out.back().t_end = frames.back().t;
    out.back().s_end = frames.back().s;
  }
  return out;
}

std::string nominal_mode(const std::vector<FigureFrame>& frames) {
  std::map<std::string, std::size_t> count;
  for (const FigureFrame& f : frames) ++count[f.mode];
  if (count.empty()) return "";
  if (count.count("base")) return "base";
  if (count.count("lio")) return "lio";
  std::string best;
  std::size_t n = 0;
  for (const auto& [mode, k] : count) {
    if (k > n) best = mode, n = k;
  }
  return best;
}

namespace {

struct ModeStyle {
  const char* mode;
  Bgr line, shade;
};

// tab10-like line colours; pale fills of the same hue for the shaded intervals.
constexpr ModeStyle kModeStyles[] = {
    {"full", {40, 39, 214}, {215, 215, 250}},   {"base", {180, 119, 31}, {245, 225, 205}},
    {"livr", {189, 103, 148}, {240, 215, 230}}, {"livw", {14, 127, 255}, {170, 235, 255}},
    {"livrw", {34, 189, 188}, {200, 240, 240}}, {"lio", {44, 160, 44}, {205, 240, 205}},
    {"rio", {75, 86, 140}, {210, 215, 235}},    {"all", {194, 119, 227}, {245, 220, 250}},
};

cv::Scalar sc(const Bgr& c) { return cv::Scalar(c.b, c.g, c.r); }

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kAxisGrey(90, 90, 90),
    kWhite(255, 255, 255), kAfterFailure(236, 236, 236);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFont = 0.5, kLabelFont = 0.6, kTitleFont = 0.75;

/// A finite range [lo, hi] grown from samples; degenerate ranges widened.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  /// Padded by `pad` of the span; a single value becomes ±max(min_half, 5 %).
  Range padded(double pad, double min_half) const {
    Range r = *this;
    if (r.empty()) r.lo = 0.0, r.hi = 1.0;
    const double span = r.hi - r.lo;
    if (span < 2.0 * min_half) {
      const double c = 0.5 * (r.lo + r.hi);
      const double h = std::max(min_half, 0.05 * std::abs(c));
      r.lo = c - h, r.hi = c + h;
    } else {
      r.lo -= pad * span, r.hi += pad * span;
    }
    return r;
  }
};

/// A "nice" tick step (1, 2, 5 · 10^k) giving at most about `max_ticks` ticks over `span`.
double nice_step(double span, int max_ticks) {
  const double raw = span / std::max(1, max_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (std::abs(v) < 0.5 * step) v = 0.0;  // no "-0"
  std::snprintf(buf, sizeof(buf), "%.*f", std::clamp(decimals, 0, 6), v);
  return buf;
}

int to_px(double v) { return static_cast<int>(std::lround(std::clamp(v, -1e5, 1e5))); }

cv::Point point_px(const PlotAxes& a, double x, double y) {
  return {to_px(a.px_x(x)), to_px(a.px_y(y))};
}

cv::Rect area_of(const PlotAxes& a) { return {a.left, a.top, a.width, a.height}; }

int text_width(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline).width;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale,
          const cv::Scalar& colour = kBlack, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

/// Text rotated by 90° (reading upwards), centred on `centre`.
void vertical_text(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &baseline);
  cv::Mat strip(sz.height + baseline + 4, sz.width + 4, CV_8UC3, kWhite);
  text(strip, s, {2, sz.height + 2}, scale);
  cv::Mat up;
  cv::rotate(strip, up, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst(centre.x - up.cols / 2, centre.y - up.rows / 2, up.cols, up.rows);
  const cv::Rect clipped = dst & cv::Rect(0, 0, img.cols, img.rows);
  if (clipped.area() == 0) return;
  up(cv::Rect(clipped.x - dst.x, clipped.y - dst.y, clipped.width, clipped.height))
      .copyTo(img(clipped));
}

void dashed_line(cv::Mat& img, cv::Point a, cv::Point b, const cv::Scalar& colour, int thickness,
                 int dash = 12, int gap = 7) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (len < 1.0) return;
  const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
  for (double d = 0.0; d < len; d += dash + gap) {
    const double e = std::min(len, d + dash);
    cv::line(img, {to_px(a.x + ux * d), to_px(a.y + uy * d)},
             {to_px(a.x + ux * e), to_px(a.y + uy * e)}, colour, thickness, cv::LINE_8);
  }
}

void cross(cv::Mat& img, cv::Point c, const cv::Scalar& colour, int half = 9, int thickness = 3) {
  cv::line(img, c + cv::Point(-half, -half), c + cv::Point(half, half), colour, thickness);
  cv::line(img, c + cv::Point(-half, half), c + cv::Point(half, -half), colour, thickness);
}

/// A segment clipped to the plot area (so that nothing spills over the axes).
void clipped_line(cv::Mat& img, const PlotAxes& a, cv::Point p, cv::Point q,
                  const cv::Scalar& colour, int thickness) {
  if (!cv::clipLine(area_of(a), p, q)) return;
  cv::line(img, p, q, colour, thickness, cv::LINE_8);
}

/// A polyline through (x[i], y[i]); non-finite points break it.
void series(cv::Mat& img, const PlotAxes& a, const std::vector<double>& x,
            const std::vector<double>& y, const cv::Scalar& colour, int thickness) {
  bool have = false;
  cv::Point last;
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      have = false;
      continue;
    }
    const cv::Point p = point_px(a, x[i], y[i]);
    if (have) {
      clipped_line(img, a, last, p, colour, thickness);
    } else if (area_of(a).contains(p)) {
      cv::circle(img, p, thickness / 2, colour, cv::FILLED, cv::LINE_8);
    }
    last = p, have = true;
  }
}

/// Frame, grid, ticks and labels of one plot area.
void draw_axes(cv::Mat& img, const PlotAxes& a, const std::string& x_label,
               const std::string& y_label, bool x_ticks_labelled = true, bool y_ticks = true) {
  const cv::Rect r = area_of(a);
  // x ticks
  const int max_x_ticks = std::max(3, a.width / 80);
  const double xs = nice_step(a.x_max - a.x_min, max_x_ticks);
  for (double v = std::ceil(a.x_min / xs) * xs; v <= a.x_max + 1e-9 * xs; v += xs) {
    const int px = to_px(a.px_x(v));
    cv::line(img, {px, r.y}, {px, r.y + r.height}, kGrid, 1);
    cv::line(img, {px, r.y + r.height}, {px, r.y + r.height + 5}, kAxisGrey, 1);
    if (x_ticks_labelled) {
      const std::string l = tick_label(v, xs);
      text(img, l, {px - text_width(l, kTickFont) / 2, r.y + r.height + 22}, kTickFont);
    }
  }
  // y ticks
  if (!y_ticks) {
  } else if (a.log_y) {
    const int d0 = static_cast<int>(std::floor(a.y_min)), d1 = static_cast<int>(std::ceil(a.y_max));
    const bool minor = d1 - d0 <= 3;
    for (int d = d0; d <= d1; ++d) {
      for (int m = 1; m <= (minor ? 9 : 1); ++m) {
        const double v = d + std::log10(static_cast<double>(m));
        if (v < a.y_min - 1e-9 || v > a.y_max + 1e-9) continue;
        const int py = to_px(a.px_y(std::pow(10.0, v)));
        cv::line(img, {r.x, py}, {r.x + r.width, py}, m == 1 ? kGrid : cv::Scalar(242, 242, 242),
                 1);
        cv::line(img, {r.x - (m == 1 ? 6 : 3), py}, {r.x, py}, kAxisGrey, 1);
        if (m == 1 || m == 2 || m == 5) {
          char buf[32];
          const double val = std::pow(10.0, v);
          if (val >= 1e5 || val < 1e-2) {
            std::snprintf(buf, sizeof(buf), "%.0e", val);
          } else {
            std::snprintf(buf, sizeof(buf), "%g", val);
          }
          text(img, buf, {r.x - 10 - text_width(buf, kTickFont), py + 6}, kTickFont);
        }
      }
    }
  } else {
    const int max_y_ticks = std::max(3, a.height / 45);
    const double ys = nice_step(a.y_max - a.y_min, max_y_ticks);
    for (double v = std::ceil(a.y_min / ys) * ys; v <= a.y_max + 1e-9 * ys; v += ys) {
      const int py = to_px(a.px_y(v));
      cv::line(img, {r.x, py}, {r.x + r.width, py}, kGrid, 1);
      cv::line(img, {r.x - 5, py}, {r.x, py}, kAxisGrey, 1);
      const std::string l = tick_label(v, ys);
      text(img, l, {r.x - 10 - text_width(l, kTickFont), py + 6}, kTickFont);
    }
  }
  cv::rectangle(img, r, kAxisGrey, 1);
  if (!x_label.empty()) {
    text(img, x_label,
         {r.x + r.width / 2 - text_width(x_label, kLabelFont) / 2,
          r.y + r.height + (x_ticks_labelled ? 46 : 24)},
         kLabelFont);
  }
  if (!y_label.empty()) vertical_text(img, y_label, {r.x - 62, r.y + r.height / 2}, kLabelFont);
}

/// The width a legend entry takes (its mark, its text and the gap after it).
int legend_entry_width(const std::string& label) { return 32 + text_width(label, kTickFont) + 22; }

/// A legend entry: a short line (or a box when `box`) and its text; returns the x after it.
int legend_entry(cv::Mat& img, int x, int y, const cv::Scalar& colour, const std::string& label,
                 bool box = false, int thickness = 3) {
  if (box) {
    cv::rectangle(img, cv::Rect(x, y - 12, 26, 14), colour, cv::FILLED);
    cv::rectangle(img, cv::Rect(x, y - 12, 26, 14), kAxisGrey, 1);
  } else {
    cv::line(img, {x, y - 5}, {x + 26, y - 5}, colour, thickness);
  }
  text(img, label, {x + 32, y}, kTickFont);
  return x + legend_entry_width(label);
}

/// A legend laid out in rows: an entry that would cross the figure's right margin starts a new
/// row (8 modes with their scores do not fit in one row of a 1400 px figure).
struct LegendCursor {
  int x = 20;
  int y = 64;
  int rows = 1;
  static constexpr int kRowHeight = 26;
  /// Moves to a new row when `width` more pixels do not fit before `right`.
  void fit(int width, int right) {
    if (x > 20 && x + width > right) x = 20, y += kRowHeight, ++rows;
  }
  /// Extra height the rows below the first take.
  int extra_height() const { return (rows - 1) * kRowHeight; }
};

void no_data(cv::Mat& img, const PlotAxes& a, const std::string& why) {
  const int w = text_width(why, kLabelFont);
  text(img, why, {a.left + a.width / 2 - w / 2, a.top + a.height / 2}, kLabelFont, kAxisGrey);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

/// The frames a figure plots: up to the failure.
std::size_t plotted_frames(const FigureRun& run) {
  if (!run.failed || !std::isfinite(run.failure_t)) return run.frames.size();
  std::size_t n = 0;
  while (n < run.frames.size() && run.frames[n].t <= run.failure_t) ++n;
  return n;
}

bool finite_xy(const Eigen::Vector3d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

/// The last plotted frame with a finite position (where × goes), or -1.
long failure_frame(const FigureRun& run) {
  if (!run.failed) return -1;
  for (std::size_t n = plotted_frames(run); n > 0; --n) {
    if (finite_xy(run.frames[n - 1].p)) return static_cast<long>(n - 1);
  }
  return -1;
}

std::string result_text(const FigureRun& run) {
  std::string s;
  if (run.frames.empty()) {
    s = "no frames";
  } else if (run.failed) {
    s = "FAILED at t = " + fmt("%.1f", run.failure_t) + " s";
    const long f = failure_frame(run);
    if (f >= 0 && std::isfinite(run.frames[static_cast<std::size_t>(f)].s)) {
      s += ", s = " + fmt("%.1f", run.frames[static_cast<std::size_t>(f)].s) + " m";
    }
  } else {
    s = "completed";
  }
  if (std::isfinite(run.avg_err_m)) s += ", AvgErr " + fmt("%.3f", run.avg_err_m) + " m";
  return s;
}

PlotAxes make_axes(cv::Rect r, Range x, Range y, bool log_y = false) {
  PlotAxes a;
  a.left = r.x, a.top = r.y, a.width = r.width, a.height = r.height;
  a.x_min = x.lo, a.x_max = x.hi, a.y_min = y.lo, a.y_max = y.hi, a.log_y = log_y;
  return a;
}

/// Equal-scale axes: the data range centred in the area, the looser direction widened.
PlotAxes equal_axes(cv::Rect r, Range x, Range y) {
  x = x.padded(0.04, 1.0), y = y.padded(0.04, 1.0);
  const double scale = std::min(r.width / (x.hi - x.lo), r.height / (y.hi - y.lo));
  const double cx = 0.5 * (x.lo + x.hi), cy = 0.5 * (y.lo + y.hi);
  const double hx = 0.5 * r.width / scale, hy = 0.5 * r.height / scale;
  Range ex, ey;
  ex.lo = cx - hx, ex.hi = cx + hx, ey.lo = cy - hy, ey.hi = cy + hy;
  return make_axes(r, ex, ey);
}

struct Series {
  std::vector<double> t, x, y;
};

/// The estimate's series up to the failure, and the truth's over the whole run.
void collect(const FigureRun& run, Series& est, Series& truth) {
  const std::size_t n = plotted_frames(run);
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const FigureFrame& f = run.frames[i];
    if (i < n) {
      const bool ok = finite_xy(f.p) && std::isfinite(f.t);
      est.t.push_back(f.t);
      est.x.push_back(ok ? f.p.x() : std::numeric_limits<double>::quiet_NaN());
      est.y.push_back(ok ? f.p.y() : std::numeric_limits<double>::quiet_NaN());
    }
    truth.t.push_back(f.t);
    truth.x.push_back(f.p_true.x());
    truth.y.push_back(f.p_true.y());
  }
}

void write_png(const std::string& path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write figure '" + path + "'");
}

TrajectoryFigure draw_trajectories(const std::string& path, const std::vector<FigureRun>& runs,
                                   bool per_mode_colours) {
  TrajectoryFigure fig;
  cv::Mat img(kFigureHeight, kFigureWidth, CV_8UC3, kWhite);
  std::vector<Series> est(runs.size());
  Series truth;
  bool truth_taken = false;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Series t;
    collect(runs[k], est[k], t);
    if (!truth_taken &&
        std::any_of(t.x.begin(), t.x.end(), [](double v) { return std::isfinite(v); })) {
      truth = std::move(t);
      truth_taken = true;
    }
  }
  Range rx, ry, rt;
  std::size_t finite_points = 0;
  const auto add = [&](const Series& s) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.t[i])) continue;
      rx.add(s.x[i]), ry.add(s.y[i]), rt.add(s.t[i]);
      ++finite_points;
    }
  };
  for (const Series& s : est) add(s);
  const std::size_t estimate_points = finite_points;
  add(truth);
  for (const FigureRun& r : runs) {
    for (const FigureFrame& f : r.frames) rt.add(f.t);
  }

  // Title and legend.
  std::string title;
  if (runs.size() == 1) {
    title = "fire_livwo run --mode " + runs[0].mode + "   " + runs[0].source + "   " +
            result_text(runs[0]);
  } else {
    title = "fire_livwo run --modes: " + std::to_string(runs.size()) + " modes   " +
            (runs.empty() ? std::string() : runs[0].source);
  }
  text(img, title, {20, 32}, kTitleFont, kBlack, 2);
  LegendCursor lc;
  const int legend_right = kFigureWidth - 20;
  const auto entry = [&](const cv::Scalar& colour, const std::string& label) {
    lc.fit(legend_entry_width(label), legend_right);
    lc.x = legend_entry(img, lc.x, lc.y, colour, label);
  };
  if (truth_taken) entry(sc(FigureColours::kTruth), "ground truth");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Bgr c = per_mode_colours ? mode_colour(runs[k].mode) : FigureColours::kEstimate;
    std::string label = per_mode_colours ? runs[k].mode : "estimate (" + runs[k].mode + ")";
    if (per_mode_colours) {
      if (runs[k].failed) {
        label += " failed";
        const long f = failure_frame(runs[k]);
        if (f >= 0 && std::isfinite(runs[k].frames[static_cast<std::size_t>(f)].s)) {
          label += " at " + fmt("%.0f", runs[k].frames[static_cast<std::size_t>(f)].s) + " m";
        }
      } else if (std::isfinite(runs[k].avg_err_m)) {
        label += " " + fmt("%.2f", runs[k].avg_err_m) + " m";
      }
    }
    entry(sc(c), label);
  }
  lc.fit(22 + text_width("start", kTickFont) + 22, legend_right);
  cv::circle(img, {lc.x + 8, lc.y - 5}, 6, sc(FigureColours::kTruth), 2, cv::LINE_8);
  text(img, "start", {lc.x + 22, lc.y}, kTickFont);
  lc.x += 22 + text_width("start", kTickFont) + 22;
  if (std::any_of(runs.begin(), runs.end(), [](const FigureRun& r) { return r.failed; })) {
    lc.fit(22 + text_width("failure", kTickFont), legend_right);
    cross(img, {lc.x + 8, lc.y - 5}, per_mode_colours ? kBlack : sc(FigureColours::kFailure), 6, 2);
    text(img, "failure", {lc.x + 22, lc.y}, kTickFont);
  }

  // Layout: a wide route gets the top view across the figure with x(t), y(t) side by side
  // below it; a compact one gets the top view on the left and x(t), y(t) stacked on the right.
  const Range px = rx.padded(0.04, 1.0), py = ry.padded(0.04, 1.0);
  const double aspect = (px.hi - px.lo) / (py.hi - py.lo);
  constexpr int kLeft = 90, kRight = 30, kBottom = 70, kGap = 80;
  const int kTop = 95 + lc.extra_height();  // below the legend's rows
  cv::Rect r_top, r_x, r_y;
  if (aspect > 2.2) {
    const int w = kFigureWidth - kLeft - kRight;
    const int h = std::clamp(static_cast<int>(w / aspect), 180, 400);
    r_top = {kLeft, kTop, w, h};
    const int y2 = kTop + h + kGap;
    const int h2 = kFigureHeight - y2 - kBottom;
    const int w2 = (w - kGap - 10) / 2;
    r_x = {kLeft, y2, w2, h2};
    r_y = {kLeft + w2 + kGap + 10, y2, w2, h2};
  } else {
    const int h = kFigureHeight - kTop - kBottom;
    const int w = std::min(h, 700);
    r_top = {kLeft, kTop, w, h};
    const int x2 = kLeft + w + kGap + 20;
    const int w2 = kFigureWidth - x2 - kRight;
    const int h2 = (h - kGap) / 2;
    r_x = {x2, kTop, w2, h2};
    r_y = {x2, kTop + h2 + kGap, w2, h2};
  }
  fig.top_view = equal_axes(r_top, rx, ry);
  Range tr = rt.padded(0.0, 0.5);
  if (tr.lo > 0.0 && tr.lo < 0.05 * (tr.hi - tr.lo)) tr.lo = 0.0;  // time from 0 when it nearly is
  Range xr = rx, yr = ry;
  fig.x_t = make_axes(r_x, tr, xr.padded(0.05, 0.5));
  fig.y_t = make_axes(r_y, tr, yr.padded(0.05, 0.5));
  draw_axes(img, fig.top_view, "x [m]", "y [m]");
  draw_axes(img, fig.x_t, "t [s]", "x [m]");
  draw_axes(img, fig.y_t, "t [s]", "y [m]");

  if (runs.empty() || rt.empty()) {
    fig.note = "no frames: nothing to plot";
  } else if (estimate_points == 0) {
    fig.note = "no frame with a finite estimated position: nothing of the estimate plotted";
  }
  if (!fig.note.empty()) no_data(img, fig.top_view, fig.note);

  // Truth under the estimates; the estimates in reverse so that the first run is on top.
  if (truth_taken) {
    series(img, fig.top_view, truth.x, truth.y, sc(FigureColours::kTruth), 3);
    series(img, fig.x_t, truth.t, truth.x, sc(FigureColours::kTruth), 3);
    series(img, fig.y_t, truth.t, truth.y, sc(FigureColours::kTruth), 3);
  }
  for (std::size_t k = runs.size(); k-- > 0;) {
    const cv::Scalar c =
        sc(per_mode_colours ? mode_colour(runs[k].mode) : FigureColours::kEstimate);
    series(img, fig.top_view, est[k].x, est[k].y, c, 2);
    series(img, fig.x_t, est[k].t, est[k].x, c, 2);
    series(img, fig.y_t, est[k].t, est[k].y, c, 2);
  }
  // Start ○ (the first finite estimate), failure × (the last plotted one).
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (std::size_t i = 0; i < est[k].x.size(); ++i) {
      if (!std::isfinite(est[k].x[i]) || !std::isfinite(est[k].y[i])) continue;
      cv::circle(img, point_px(fig.top_view, est[k].x[i], est[k].y[i]), 7,
                 sc(FigureColours::kTruth), 2, cv::LINE_8);
      break;
    }
    const long f = failure_frame(runs[k]);
    if (f < 0) continue;
    const FigureFrame& ff = runs[k].frames[static_cast<std::size_t>(f)];
    const cv::Scalar c =
        per_mode_colours ? sc(mode_colour(runs[k].mode)) : sc(FigureColours::kFailure);
    cross(img, point_px(fig.top_view, ff.p.x(), ff.p.y()), c);
    cross(img, point_px(fig.x_t, ff.t, ff.p.x()), c, 7, 2);
    cross(img, point_px(fig.y_t, ff.t, ff.p.y()), c, 7, 2);
  }
  if (runs.size() == 1 && runs[0].failed) {
    const std::string why = "failure: " + runs[0].failure_reason;
    text(img, why, {std::max(lc.x + 120, kFigureWidth - kRight - text_width(why, kTickFont)), lc.y},
         kTickFont, sc(FigureColours::kFailure));
  }
  write_png(path, img);
  return fig;
}

}  // namespace

Bgr mode_colour(const std::string& mode) {
  for (const ModeStyle& s : kModeStyles) {
    if (mode == s.mode) return s.line;
  }
  return {127, 127, 127};
}

Bgr mode_shade(const std::string& mode) {
  for (const ModeStyle& s : kModeStyles) {
    if (mode == s.mode) return s.shade;
  }
  return {220, 220, 220};
}

double PlotAxes::px_x(double x) const { return left + (x - x_min) / (x_max - x_min) * width; }

double PlotAxes::px_y(double y) const {
  const double v = log_y ? (y > 0.0 ? std::log10(y) : -std::numeric_limits<double>::infinity()) : y;
  return top + height - (v - y_min) / (y_max - y_min) * height;
}

TrajectoryFigure write_trajectory_png(const std::string& path, const FigureRun& run) {
  return draw_trajectories(path, {run}, false);
}

TrajectoryFigure write_trajectories_png(const std::string& path,
                                        const std::vector<FigureRun>& runs) {
  return draw_trajectories(path, runs, true);
}

DegeneracyFigure write_degeneracy_png(const std::string& path, const FigureRun& run) {
  DegeneracyFigure fig;
  cv::Mat img(kFigureHeight, kFigureWidth, CV_8UC3, kWhite);
  const std::vector<FigureFrame>& fr = run.frames;
  fig.against_s =
      std::any_of(fr.begin(), fr.end(), [](const FigureFrame& f) { return std::isfinite(f.s); });
  const auto xof = [&](const FigureFrame& f) { return fig.against_s ? f.s : f.t; };
  const std::size_t n = plotted_frames(run);
  Range rx, rg, rv;
  double threshold = std::numeric_limits<double>::quiet_NaN();
  bool camera = false, any_inf = false;
  for (std::size_t i = 0; i < fr.size(); ++i) {
    rx.add(xof(fr[i]));
    if (i >= n) continue;
    if (std::isfinite(fr[i].o_g) && fr[i].o_g > 0.0) rg.add(std::log10(fr[i].o_g));
    any_inf = any_inf || (std::isinf(fr[i].o_g) && fr[i].o_g > 0.0);
    if (std::isfinite(fr[i].o_g_threshold) && fr[i].o_g_threshold > 0.0) {
      threshold = fr[i].o_g_threshold;
    }
    camera = camera || std::isfinite(fr[i].o_v);
  }
  const bool have_o_g = !rg.empty() || any_inf;
  if (std::isfinite(threshold)) rg.add(std::log10(threshold));
  if (rg.empty()) rg.add(0.0), rg.add(2.0);
  Range lg;
  lg.lo = std::floor(rg.lo - 0.05), lg.hi = std::ceil(rg.hi + 0.05);
  if (any_inf) lg.hi = std::max(lg.hi, rg.hi + 0.5);  // room above the finite values for ∞
  lg.lo = std::max(lg.lo, -3.0), lg.hi = std::min(std::max(lg.hi, lg.lo + 1.0), 8.0);

  // Title and legend.
  std::string title =
      "fire_livwo run --mode " + run.mode + "   " + run.source + "   " + result_text(run);
  text(img, title, {20, 32}, kTitleFont, kBlack, 2);
  const std::string nominal = nominal_mode(fr);
  std::vector<ModeInterval> intervals = mode_intervals(
      std::vector<FigureFrame>(fr.begin(), fr.begin() + static_cast<std::ptrdiff_t>(n)));
  const bool switching = intervals.size() > 1;
  std::vector<std::string> shaded_modes;
  for (const ModeInterval& m : intervals) {
    if (!switching || m.mode == nominal) continue;
    fig.shaded.push_back(m);
    if (std::find(shaded_modes.begin(), shaded_modes.end(), m.mode) == shaded_modes.end()) {
      shaded_modes.push_back(m.mode);
    }
  }
  std::sort(shaded_modes.begin(), shaded_modes.end());
  LegendCursor lc;
  const int legend_right = kFigureWidth - 20;
  const auto entry = [&](const cv::Scalar& colour, const std::string& label, bool box) {
    lc.fit(legend_entry_width(label), legend_right);
    lc.x = legend_entry(img, lc.x, lc.y, colour, label, box);
  };
  entry(sc(FigureColours::kOg), "O_G", false);
  if (camera) entry(sc(FigureColours::kOv), "O_V", false);
  {
    lc.fit(legend_entry_width("threshold"), legend_right);
    dashed_line(img, {lc.x, lc.y - 5}, {lc.x + 26, lc.y - 5}, sc(FigureColours::kThreshold), 2, 8,
                4);
    text(img, "threshold", {lc.x + 32, lc.y}, kTickFont);
    lc.x += legend_entry_width("threshold");
  }
  for (const std::string& m : shaded_modes) entry(sc(mode_shade(m)), "mode " + m, true);
  if (switching) entry(kWhite, "mode " + nominal + " (nominal)", true);
  const bool truth_bars =
      fig.against_s && (!run.truth_degenerate.empty() || !run.truth_smoke.empty());
  if (truth_bars) entry(sc(FigureColours::kTruthBar), "truth (simulator)", true);
  entry(sc(FigureColours::kDegraded), "degraded", true);
  entry(sc(FigureColours::kLost), "lost", true);

  // Layout: O_G (and O_V) panels over one x axis, the tracking strip at the bottom.
  constexpr int kLeft = 90, kRight = 30, kStrip = 22, kGap = 18, kBottom = 70;
  const int kTop = 95 + lc.extra_height();  // below the legend's rows
  const int w = kFigureWidth - kLeft - kRight;
  const int avail = kFigureHeight - kTop - kBottom - kStrip - kGap * (camera ? 2 : 1);
  const int h_g = camera ? avail * 55 / 100 : avail;
  const int h_v = avail - h_g;
  Range xr = rx.padded(0.0, 0.5);
  fig.o_g = make_axes({kLeft, kTop, w, h_g}, xr, lg, true);
  if (camera) {
    Range vr;
    vr.lo = 0.0, vr.hi = 1.0;
    fig.o_v = make_axes({kLeft, kTop + h_g + kGap, w, h_v}, xr, vr);
  }
  Range sr;
  sr.lo = 0.0, sr.hi = 1.0;
  fig.tracking = make_axes({kLeft, kFigureHeight - kBottom - kStrip, w, kStrip}, xr, sr);

  // Shading first (under the grid and the data), then "after the failure" in grey.
  const auto span_px = [&](const PlotAxes& a, double x0, double x1, const cv::Scalar& c) {
    const int p0 = std::clamp(to_px(a.px_x(x0)), a.left, a.left + a.width);
    const int p1 = std::clamp(to_px(a.px_x(x1)), a.left, a.left + a.width);
    if (p1 > p0) cv::rectangle(img, cv::Rect(p0, a.top, p1 - p0, a.height), c, cv::FILLED);
  };
  const auto ix0 = [&](const ModeInterval& m) { return fig.against_s ? m.s_start : m.t_start; };
  const auto ix1 = [&](const ModeInterval& m) { return fig.against_s ? m.s_end : m.t_end; };
  for (const ModeInterval& m : fig.shaded) {
    for (const PlotAxes* a : {&fig.o_g, &fig.o_v}) {
      if (a->valid()) span_px(*a, ix0(m), ix1(m), sc(mode_shade(m.mode)));
    }
  }
  double x_fail = std::numeric_limits<double>::quiet_NaN();
  if (run.failed && n > 0) x_fail = xof(fr[n - 1]);
  if (std::isfinite(x_fail)) {
    for (const PlotAxes* a : {&fig.o_g, &fig.o_v}) {
      if (a->valid()) span_px(*a, x_fail, a->x_max, kAfterFailure);
    }
  }
  // The simulator's truth as a bar along the bottom of its panel, over the shading: where the
  // policy's flag should be set (switch_score.hpp), to read the switches against.
  if (truth_bars) {
    constexpr int kBar = 9;
    const auto bars = [&](const PlotAxes& a, const std::vector<PathInterval>& truth) {
      if (!a.valid()) return;
      for (const PathInterval& iv : truth) {
        const int p0 = std::clamp(to_px(a.px_x(iv.s_start)), a.left, a.left + a.width);
        const int p1 = std::clamp(to_px(a.px_x(iv.s_end)), a.left, a.left + a.width);
        if (p1 <= p0) continue;
        cv::rectangle(img, cv::Rect(p0, a.top + a.height - kBar, p1 - p0, kBar),
                      sc(FigureColours::kTruthBar), cv::FILLED);
        ++fig.truth_bars;
      }
    };
    bars(fig.o_g, run.truth_degenerate);
    bars(fig.o_v, run.truth_smoke);
  }
  const std::string x_label = fig.against_s ? "path position s [m]" : "t [s]";
  draw_axes(img, fig.o_g, "", "O_G (log)", false);
  if (camera) draw_axes(img, fig.o_v, "", "O_V", false);
  // Interval labels at the top of the O_G panel, where there is room.
  for (const ModeInterval& m : fig.shaded) {
    const int p0 = to_px(fig.o_g.px_x(ix0(m))), p1 = to_px(fig.o_g.px_x(ix1(m)));
    const int tw = text_width(m.mode, kTickFont);
    if (p1 - p0 >= tw + 6) text(img, m.mode, {(p0 + p1) / 2 - tw / 2, fig.o_g.top + 18}, kTickFont);
  }

  if (fr.empty() || rx.empty()) {
    fig.note = "no frames: nothing to plot";
  } else if (!have_o_g) {
    fig.note = "no O_G (no geometric channel evaluated)";
  }
  if (!fig.note.empty()) no_data(img, fig.o_g, fig.note);

  // Thresholds, then the scores (∞ drawn at the top edge).
  if (std::isfinite(threshold)) {
    const int py = to_px(fig.o_g.px_y(threshold));
    dashed_line(img, {fig.o_g.left, py}, {fig.o_g.left + fig.o_g.width, py},
                sc(FigureColours::kThreshold), 2);
  }
  {
    std::vector<double> x, y;
    for (std::size_t i = 0; i < n; ++i) {
      x.push_back(xof(fr[i]));
      const double g = fr[i].o_g;
      // ∞ (a direction without information) at the top edge; O_G <= 0 is not a score.
      y.push_back(std::isinf(g) && g > 0.0 ? std::pow(10.0, fig.o_g.y_max)
                  : g > 0.0                ? g
                                           : std::numeric_limits<double>::quiet_NaN());
    }
    series(img, fig.o_g, x, y, sc(FigureColours::kOg), 2);
  }
  if (camera) {
    const int py = to_px(fig.o_v.px_y(run.o_v_threshold));
    dashed_line(img, {fig.o_v.left, py}, {fig.o_v.left + fig.o_v.width, py},
                sc(FigureColours::kThreshold), 2);
    std::vector<double> x, y;
    for (std::size_t i = 0; i < n; ++i) x.push_back(xof(fr[i])), y.push_back(fr[i].o_v);
    series(img, fig.o_v, x, y, sc(FigureColours::kOv), 2);
  }
  // Threshold labels over the data, on a white box.
  const auto threshold_label = [&](const PlotAxes& a, double value, const std::string& name) {
    const std::string l = name + " th = " + fmt("%g", value);
    const int tw = text_width(l, kTickFont);
    const cv::Point at(a.left + a.width - tw - 8, to_px(a.px_y(value)) - 8);
    cv::rectangle(img, cv::Rect(at.x - 3, at.y - 15, tw + 6, 19), kWhite, cv::FILLED);
    text(img, l, at, kTickFont, sc(FigureColours::kThreshold));
  };
  if (std::isfinite(threshold)) threshold_label(fig.o_g, threshold, "O_G");
  if (camera) threshold_label(fig.o_v, run.o_v_threshold, "O_V");

  // Tracking strip: each frame's state up to the next frame.
  {
    const PlotAxes& a = fig.tracking;
    for (std::size_t i = 0; i < n; ++i) {
      const double x0 = xof(fr[i]);
      const double x1 = i + 1 < n ? xof(fr[i + 1]) : x0;
      if (!std::isfinite(x0) || !std::isfinite(x1)) continue;
      const Bgr c = fr[i].tracking == "lost"       ? FigureColours::kLost
                    : fr[i].tracking == "degraded" ? FigureColours::kDegraded
                                                   : FigureColours::kTracking;
      const int p0 = std::clamp(to_px(a.px_x(x0)), a.left, a.left + a.width);
      const int p1 = std::clamp(std::max(to_px(a.px_x(x1)), p0 + 1), a.left, a.left + a.width);
      cv::rectangle(img, cv::Rect(p0, a.top, p1 - p0, a.height), sc(c), cv::FILLED);
    }
    if (std::isfinite(x_fail)) span_px(a, x_fail, a.x_max, kAfterFailure);
    draw_axes(img, a, x_label, "", true, false);
    const std::string l = "tracking";
    text(img, l, {a.left - 8 - text_width(l, kTickFont), a.top + 16}, kTickFont);
  }
  // Failure: a red line through every panel and × on it.
  if (std::isfinite(x_fail)) {
    for (const PlotAxes* a : {&fig.o_g, &fig.o_v, &fig.tracking}) {
      if (!a->valid()) continue;
      const int px = to_px(a->px_x(x_fail));
      cv::line(img, {px, a->top}, {px, a->top + a->height}, sc(FigureColours::kFailure), 2);
    }
    const int px = to_px(fig.o_g.px_x(x_fail));
    cross(img, {px, fig.o_g.top + 40}, sc(FigureColours::kFailure));
    const std::string l = "failure: " + run.failure_reason, l2 = "after the failure: not scored";
    const int right = fig.o_g.left + fig.o_g.width;
    const auto at = [&](const std::string& t) {
      const int tw = text_width(t, kTickFont);
      return px + 14 + tw <= right ? px + 14 : std::max(fig.o_g.left + 4, px - 14 - tw);
    };
    text(img, l, {at(l), fig.o_g.top + 46}, kTickFont, sc(FigureColours::kFailure));
    text(img, l2, {at(l2), fig.o_g.top + 70}, kTickFont, kAxisGrey);
  }
  write_png(path, img);
  return fig;
}

}  // namespace fire_livwo::app
