#pragma once
/// @file Any robot's ROS1 bag, read as a preset (sensor_bag_config.hpp) says: the configured
/// sensors' messages decoded (message_decoders.hpp) into measurements, in stamp order.
///
/// Clock: each sensor's stamp is its header stamp or the bag's record time (`stamp`), plus its
/// `time_offset_s`; a radar with a trigger topic takes the stamp of the newest unused trigger
/// recorded at most `trigger_max_age_s` before it. Measurements come out sorted by stamp (ties:
/// IMU, LiDAR, radar, camera, wheel, then bag order) through a re-sorting window of
/// `reorder_window_s`. Skipped, counted per sensor and reported (the first problems kept, each
/// naming the topic, the time and the reason), never placed at t = 0: messages that do not
/// decode or have the wrong type or definition; a zero header stamp recorded at a real time (a
/// driver that leaves it unset) unless a trigger stamps the scan; a stamp before the previous
/// one of the same topic; a message more than the window out of order. A configured sensor
/// whose topic is not in the bag is unavailable (SensorReport::available), not an error.
/// Damaged bags are checked before librosbag-storage reads them, as by BagReader.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/sensors/measurement.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>

namespace fire_livwo {

/// What one configured sensor (or one of its auxiliary topics) gave.
struct SensorReport {
  std::string sensor;             ///< "imu", "lidar", "radar", "camera", "wheel"
  std::string topic;              ///< its topic (a left/right pair: "LEFT + RIGHT")
  bool available = false;         ///< the topic (both topics of a pair) is in the bag
  std::string bag_type;           ///< the message type the bag records on it ("" if absent)
  std::size_t messages = 0;       ///< messages read on the topic(s)
  std::size_t measurements = 0;   ///< measurements returned
  std::size_t malformed = 0;      ///< did not decode (type, definition, layout, values)
  std::size_t zero_stamp = 0;     ///< header stamp zero (and no trigger)
  std::size_t no_trigger = 0;     ///< radar: no unused trigger within trigger_max_age_s
  std::size_t backwards = 0;      ///< stamped before the previous message of the topic
  std::size_t out_of_window = 0;  ///< more than reorder_window_s out of order
  std::size_t unpaired = 0;       ///< left/right wheel: a side without a partner in time
};

/// Counts and problems of a SensorBagReader.
struct SensorBagReport {
  std::vector<SensorReport> sensors;  ///< one per configured sensor, in the order of Measurement
  std::size_t triggers = 0;           ///< trigger messages read
  std::size_t exposures = 0;          ///< exposure messages read
  std::vector<std::string> problems;  ///< the first 20 problems
  /// The report of `sensor` ("imu", ...), or nullptr when it is not configured.
  [[nodiscard]] const SensorReport* find(const std::string& sensor) const {
    for (const auto& s : sensors) {
      if (s.sensor == sensor) return &s;
    }
    return nullptr;
  }
};

/// Options of a SensorBagReader beyond the preset.
struct SensorBagReaderOptions {
  /// Keep each radar scan's decoded cloud (every field, as published) for last_radar_cloud().
  bool keep_radar_clouds = false;
};

/// Streams a bag's configured sensors (see the file comment).
class SensorBagReader {
 public:
  /// Opens and checks the bag.
  /// @throws std::runtime_error naming the path when the bag cannot be opened or read safely;
  ///         std::invalid_argument when a configured topic holds another message type than
  ///         the preset says (naming topic, both types and the preset) or the preset is
  ///         inconsistent (no sensor; a wheel pair without track width).
  SensorBagReader(const std::string& path, SensorBagConfig config,
                  SensorBagReaderOptions options = {});
  ~SensorBagReader();
  SensorBagReader(const SensorBagReader&) = delete;
  SensorBagReader& operator=(const SensorBagReader&) = delete;

  /// The next measurement in stamp order; false at the end.
  bool next(Measurement& m);
  /// With keep_radar_clouds: the cloud of the RadarScan next() returned last (its `t` the
  /// scan's stamp), else an empty cloud.
  [[nodiscard]] const PointCloudMessage& last_radar_cloud() const;
  /// Counts and problems so far.
  [[nodiscard]] const SensorBagReport& report() const;
  /// The preset in use.
  [[nodiscard]] const SensorBagConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fire_livwo
