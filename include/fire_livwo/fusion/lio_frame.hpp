#pragma once
/// @file Compatibility header: LioFrame is the all-sensor Frame (fusion/frame.hpp); LIO reads
/// its scan, t_end, imu and imu_covers_end.

#include <fire_livwo/fusion/frame.hpp>

namespace fire_livwo {

/// The name LIO code used before the frame carried all five sensors.
using LioFrame = Frame;

}  // namespace fire_livwo
