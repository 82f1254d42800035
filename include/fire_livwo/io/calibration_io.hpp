#pragma once
/// @file calibration.yaml: a rig's Calibration (intrinsics, extrinsics, noise, rates, Doppler
/// sign). Every key is required; keys carry their unit; extrinsics are 4×4 row-major matrices
/// T_A_B (maps B into A). Layout: docs/file_formats.md.

#include <string>

#include <fire_livwo/sensors/calibration.hpp>

namespace fire_livwo {

/// Loads a calibration file.
/// @throws std::runtime_error when the file cannot be opened or is not valid YAML (naming the
///         path); std::invalid_argument naming the file, the key and the value on a missing key,
///         an unknown key, a non-number, an impossible value (negative noise, zero rate) or a
///         matrix that is not a rigid transform.
Calibration load_calibration(const std::string& path);

/// Writes a calibration file with full double precision (load_calibration reads it back
/// bit-exactly). @throws std::runtime_error when the file cannot be written.
void save_calibration(const std::string& path, const Calibration& calibration);

}  // namespace fire_livwo
