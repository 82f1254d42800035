#include "switch_score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include <fire_livwo/eval/metrics_json.hpp>

namespace fire_livwo::app {
namespace {
std::string intervals_json(const std::vector<PathInterval>& v) {
  std::ostringstream js;
  js << "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    js << (i ? ", " : "") << "{\"s_start\": " << json_number(v[i].s_start)
       << ", \"s_end\": " << json_number(v[i].s_end)
       << ", \"open_start\": " << (v[i].open_start ? "true" : "false")
       << ", \"open_end\": " << (v[i].open_end ? "true" : "false") << "}";
  }
  js << "]";
  return js.str();
}

/// The truth's flag from one reading per conditions row, through the policy's band: set when
/// the reading is beyond `threshold` (below it when `degraded_below`, else at or above it), clear
/// again past `clear_at` — the policy's rule without its frame counts. NaN readings are skipped.
struct TruthBand {
  std::function<double(const ConditionSample&)> reading;
  bool degraded_below = true;
  double threshold = 0.0;
  double clear_at = 0.0;
};

/// The frames' flag (`flag`, after hysteresis) against the truth's, over the run's time span.
std::optional<BoundaryScore> score_against_truth(const FigureRun& run,
                                                 const std::vector<ConditionSample>& truth,
                                                 const TruthBand& band, int FigureFrame::*flag,
                                                 double tolerance_m) {
  if (truth.empty() || run.frames.empty()) return std::nullopt;
  std::vector<double> s_det, s_true;
  std::vector<bool> detected, degraded;
  for (const FigureFrame& f : run.frames) {
    s_det.push_back(f.s);
    detected.push_back(f.*flag != 0);
  }
  const double t0 = run.frames.front().t, t1 = run.frames.back().t;
  bool on = false;
  for (const ConditionSample& c : truth) {
    const double x = band.reading(c);
    if (c.t < t0 || c.t > t1 || std::isnan(x)) continue;
    const bool beyond = band.degraded_below ? x < band.threshold : x >= band.threshold;
    const bool back = band.degraded_below ? x > band.clear_at : x < band.clear_at;
    on = on ? !back : beyond;
    s_true.push_back(c.s);
    degraded.push_back(on);
  }
  if (s_true.empty()) return std::nullopt;
  return score_boundaries(flagged_intervals(s_true, degraded), flagged_intervals(s_det, detected),
                          tolerance_m);
}
}  // namespace

std::optional<BoundaryScore> visual_boundary_score(const FigureRun& run,
                                                   const std::vector<ConditionSample>& truth,
                                                   double o_v_threshold, double hysteresis,
                                                   double tolerance_m) {
  const bool any_image = std::any_of(run.frames.begin(), run.frames.end(),
                                     [](const FigureFrame& f) { return std::isfinite(f.o_v); });
  if (!any_image) return std::nullopt;
  // Degraded below the threshold, clear again above threshold·(1 + hysteresis).
  const TruthBand band{[](const ConditionSample& c) { return c.camera_mean_transmittance; }, true,
                       o_v_threshold, o_v_threshold * (1.0 + hysteresis)};
  return score_against_truth(run, truth, band, &FigureFrame::d_v, tolerance_m);
}

std::optional<BoundaryScore> geometric_boundary_score(const FigureRun& run,
                                                      const std::vector<ConditionSample>& truth,
                                                      double hysteresis, double tolerance_m) {
  const auto evaluated = std::find_if(run.frames.begin(), run.frames.end(), [](const auto& f) {
    return std::isfinite(f.o_g) && std::isfinite(f.o_g_threshold);
  });
  if (evaluated == run.frames.end()) return std::nullopt;
  const double threshold = evaluated->o_g_threshold;
  // Degenerate at or above the threshold, conditioned again below threshold·(1 − hysteresis);
  // max() is NaN only when both ideal scores are (an older conditions.csv).
  const TruthBand band{[](const ConditionSample& c) { return std::fmax(c.ideal_s_p, c.ideal_s_r); },
                       false, threshold, threshold * (1.0 - hysteresis)};
  return score_against_truth(run, truth, band, &FigureFrame::d_g, tolerance_m);
}

std::string boundary_score_json(const BoundaryScore& score) {
  std::ostringstream js;
  js << "{\"tolerance_m\": " << json_number(score.tolerance_m) << ", \"within\": " << score.within
     << ", \"boundaries_total\": " << score.boundaries.size()
     << ", \"spurious\": " << score.spurious << ", \"met\": " << (score.met() ? "true" : "false")
     << ", \"truth\": " << intervals_json(score.truth)
     << ", \"detected\": " << intervals_json(score.detected) << ", \"boundaries\": [";
  for (std::size_t i = 0; i < score.boundaries.size(); ++i) {
    const BoundaryOffset& b = score.boundaries[i];
    js << (i ? ", " : "") << "{\"kind\": \"" << (b.enter ? "enter" : "leave")
       << "\", \"s_true\": " << json_number(b.s_true)
       << ", \"s_detected\": " << json_number(b.s_detected)
       << ", \"offset_m\": " << json_number(b.offset_m)
       << ", \"within\": " << (b.within ? "true" : "false") << "}";
  }
  js << "]}";
  return js.str();
}

std::string boundary_score_line(const BoundaryScore& score) {
  std::ostringstream os;
  char buf[96];
  for (std::size_t i = 0; i < score.boundaries.size(); ++i) {
    const BoundaryOffset& b = score.boundaries[i];
    if (std::isfinite(b.s_detected)) {
      std::snprintf(buf, sizeof buf, "%s%s %.1f -> %.1f m (%+.1f)", i ? ", " : "",
                    b.enter ? "enter" : "leave", b.s_true, b.s_detected, b.offset_m);
    } else {
      std::snprintf(buf, sizeof buf, "%s%s %.1f -> none", i ? ", " : "",
                    b.enter ? "enter" : "leave", b.s_true);
    }
    os << buf;
  }
  if (score.boundaries.empty()) os << "no true boundary in the run";
  std::snprintf(buf, sizeof buf, "; %d of %zu within +-%.0f m, %d spurious", score.within,
                score.boundaries.size(), score.tolerance_m, score.spurious);
  os << buf;
  return os.str();
}

}  // namespace fire_livwo::app
