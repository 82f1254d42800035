#pragma once
// The bodies of the fuzz targets (tests/fuzz/fuzz_*.cpp), shared with the regression test that
// replays tests/fuzz/regressions/ in the regular test suite. Each feeds untrusted bytes to one
// decoder and swallows only the errors the decoder documents (std::runtime_error for a bag that
// cannot be opened, std::invalid_argument for a radar layout or a config): any other exception,
// a crash or a sanitizer report is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

namespace fire_livwo::fuzz {

/// A serialised sensor_msgs/PointCloud2 → checked deserialisation → the LiDAR and radar decoders
/// of the bag codec, and the field-mapped radar decoder (three drivers' mappings).
void pointcloud2(const std::uint8_t* data, std::size_t size);

/// data[0] picks the type (Imu, Image, Odometry, Header, Float64); the rest is the serialised
/// message → checked deserialisation → its decoder.
void message(const std::uint8_t* data, std::size_t size);

/// data[0] picks a decoder of io/message_decoders.hpp (PointCloud2 → LidarScan, Livox
/// CustomMsg, PointCloud v1 → radar, Image, CompressedImage, Imu, the three wheel twists, a
/// wheel speed), data[1] its options (time field, unit, scan stamp, grey, ...); the rest is the
/// serialised message. Only std::invalid_argument is expected.
void sensor_messages(const std::uint8_t* data, std::size_t size);

/// A whole bag file: the structure check from memory, then (when it passes) BagReader and
/// RadarBagReader on the file written to `scratch_path`, every message read and decoded.
void bag(const std::uint8_t* data, std::size_t size, const std::string& scratch_path);

/// data[0] picks radar config (YAML string) or calibration file (written to `scratch_path`).
void config(const std::uint8_t* data, std::size_t size, const std::string& scratch_path);

/// A per-process scratch file name for the targets that need a path (under /dev/shm when it
/// exists, else the system temp directory).
std::string scratch_file(const std::string& stem);

/// scratch_file(stem), removed when the process exits normally (the fuzzers' entry points).
std::string scratch_file_removed_at_exit(const std::string& stem);

}  // namespace fire_livwo::fuzz
