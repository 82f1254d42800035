// The comparison table of `fire_livwo run --modes` (see mode_table.hpp).
#include "mode_table.hpp"

#include <cmath>
#include <cstdio>

namespace fire_livwo::app {
namespace {

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

std::string csv_text(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string result_of(const ModeTableRow& r) {
  if (!r.error.empty()) return "error: " + r.error;
  if (!r.scores.failed) return "completed";
  std::string where = "× at t = " + fmt("%.1f", r.scores.failure_t_s) + " s";
  if (std::isfinite(r.scores.failure_s_m))
    where += ", s = " + fmt("%.1f", r.scores.failure_s_m) + " m";
  return where + ": " + r.scores.failure_reason;
}

}  // namespace

std::string mode_table_markdown(const std::vector<ModeTableRow>& rows, const std::string& source) {
  std::string t = "Source: " + source +
                  ". Scores cover each run up to its failure (×); AvgErr at the control points, "
                  "no alignment.\n\n";
  t += "| mode | result | distance [m] | AvgErr [m] | ATE [m] | drift [%] | within 3σ [%] | NEES | "
       "vel. err [m/s] | frame median [ms] |\n";
  t += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ModeTableRow& r : rows) {
    const RunScores& s = r.scores;
    const bool scored = r.error.empty() && s.ground_truth;
    const OdometryMetrics& m = s.metrics;
    std::string avg = scored ? fmt("%.3f", m.avg_err_m) : "–";
    if (scored && s.failed) avg = "× (" + avg + ")";
    t += "| " + r.mode + " | " + result_of(r) + " | " + (scored ? fmt("%.1f", m.distance_m) : "–") +
         " | " + avg + " | " + (scored ? fmt("%.3f", m.ate_rmse_m) : "–") + " | " +
         (scored ? fmt("%.2f", m.drift_pct) : "–") + " | " +
         (scored ? fmt("%.1f", s.within_3sigma_pct) : "–") + " | " +
         (scored ? fmt("%.1f", s.nees_mean) : "–") + " | " +
         (scored ? fmt("%.3f", s.vel_err_mean_mps) : "–") + " | " +
         (r.error.empty() ? fmt("%.2f", s.frame_ms_median) : "–") + " |\n";
  }
  return t;
}

std::string mode_table_csv(const std::vector<ModeTableRow>& rows) {
  std::string t =
      "mode,result,failed,failure_t_s,failure_s_m,failure_reason,distance_m,avg_err_m,"
      "control_points_used,ate_rmse_m,drift_pct,within_3sigma_pct,nees_p_mean,vel_err_mean_mps,"
      "frame_ms_median,frame_ms_p99,realtime_factor\n";
  for (const ModeTableRow& r : rows) {
    const RunScores& s = r.scores;
    const OdometryMetrics& m = s.metrics;
    const bool ok = r.error.empty();
    const bool scored = ok && s.ground_truth;
    const double nan = std::nan("");
    t += r.mode + "," + (ok ? (s.failed ? "failed" : "completed") : "error") + "," +
         (ok && s.failed ? "1" : "0") + "," + csv_number(ok ? s.failure_t_s : nan) + "," +
         csv_number(ok ? s.failure_s_m : nan) + "," + csv_text(ok ? s.failure_reason : r.error) +
         "," + csv_number(scored ? m.distance_m : nan) + "," +
         csv_number(scored ? m.avg_err_m : nan) + "," +
         std::to_string(scored ? m.control_points_used : 0) + "," +
         csv_number(scored ? m.ate_rmse_m : nan) + "," + csv_number(scored ? m.drift_pct : nan) +
         "," + csv_number(scored ? s.within_3sigma_pct : nan) + "," +
         csv_number(scored ? s.nees_mean : nan) + "," +
         csv_number(scored ? s.vel_err_mean_mps : nan) + "," +
         csv_number(ok ? s.frame_ms_median : nan) + "," + csv_number(ok ? s.frame_ms_p99 : nan) +
         "," + csv_number(ok ? s.realtime_factor : nan) + "\n";
  }
  return t;
}

}  // namespace fire_livwo::app
