// A bag's configured sensors, decoded and sorted by stamp (sensor_bag_reader.hpp): structure
// check (bag_structure.hpp) -> rosbag view over the configured topics -> SensorMessageRouter
// (type check, byte decoders, clock, stamp checks, re-sorting window) -> measurements.
#include <fire_livwo/io/sensor_bag_reader.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <fire_livwo/io/sensor_message_router.hpp>

#include "bag_codec.hpp"
#include "bag_structure.hpp"

namespace fire_livwo {

using io_detail::time_key;

struct SensorBagReader::Impl {
  Impl(SensorBagConfig config, SensorBagReaderOptions options)
      : router(std::move(config), SensorMessageRouterOptions{options.keep_radar_clouds, -1.0}) {}
  std::string path;
  SensorMessageRouter router;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool source_done = false;
  io_detail::DamagedMessages damaged;

  void check_topics();
  void read_exposures();
  void read_one();
  /// Hands one message of a configured topic to the router (or rejects it when its chunk is
  /// damaged).
  void route(const rosbag::MessageInstance& mi);
};

/// Marks each sensor available when its main topic(s) are in the bag; a topic holding another
/// type than configured is an error.
void SensorBagReader::Impl::check_topics() {
  rosbag::View all(bag);
  std::map<std::string, std::string> types;  // topic → datatype in the bag
  for (const rosbag::ConnectionInfo* ci : all.getConnections()) types[ci->topic] = ci->datatype;
  router.check_types(types, "ROS bag '" + path + "'");
}

void SensorBagReader::Impl::route(const rosbag::MessageInstance& mi) {
  const std::string& topic = mi.getTopic();
  const long long key = time_key(mi.getTime());
  const auto bad = damaged.find({topic, key});
  if (bad != damaged.end()) return router.reject(topic, key, bad->second);
  std::vector<std::uint8_t> raw(mi.size());
  {
    ros::serialization::OStream out(raw.data(), static_cast<std::uint32_t>(raw.size()));
    mi.write(out);
  }
  router.push(topic, mi.getDataType(), mi.getMD5Sum(), raw.data(), raw.size(), key);
}

/// Exposures first: an image takes the exposure recorded at its own record time.
void SensorBagReader::Impl::read_exposures() {
  const SensorBagConfig& cfg = router.config();
  if (!cfg.camera || cfg.camera->exposure_topic.empty()) return;
  rosbag::View v(bag, rosbag::TopicQuery(cfg.camera->exposure_topic));
  for (const rosbag::MessageInstance& mi : v) {
    if (damaged.count({mi.getTopic(), time_key(mi.getTime())})) continue;
    route(mi);
  }
}

void SensorBagReader::Impl::read_one() {
  try {
    if (it == view->end()) {
      source_done = true;
      return;
    }
    const rosbag::MessageInstance& mi = *it;
    if (router.find(mi.getTopic()) != nullptr) route(mi);
    ++it;
  } catch (const std::exception& e) {
    router.note_problem("<bag>", 0.0, std::string("reading stopped: ") + e.what());
    source_done = true;
  } catch (...) {
    router.note_problem("<bag>", 0.0, "reading stopped: unknown error");
    source_done = true;
  }
}

SensorBagReader::SensorBagReader(const std::string& path, SensorBagConfig config,
                                 SensorBagReaderOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), options)) {
  Impl& s = *impl_;
  s.path = path;
  s.damaged = io_detail::check_bag_structure(path);  // throws when unsafe to read
  std::vector<std::string> topics;
  for (const RoutedTopic& t : s.router.topics()) {
    if (!t.exposure) topics.push_back(t.topic);
  }
  try {
    s.bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be opened: " + e.what());
  }
  try {
    s.check_topics();
    s.read_exposures();
    s.view = std::make_unique<rosbag::View>(s.bag, rosbag::TopicQuery(topics));
    s.it = s.view->begin();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be read: " + e.what());
  }
}

SensorBagReader::~SensorBagReader() = default;

bool SensorBagReader::next(Measurement& m) {
  Impl& s = *impl_;
  for (;;) {
    if (s.router.next(m, s.source_done)) return true;
    if (s.source_done) return false;
    s.read_one();
  }
}

const PointCloudMessage& SensorBagReader::last_radar_cloud() const {
  return impl_->router.last_radar_cloud();
}

const SensorBagReport& SensorBagReader::report() const { return impl_->router.report(); }

const SensorBagConfig& SensorBagReader::config() const { return impl_->router.config(); }

}  // namespace fire_livwo
