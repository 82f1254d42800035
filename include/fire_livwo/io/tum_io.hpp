#pragma once
/// @file TUM trajectory files: one pose per line, `t x y z qx qy qz qw` (stamp [s], position of
/// I in G [m], unit quaternion of R_G_I), blank lines and lines starting with '#' ignored.
/// Format details: docs/file_formats.md.

#include <string>

#include <fire_livwo/eval/stamped_pose.hpp>

namespace fire_livwo {

/// Reads a TUM trajectory. Quaternions are normalised unless already unit to 1e-12 (so a file
/// written by write_tum reads back bit-exactly).
/// @throws std::runtime_error when the file cannot be opened; on a malformed line (not eight
///         numbers, a non-finite value, a zero quaternion) and on a stamp that is not after the
///         previous one — the message names the file, the line number and the line's text.
StampedTrajectory read_tum(const std::string& path);

/// Writes a TUM trajectory with the shortest text that reads back to the same doubles (full
/// precision), after a one-line '#' header.
/// @throws std::runtime_error when the file cannot be written or a stamp is not after the
///         previous one (naming the file and the pose index).
void write_tum(const std::string& path, const StampedTrajectory& trajectory);

}  // namespace fire_livwo
