#pragma once
/// @file Where a detector's flag (D_V, D_G) turned on and off along the path, against where the
/// ground truth says the condition begins and ends — issue 11's "the switches happen where the
/// smoke begins and ends, within ±3 m". Both sides are per-sample flags at path positions s; the
/// runs of set flags become intervals, and every true boundary (an interval's start: "enter", its
/// end: "leave") is matched with the nearest detected boundary of the same kind. A true interval
/// that starts at the first sample or ends at the last is cut by the run, not a boundary, and is
/// not scored. Pure and sensor-free.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fire_livwo {

/// A stretch of the path [m].
struct PathInterval {
  double s_start = 0.0;     ///< first sample with the flag set
  double s_end = 0.0;       ///< first sample after it with the flag clear (the last sample if none)
  bool open_start = false;  ///< starts at the first sample (no "enter" boundary seen)
  bool open_end = false;    ///< runs to the last sample (no "leave" boundary seen)
};

/// The runs of set flags along the samples (in order of s; samples with a non-finite s are
/// skipped). `flag` and `s` must have the same size (else: empty).
inline std::vector<PathInterval> flagged_intervals(const std::vector<double>& s,
                                                   const std::vector<bool>& flag) {
  std::vector<PathInterval> out;
  if (s.size() != flag.size()) return out;
  bool in = false, first = true;
  double last_s = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) continue;
    if (flag[i] && !in) {
      out.push_back(PathInterval{s[i], s[i], first, false});
      in = true;
    } else if (!flag[i] && in) {
      out.back().s_end = s[i];
      in = false;
    }
    first = false;
    last_s = s[i];
  }
  if (in) out.back().s_end = last_s, out.back().open_end = true;
  return out;
}

/// One true boundary and the detected one nearest to it.
struct BoundaryOffset {
  bool enter = true;    ///< an interval's start (else its end)
  double s_true = 0.0;  ///< [m]
  /// The nearest detected boundary of the same kind [m] (NaN: the detector never had one).
  double s_detected = std::numeric_limits<double>::quiet_NaN();
  double offset_m = std::numeric_limits<double>::quiet_NaN();  ///< s_detected − s_true
  bool within = false;                                         ///< |offset| ≤ the tolerance
};

/// The score of a detector's intervals against the truth's.
struct BoundaryScore {
  std::vector<PathInterval> truth;         ///< true intervals
  std::vector<PathInterval> detected;      ///< the detector's intervals
  std::vector<BoundaryOffset> boundaries;  ///< every true boundary (the cut ones left out)
  int within = 0;                          ///< boundaries matched within the tolerance
  /// Detected boundaries farther than the tolerance from every true one of their kind
  /// (a switch where nothing changed).
  int spurious = 0;
  double tolerance_m = 3.0;  ///< the tolerance used
  /// True when there was at least one true boundary and all were matched, with no spurious one.
  bool met() const {
    return !boundaries.empty() && within == static_cast<int>(boundaries.size()) && spurious == 0;
  }
};

/// Scores `detected` against `truth` with `tolerance_m` (see the file comment).
inline BoundaryScore score_boundaries(const std::vector<PathInterval>& truth,
                                      const std::vector<PathInterval>& detected,
                                      double tolerance_m = 3.0) {
  BoundaryScore score;
  score.truth = truth;
  score.detected = detected;
  score.tolerance_m = tolerance_m;
  const auto edges = [](const std::vector<PathInterval>& v, bool enter) {
    std::vector<double> e;
    for (const PathInterval& i : v) {
      if (enter && !i.open_start) e.push_back(i.s_start);
      if (!enter && !i.open_end) e.push_back(i.s_end);
    }
    return e;
  };
  for (const bool enter : {true, false}) {
    const std::vector<double> t = edges(truth, enter), d = edges(detected, enter);
    for (const double st : t) {
      BoundaryOffset b;
      b.enter = enter;
      b.s_true = st;
      for (const double sd : d) {
        if (!std::isfinite(b.s_detected) || std::abs(sd - st) < std::abs(b.offset_m)) {
          b.s_detected = sd;
          b.offset_m = sd - st;
        }
      }
      b.within = std::isfinite(b.offset_m) && std::abs(b.offset_m) <= tolerance_m;
      score.within += b.within ? 1 : 0;
      score.boundaries.push_back(b);
    }
    for (const double sd : d) {
      const bool near = std::any_of(t.begin(), t.end(),
                                    [&](double st) { return std::abs(sd - st) <= tolerance_m; });
      score.spurious += near ? 0 : 1;
    }
  }
  std::sort(score.boundaries.begin(), score.boundaries.end(),
            [](const BoundaryOffset& a, const BoundaryOffset& b) { return a.s_true < b.s_true; });
  return score;
}

}  // namespace fire_livwo
