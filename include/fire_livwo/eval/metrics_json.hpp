#pragma once
/// @file OdometryMetrics as JSON members (the keys of summary.json, docs/file_formats.md).
/// NaN figures are written as null: JSON has no NaN, and "not computed" must not read as 0.

#include <fire_livwo/eval/odometry_metrics.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace fire_livwo {

/// A number as JSON: 17 significant digits (round-trips a double), null when not finite.
inline std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

/// The metrics as comma-separated JSON members (no braces), each line starting with `indent`:
/// distance_m, avg_err_m, max_err_m, ate_rmse_m, final_err_m, drift_pct, poses_matched,
/// control_points_used, control_points_total, control_point_errors ([{id, t, error_m}]).
inline std::string metrics_json_members(const OdometryMetrics& m,
                                        const std::string& indent = "  ") {
  std::string s;
  auto member = [&](const char* key, const std::string& value, bool last = false) {
    s += indent + "\"" + key + "\": " + value + (last ? "\n" : ",\n");
  };
  member("distance_m", json_number(m.distance_m));
  member("avg_err_m", json_number(m.avg_err_m));
  member("max_err_m", json_number(m.max_err_m));
  member("ate_rmse_m", json_number(m.ate_rmse_m));
  member("final_err_m", json_number(m.final_err_m));
  member("drift_pct", json_number(m.drift_pct));
  member("poses_matched", std::to_string(m.poses_matched));
  member("control_points_used", std::to_string(m.control_points_used));
  member("control_points_total", std::to_string(m.control_points_total));
  std::string cps = "[";
  for (std::size_t i = 0; i < m.control_point_errors.size(); ++i) {
    const ControlPointError& e = m.control_point_errors[i];
    cps += (i ? ", " : "") + std::string("{\"id\": ") + std::to_string(e.id) +
           ", \"t\": " + json_number(e.t) + ", \"error_m\": " + json_number(e.error_m) + "}";
  }
  member("control_point_errors", cps + "]", true);
  return s;
}

}  // namespace fire_livwo
