#pragma once
/// @file A picture of a scenario: top view of the tunnel (smoke zones, feature density,
/// trajectory, control points) over a strip of camera frames, clear vs in smoke.

#include <string>

#include <fire_livwo/sim/simulator.hpp>

namespace fire_livwo {

/// Writes the overview PNG. Renders its own camera frames (at a clear spot, at each smoke
/// zone's peak and in the last section). @throws std::runtime_error when the file cannot be
/// written.
void write_overview_png(const std::string& path, const Simulator& sim);

}  // namespace fire_livwo
