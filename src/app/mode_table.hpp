#pragma once
/// @file The comparison table of `fire_livwo run --modes` (the paper's Table II analogue): one
/// row per mode with AvgErr, × and the failure (time, place, reason) for a failed run, and the
/// consistency figures beside the error. Written as DIR/modes.md and DIR/modes.csv, printed on
/// stdout.

#include <string>
#include <vector>

#include "run_report.hpp"

namespace fire_livwo::app {

/// One row: a mode and its scores, or the error that stopped it.
struct ModeTableRow {
  std::string mode;
  RunScores scores;
  std::string error;  ///< non-empty when the mode could not run to the end (no scores)
};

/// The table as GitHub markdown.
std::string mode_table_markdown(const std::vector<ModeTableRow>& rows, const std::string& source);
/// The table as CSV (one header line; NaN for missing figures).
std::string mode_table_csv(const std::vector<ModeTableRow>& rows);

}  // namespace fire_livwo::app
