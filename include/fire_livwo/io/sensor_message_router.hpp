#pragma once
/// @file The topic → measurement routing of a preset (sensor_bag_config.hpp), from serialised
/// ROS1 messages to measurements in stamp order, shared by the bag reader (SensorBagReader) and
/// live subscribers (the ROS node, src/ros, docs/ros.md). No ROS in the interface: a message is
/// its topic, datatype, md5sum, bytes and receive time (a bag's record time, a subscriber's
/// receipt time).
///
/// Per message: the type and md5sum are checked against the preset, the bytes decoded
/// (message_decoders.hpp), the clock applied (header stamp or receive time, plus the sensor's
/// offset; a trigger's stamp for a triggered radar), the stamp checked (zero, backwards) and
/// the measurement queued in a re-sorting window of `reorder_window_s`. next() releases them in
/// stamp order (ties: IMU, LiDAR, radar, camera, wheel, then arrival order). Problems are
/// counted per sensor and the first ones kept, each naming the topic, the receive time and the
/// reason; a message that fails never throws out of push(). Details: docs/bags.md. Built with
/// the io module's ROS bag support (the message definitions come from ROS's headers).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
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

/// Counts and problems of a SensorBagReader (or a SensorMessageRouter).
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

/// One topic a preset configures.
struct RoutedTopic {
  std::string topic;
  std::string datatype;    ///< the ROS type it must hold, e.g. "sensor_msgs/Imu"
  std::string md5sum;      ///< that type's md5sum
  int sensor = 0;          ///< index into SensorBagReport::sensors
  bool auxiliary = false;  ///< a trigger or exposure topic, not a sensor's own
  bool exposure = false;   ///< the camera's exposure topic
};

/// Options of a SensorMessageRouter beyond the preset.
struct SensorMessageRouterOptions {
  /// Keep each radar scan's decoded cloud (every field, as published) for last_radar_cloud().
  bool keep_radar_clouds = false;
  /// How an image finds its exposure: < 0 (bags) the exposure received at exactly the image's
  /// receive time; ≥ 0 (live) the newest one received at most this long before it [s].
  double exposure_max_age_s = -1.0;
};

/// Routes a preset's topics to measurements (see the file comment).
class SensorMessageRouter {
 public:
  /// @throws std::invalid_argument naming the preset when it is inconsistent (no sensor, a topic
  ///         configured twice, a wheel pair without track width, a negative reorder window).
  explicit SensorMessageRouter(SensorBagConfig config, SensorMessageRouterOptions options = {});
  ~SensorMessageRouter();
  SensorMessageRouter(const SensorMessageRouter&) = delete;
  SensorMessageRouter& operator=(const SensorMessageRouter&) = delete;

  /// Every configured topic (sensor topics, triggers, exposures), sorted by name.
  [[nodiscard]] const std::vector<RoutedTopic>& topics() const;
  /// The configured topic `topic`, or nullptr.
  [[nodiscard]] const RoutedTopic* find(const std::string& topic) const;

  /// Marks each sensor available when its main topic(s) are in `types` (topic → datatype, what
  /// a bag or the ROS master lists).
  /// @throws std::invalid_argument when a configured topic holds another datatype, the message
  ///         starting with `container` (e.g. "ROS bag 'FILE'") and naming topic, both types and
  ///         the preset.
  void check_types(const std::map<std::string, std::string>& types, const std::string& container);

  /// One received message. A topic that is not configured is ignored (false); a message that
  /// does not decode is counted and reported, never thrown. True when the topic is configured.
  /// `receive_ns` is the receive time [ns] (a bag's record time).
  bool push(const std::string& topic, const std::string& datatype, const std::string& md5sum,
            const std::uint8_t* data, std::size_t size, long long receive_ns);
  /// A message of a configured topic that cannot be read at all (a damaged bag chunk): counted
  /// as malformed with `why`.
  void reject(const std::string& topic, long long receive_ns, const std::string& why);
  /// Keeps a problem that is not a message's (e.g. "<bag>": reading stopped).
  void note_problem(const std::string& topic, double receive_s, const std::string& why);
  /// Called with every problem when it is found (the text the report keeps: topic, time and
  /// reason), beyond the first 20 the report keeps: a live consumer's log. {} stops it.
  void set_problem_sink(std::function<void(const std::string& problem)> sink);
  /// Problems found so far, all of them (the report keeps the first 20).
  [[nodiscard]] std::size_t problem_count() const;

  /// The oldest queued measurement once nothing earlier can still arrive (`drain`: at the end of
  /// the input, everything queued); false when none is ready.
  bool next(Measurement& m, bool drain = false);
  /// Measurements queued, not yet released.
  [[nodiscard]] std::size_t pending() const;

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
