// The ROS bag reader (see bag_io.hpp): structure check (bag_structure.hpp) -> rosbag view ->
// checked decoding (bag_codec.hpp) -> stamp checks -> re-sorting window -> measurements.
#include <fire_livwo/io/bag_io.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Float64.h>

#include "bag_codec.hpp"
#include "bag_structure.hpp"
#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;
using io_detail::time_key;
using io_detail::to_seconds;

constexpr double kReorderWindowS = 1.0;   // header-stamp window for re-sorting recorded bags
constexpr std::size_t kMaxProblems = 20;  // problems kept in the report

/// Order of the re-sorting queue: header stamp [ns], then sensor (in the order of Measurement),
/// then arrival. A node-based map: measurements are never moved while the queue re-sorts.
using PendingKey = std::tuple<long long, int, std::uint64_t>;

/// One message of the bag, decoded (or the reason it could not be).
struct Decoded {
  bool ok = false;
  ros::Time stamp;  // header stamp (the record time when the message did not decode)
  Measurement m;
  std::string why;
};

void add_problem(BagReadReport& r, const std::string& topic, const std::string& stamp,
                 const std::string& reason) {
  if (r.problems.size() < kMaxProblems) {
    r.problems.push_back("topic '" + topic + "' stamp " + stamp + " s: " + reason);
  }
}

std::string stamp_text(const ros::Time& t) { return format_double(to_seconds(t)); }

/// Decodes a message of type Msg with `convert(const Msg&, Decoded&)` (which sets ok and m).
template <typename Msg, typename Convert>
Decoded decode_as(const rosbag::MessageInstance& mi, Convert convert) {
  Decoded d;
  d.stamp = mi.getTime();
  const auto msg = io_detail::instantiate<Msg>(mi, d.why);
  if (msg) {
    d.stamp = msg->header.stamp;
    convert(*msg, d);
  }
  return d;
}

/// A conversion that cannot fail.
template <typename Fn>
auto always(Fn fn) {
  return [fn](const auto& msg, Decoded& d) {
    d.m = fn(msg);
    d.ok = true;
  };
}

/// A conversion `bool fn(const Msg&, T&, std::string& why)` that validates.
template <typename T, typename Fn>
auto checked(Fn fn) {
  return [fn](const auto& msg, Decoded& d) {
    T x;
    d.ok = fn(msg, x, d.why);
    if (d.ok) d.m = std::move(x);
  };
}

}  // namespace

struct BagReader::Impl {
  std::string path;
  BagTopics topics;
  std::string exposure;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  bool source_done = false;
  std::map<long long, double> exposures;    // bag time [ns] → exposure [s]
  std::map<PendingKey, Measurement> queue;  // decoded, waiting to be released in time order
  std::uint64_t seq = 0;
  long long newest_ns = std::numeric_limits<long long>::min();
  long long last_emitted_ns = std::numeric_limits<long long>::min();
  std::map<std::string, long long> last_on_topic;
  io_detail::DamagedMessages damaged;  // found by check_bag_structure()

  bool release(Measurement& m, BagReadReport& r);
  void read_one(BagReadReport& r);
  [[nodiscard]] int kind_of_topic(const std::string& topic) const;
  Decoded decode(const rosbag::MessageInstance& mi, int kind) const;
  void enqueue(const std::string& topic, int kind, const ros::Time& record_time, Decoded&& d,
               BagReadReport& r);
};

/// Moves the oldest decoded measurement into `m` once nothing earlier can still arrive (a
/// measurement more than the window out of order is dropped and reported); false when none is
/// ready.
bool BagReader::Impl::release(Measurement& m, BagReadReport& r) {
  const long long window_ns = static_cast<long long>(kReorderWindowS * 1e9);
  while (!queue.empty() &&
         (source_done || std::get<0>(queue.begin()->first) + window_ns <= newest_ns)) {
    auto node = queue.extract(queue.begin());
    const long long stamp_ns = std::get<0>(node.key());
    if (stamp_ns < last_emitted_ns) {
      ++r.skipped_backwards;
      add_problem(r, io_detail::topic_of(topics, static_cast<SensorKind>(std::get<1>(node.key()))),
                  format_double(stamp_of(node.mapped())),
                  "stamped before an earlier message (more than " + format_double(kReorderWindowS) +
                      " s out of order)");
      continue;
    }
    last_emitted_ns = stamp_ns;
    m = std::move(node.mapped());
    ++r.messages_read;
    return true;
  }
  return false;
}

/// The sensor of a topic, in the order of Measurement; −1 for other topics.
int BagReader::Impl::kind_of_topic(const std::string& topic) const {
  for (int k = 0; k < static_cast<int>(std::variant_size_v<Measurement>); ++k) {
    if (topic == io_detail::topic_of(topics, static_cast<SensorKind>(k))) return k;
  }
  return -1;
}

