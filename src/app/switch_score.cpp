#include "switch_score.hpp"

#include <cmath>
#include <cstdio>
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
}  // namespace

std::optional<BoundaryScore> visual_boundary_score(const FigureRun& run,
                                                   const std::vector<ConditionSample>& truth,
                                                   double o_v_threshold, double hysteresis,
                                                   double tolerance_m) {
  std::vector<double> s_det;
  std::vector<bool> d_v;
  bool any_image = false;
  for (const FigureFrame& f : run.frames) {
    any_image = any_image || std::isfinite(f.o_v);
    s_det.push_back(f.s);
    d_v.push_back(f.d_v != 0);
  }
  if (truth.empty() || !any_image || run.frames.empty()) return std::nullopt;
  const double t0 = run.frames.front().t, t1 = run.frames.back().t;
  // The truth through the policy's band: degraded below the threshold, clear again above
  // threshold·(1 + hysteresis) — the same rule as D_V's, without the frame counts.
  std::vector<double> s_true;
  std::vector<bool> degraded;
  bool on = false;
  for (const ConditionSample& c : truth) {
    if (c.t < t0 || c.t > t1) continue;
    const double t = c.camera_mean_transmittance;
    on = on ? !(t > o_v_threshold * (1.0 + hysteresis)) : t < o_v_threshold;
    s_true.push_back(c.s);
    degraded.push_back(on);
  }
  if (s_true.empty()) return std::nullopt;
  return score_boundaries(flagged_intervals(s_true, degraded), flagged_intervals(s_det, d_v),
                          tolerance_m);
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
