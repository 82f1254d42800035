#pragma once
/// @file `fire_livwo run`'s score of the switches against the simulator's ground truth (issue 11:
/// "the switches happen where the smoke and the degenerate corridor begin and end, within ±3 m").
/// The true visual degradation is the true mean camera transmittance (conditions.csv) through the
/// policy's O_V threshold and hysteresis band, the detected one the frames' D_V after hysteresis
/// (the flag `full` switches on). The true geometric degradation is eq. (21) on each scan's ideal
/// information (ConditionSample::ideal_s_p / ideal_s_r) through the detector's threshold and the
/// policy's band, the detected one the frames' D_G. Written to summary.json
/// ("visual_boundaries", "geometric_boundaries") and printed.

#include <optional>
#include <string>
#include <vector>

#include <fire_livwo/eval/boundary_score.hpp>
#include <fire_livwo/sensors/conditions.hpp>

#include "run_figures.hpp"

namespace fire_livwo::app {

/// The D_V intervals of `run` (the policy's flag, after hysteresis) scored against the truth
/// (samples inside the run's time span only): truly degraded from where the true transmittance
/// falls below `o_v_threshold` until it rises above o_v_threshold·(1 + hysteresis), the policy's
/// own band. Empty when there is no truth or the run never read an image (no finite O_V).
std::optional<BoundaryScore> visual_boundary_score(const FigureRun& run,
                                                   const std::vector<ConditionSample>& truth,
                                                   double o_v_threshold, double hysteresis,
                                                   double tolerance_m = 3.0);

/// The D_G intervals of `run` (after hysteresis) scored against the truth: truly degenerate from
/// where the ideal O_G = max(ideal_s_p, ideal_s_r) reaches the run's O_G threshold until it falls
/// below threshold·(1 − hysteresis). Empty when there is no truth with ideal scores or the run
/// never evaluated O_G.
std::optional<BoundaryScore> geometric_boundary_score(const FigureRun& run,
                                                      const std::vector<ConditionSample>& truth,
                                                      double hysteresis, double tolerance_m = 3.0);

/// The score as a JSON object (one line).
std::string boundary_score_json(const BoundaryScore& score);

/// One line for the terminal: "enter 6.0 → 10.5 m (+4.5), leave ...; 1 of 2 within ±3 m".
std::string boundary_score_line(const BoundaryScore& score);

}  // namespace fire_livwo::app
