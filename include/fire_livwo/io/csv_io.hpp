#pragma once
/// @file CSV ground-truth files: control points (`id,t,s,x,y,z`) and conditions (one row per
/// ConditionSample). Comma-separated, one header line, '#' comment lines and blank lines
/// ignored on reading, numbers written with full precision. Details: docs/file_formats.md.

#include <string>
#include <vector>

#include <fire_livwo/eval/stamped_pose.hpp>
#include <fire_livwo/sensors/conditions.hpp>

namespace fire_livwo {

/// The header line of control_points.csv.
inline constexpr const char* kControlPointsCsvHeader = "id,t,s,x,y,z";
/// The header line of conditions.csv.
inline constexpr const char* kConditionsCsvHeader =
    "t,s,section,beta_per_m,camera_mean_transmittance,clutter_10m,lidar_wall_returns,"
    "lidar_smoke_returns,wheel_slip,ideal_s_p,ideal_s_r";
/// The header of conditions.csv before the ideal geometric scores (read, ideal_s_p/r NaN).
inline constexpr const char* kConditionsCsvHeaderV1 =
    "t,s,section,beta_per_m,camera_mean_transmittance,clutter_10m,lidar_wall_returns,"
    "lidar_smoke_returns,wheel_slip";

/// Reads control points (`id,t,s,x,y,z`: id, time the IMU passes the point [s], path position
/// [m] (may be `nan` when unknown), surveyed IMU position in G [m]). When `s` is given it
/// receives the path positions, one per point.
/// @throws std::runtime_error when the file cannot be opened, the header differs, or a line is
///         malformed (wrong field count, a non-integer id, a non-finite t/x/y/z) or goes back in
///         time — the message names the file, the line number and the line's text.
std::vector<ControlPointRef> read_control_points(const std::string& path,
                                                 std::vector<double>* s = nullptr);

/// Writes control points. `s` holds the path positions (same length as `points`), or is empty
/// (then the column holds `nan`).
/// @throws std::runtime_error when the file cannot be written; std::invalid_argument when `s`
///         has the wrong length.
void write_control_points(const std::string& path, const std::vector<ControlPointRef>& points,
                          const std::vector<double>& s = {});

/// Writes conditions.csv: one row per sample, columns as kConditionsCsvHeader.
/// @throws std::runtime_error when the file cannot be written.
void write_conditions(const std::string& path, const std::vector<ConditionSample>& conditions);

/// Reads conditions.csv (the header must be kConditionsCsvHeader or kConditionsCsvHeaderV1).
/// @throws std::runtime_error as read_control_points.
std::vector<ConditionSample> read_conditions(const std::string& path);

}  // namespace fire_livwo
