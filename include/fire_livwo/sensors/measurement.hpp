#pragma once
/// @file The closed set of measurement types and a stamp accessor, for time-ordered streams.

#include <variant>

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/sensors/lidar_scan.hpp>
#include <fire_livwo/sensors/radar_scan.hpp>
#include <fire_livwo/sensors/wheel_twist.hpp>

namespace fire_livwo {

/// Any one measurement of the five sensors.
using Measurement = std::variant<ImuSample, LidarScan, RadarScan, Image, WheelTwist>;

/// The stamp of a measurement [s] (for a LidarScan: its start).
inline double stamp_of(const Measurement& m) {
  return std::visit([](const auto& x) { return x.t; }, m);
}

/// Sensor kind of a measurement, in the order of the variant.
enum class SensorKind { kImu = 0, kLidar = 1, kRadar = 2, kCamera = 3, kWheel = 4 };

/// The sensor kind held by a measurement.
inline SensorKind kind_of(const Measurement& m) { return static_cast<SensorKind>(m.index()); }

}  // namespace fire_livwo
