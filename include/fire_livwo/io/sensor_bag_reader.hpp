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
/// Damaged bags are checked before librosbag-storage reads them, as by BagReader. The routing
/// itself (types, decoding, clock, stamp checks, window) is SensorMessageRouter's
/// (sensor_message_router.hpp), which live subscribers share.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/sensor_message_router.hpp>
#include <fire_livwo/sensors/measurement.hpp>
#include <fire_livwo/sensors/point_cloud_message.hpp>

namespace fire_livwo {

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
