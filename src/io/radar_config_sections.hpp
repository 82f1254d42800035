#pragma once
// The sections of the radar configuration file that the bag presets share with it (fields,
// filter, ego_velocity, extrinsic, odometry; the IMU noise), read with the strict YAML reader.
// Private to the io module.

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/io/radar_config_io.hpp>

#include "strict_yaml.hpp"

namespace fire_livwo::io_detail {

/// Reads the sub-maps `fields` (required), `filter`, `ego_velocity`, `extrinsic` and `odometry`
/// of `root` into `c` (keys as in docs/radar.md). @throws std::invalid_argument as YamlMap.
void read_radar_front_end(YamlMap& root, RadarConfig& c);

/// The keys of ImuNoise in `map` (each optional, > 0), defaults from `n`; finishes the map.
/// @throws std::invalid_argument as YamlMap.
ImuNoise read_imu_noise(YamlMap& map, ImuNoise n);

}  // namespace fire_livwo::io_detail
