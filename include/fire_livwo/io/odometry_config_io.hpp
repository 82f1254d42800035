#pragma once
/// @file The odometry configuration file (YAML): the section `odometry:` holds every key of
/// OdometryConfig (LioConfig) and, in its sub-section `camera:`, those of CameraChannelConfig.
/// The section is read onto a base configuration: a key present overrides the base, a key absent
/// or `~` (null) keeps it. Strict: an unknown key, a wrong type, a non-finite or out-of-range
/// value is an error naming the file, the full key path and the value; then the structs'
/// validate() runs (cross-key checks such as max_range_m > min_range_m). Every key, its unit,
/// default and meaning: docs/configuration.md; the shipped defaults: config/odometry.yaml.
/// The same section may sit in a bag preset (config/presets/*.yaml) beside `sensors:`.

#include <string>
#include <vector>

#include <fire_livwo/fusion/camera_channel_config.hpp>
#include <fire_livwo/fusion/lio_config.hpp>

namespace fire_livwo {

/// Everything the section `odometry:` configures.
struct OdometryFileConfig {
  OdometryConfig odometry;     ///< the odometry (every key but `camera.*`)
  CameraChannelConfig camera;  ///< sub-section `camera` (the camera channel of LIV / full)
};

/// One key of the section, for documentation and listings.
struct OdometryConfigKey {
  std::string path;     ///< full key path, "odometry.lidar.downsample_voxel_m"
  std::string unit;     ///< "m", "m/s", "rad/s/√Hz", ...; "" for counts and ratios
  std::string value;    ///< the value as the writer writes it ("0.2", "true", "lio")
  std::string meaning;  ///< one or two sentences
  /// What fills the key when a file leaves it `~`, besides the code default ("" when only the
  /// code default does): the calibration (`calibration.yaml` key) or the radar front end.
  std::string filled_by;
};

/// Every key of the section in file order, with the values of `c`.
std::vector<OdometryConfigKey> odometry_config_keys(const OdometryFileConfig& c = {});

/// How the writer writes.
struct OdometryYamlStyle {
  bool comments = true;  ///< a comment line with unit and meaning above every key and section
  /// Write the keys with a `filled_by` as `~` (the shipped file: the calibration and the sensor
  /// description then decide, so running with it equals running without it).
  bool defer_filled_keys = false;
};

/// The section `odometry:` holding every key of `c` (a YAML document; reads back to `c`).
std::string odometry_config_yaml(const OdometryFileConfig& c, const OdometryYamlStyle& style = {});

/// Writes odometry_config_yaml(c, style) to `path`. @throws std::runtime_error naming the path.
void save_odometry_config(const std::string& path, const OdometryFileConfig& c,
                          const OdometryYamlStyle& style = {});

/// Reads the section `odometry:` of a YAML document onto `base`.
/// @param source names the document in errors (the file)
/// @param other_sections true: the document may hold other top-level sections (a bag preset's
///        `sensors:`, `name:`, ...), left to their reader; false: `odometry:` is the only one
/// @param keys_set when given, receives the full path of every key the document sets
/// @throws std::runtime_error naming `source` when it is not YAML; std::invalid_argument
///         "<source>: key '<path>' = '<value>': <why>" for an unknown key, a wrong type or an
///         impossible value, "<source>: odometry: <validate()'s message>" for a cross-key check.
OdometryFileConfig parse_odometry_config(const std::string& yaml, const std::string& source,
                                         const OdometryFileConfig& base = {},
                                         bool other_sections = false,
                                         std::vector<std::string>* keys_set = nullptr);

/// parse_odometry_config() on the file `path`.
/// @throws std::runtime_error naming the path when it cannot be read; else as
///         parse_odometry_config().
OdometryFileConfig load_odometry_config(const std::string& path,
                                        const OdometryFileConfig& base = {},
                                        bool other_sections = false,
                                        std::vector<std::string>* keys_set = nullptr);

}  // namespace fire_livwo
