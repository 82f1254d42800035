#pragma once
/// @file `fire_livwo run`'s score of the visual switch against the simulator's ground truth
/// (issue 11: "the switches happen where the smoke begins and ends, within ±3 m"): the true
/// visual degradation is the true mean camera transmittance (conditions.csv) through the policy's
/// O_V threshold and hysteresis band, the detected one the frames' D_V after hysteresis (the flag
/// `full` switches on). Written to summary.json ("visual_boundaries") and printed.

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

/// The score as a JSON object (one line).
std::string boundary_score_json(const BoundaryScore& score);

/// One line for the terminal: "enter 6.0 → 10.5 m (+4.5), leave ...; 1 of 2 within ±3 m".
std::string boundary_score_line(const BoundaryScore& score);

}  // namespace fire_livwo::app
