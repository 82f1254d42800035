#pragma once
/// @file Ground-truth class of a simulated point: the `label` field of LiDAR and radar points
/// (docs/file_formats.md).

#include <cstdint>

namespace fire_livwo {

/// Ground-truth class of a simulated point (the `label` field of LiDAR and radar points).
enum class PointLabel : std::uint8_t {
  kSurface = 0,     ///< a real surface
  kSmoke = 1,       ///< a LiDAR echo off smoke particles
  kGhost = 2,       ///< a radar multipath ghost
  kFalseAlarm = 3,  ///< a radar false alarm
};

}  // namespace fire_livwo