/// Decodes the message of sensor `kind` (its type, md5sum and layout are checked first).
Decoded BagReader::Impl::decode(const rosbag::MessageInstance& mi, int kind) const {
  switch (static_cast<SensorKind>(kind)) {
    case SensorKind::kImu:
      return decode_as<sensor_msgs::Imu>(mi, always(io_detail::decode_imu));
    case SensorKind::kLidar:
      return decode_as<sensor_msgs::PointCloud2>(mi, checked<LidarScan>(io_detail::decode_lidar));
    case SensorKind::kRadar:
      return decode_as<sensor_msgs::PointCloud2>(mi, checked<RadarScan>(io_detail::decode_radar));
    case SensorKind::kCamera: {
      Decoded d = decode_as<sensor_msgs::Image>(mi, checked<Image>(io_detail::decode_image));
      if (d.ok) {
        const auto e = exposures.find(time_key(mi.getTime()));
        std::get<Image>(d.m).exposure_s = e == exposures.end() ? 0.0 : e->second;
      }
      return d;
    }
    case SensorKind::kWheel:
      return decode_as<nav_msgs::Odometry>(mi, always(io_detail::decode_wheel));
  }
  return {};  // unreachable: `kind` comes from kind_of_topic()
}

/// Checks a decoded message's stamp (unset, or before the previous one on its topic) and queues
/// it for re-sorting; a refused one is counted and reported.
void BagReader::Impl::enqueue(const std::string& topic, int kind, const ros::Time& record_time,
                              Decoded&& d, BagReadReport& r) {
  if (!d.ok) {
    ++r.skipped_malformed;
    add_problem(r, topic, stamp_text(d.stamp), d.why);
    return;
  }
  const long long key = time_key(d.stamp);
  if (key == 0 && time_key(record_time) > 1000000000LL) {
    // A zero header stamp recorded at a real time: the driver left it unset.
    ++r.skipped_malformed;
    add_problem(r, topic, "0",
                "header.stamp is zero (recorded at " + stamp_text(record_time) +
                    " s): the driver left it unset");
    return;
  }
  auto last = last_on_topic.find(topic);
  if (last != last_on_topic.end() && key < last->second) {
    ++r.skipped_backwards;
    add_problem(r, topic, stamp_text(d.stamp),
                "stamped before the previous message on its topic (" +
                    format_double(static_cast<double>(last->second) / 1e9) + " s)");
    return;
  }
  last_on_topic[topic] = key;
  newest_ns = std::max(newest_ns, key);
  queue.emplace(PendingKey{key, kind, seq++}, std::move(d.m));
}

/// Reads the next message of the bag: skips other topics and messages the structure check
/// found damaged, decodes the rest and queues them. A bag that cannot be read past this point
/// (a chunk or index unreadable) ends the source, reported.
void BagReader::Impl::read_one(BagReadReport& r) {
  try {
    if (it == view->end()) {
      source_done = true;
      return;
    }
    const rosbag::MessageInstance& mi = *it;
    const std::string topic = mi.getTopic();
    const int kind = kind_of_topic(topic);
    if (kind < 0) {
      if (topic != exposure) ++r.skipped_unknown_topic;
      ++it;
      return;
    }
    const ros::Time record_time = mi.getTime();
    if (!damaged.empty()) {
      const auto bad = damaged.find({topic, time_key(record_time)});
      if (bad != damaged.end()) {
        ++r.skipped_malformed;
        add_problem(r, topic, stamp_text(record_time), bad->second);
        ++it;
        return;
      }
    }
    Decoded d = decode(mi, kind);
    ++it;  // `mi` is not valid past this point
    enqueue(topic, kind, record_time, std::move(d), r);
  } catch (const std::exception& e) {
    ++r.skipped_malformed;
    add_problem(r, "<bag>", "?", std::string("reading stopped: ") + e.what());
    source_done = true;
  } catch (...) {
    ++r.skipped_malformed;
    add_problem(r, "<bag>", "?", "reading stopped: unknown error");
    source_done = true;
  }
}

BagReader::BagReader(const std::string& path, BagTopics topics) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  s.topics = std::move(topics);
  s.exposure = io_detail::exposure_topic(s.topics.camera);
  s.damaged = io_detail::check_bag_structure(path);  // throws when it cannot be read safely
  try {
    s.bag.open(path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be opened: " + e.what());
  } catch (...) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be opened");
  }
  try {
    rosbag::View exposures(s.bag, rosbag::TopicQuery(s.exposure));
    for (const rosbag::MessageInstance& mi : exposures) {
      if (s.damaged.count({mi.getTopic(), time_key(mi.getTime())})) continue;
      std::string why;
      const auto msg = io_detail::instantiate<std_msgs::Float64>(mi, why);
      if (msg) s.exposures[time_key(mi.getTime())] = msg->data;
    }
    s.view = std::make_unique<rosbag::View>(s.bag);
    s.it = s.view->begin();
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be read: " + e.what());
  }
}

BagReader::~BagReader() = default;

const BagReadReport& BagReader::report() const { return report_; }

bool BagReader::next(Measurement& m) {
  Impl& s = *impl_;
  for (;;) {
    if (s.release(m, report_)) return true;
    if (s.source_done) return false;
    s.read_one(report_);
  }
}

}  // namespace fire_livwo
