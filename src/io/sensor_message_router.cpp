// A preset's topics → measurements in stamp order (sensor_message_router.hpp): type check ->
// byte decoders (message_decoders.hpp) -> clock (header / receive time, offset, trigger) ->
// stamp checks -> re-sorting window. Shared by SensorBagReader and the ROS node.
#include <fire_livwo/io/sensor_message_router.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/TwistWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>

#include <fire_livwo/core/detail/escape.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include "livox_custom_msg.hpp"
#include "text_util.hpp"

namespace fire_livwo {
namespace {

using detail::escape_bytes;
using io_detail::format_double;

constexpr std::size_t kMaxProblems = 20;
constexpr long long kRealTimeNs = 1000000000LL;  // a receive time past 1 s is a real clock

/// What a topic is for.
enum class Role {
  kImu,
  kLidar,
  kRadar,
  kCamera,
  kWheel,
  kWheelLeft,
  kWheelRight,
  kTrigger,
  kExposure
};

/// The ROS type a topic must hold.
struct RosType {
  std::string datatype;
  std::string md5;
};

template <typename Msg>
RosType ros_type() {
  return {ros::message_traits::datatype<Msg>(), ros::message_traits::md5sum<Msg>()};
}

/// One configured topic.
struct Route {
  Role role = Role::kImu;
  int sensor = 0;  // index into SensorBagReport::sensors
  RosType type;
  SensorClock clock;
  bool aux() const { return role == Role::kTrigger || role == Role::kExposure; }
};

/// Order of the re-sorting queue: stamp [ns], sensor kind, arrival.
using PendingKey = std::tuple<long long, int, std::uint64_t>;

struct Pending {
  Measurement m;
  int sensor = 0;
  std::shared_ptr<PointCloudMessage> cloud;  // radar, with keep_radar_clouds
};

/// One side of a left/right wheel pair waiting for the other.
struct WheelSide {
  bool have = false;
  long long ns = 0;
  double t = 0.0;
  double v = 0.0;
};

long long ns_of(double t) { return std::llround(t * 1e9); }

double seconds_of(long long ns) { return static_cast<double>(ns) / 1e9; }

}  // namespace

struct SensorMessageRouter::Impl {
  SensorBagConfig cfg;
  SensorMessageRouterOptions options;
  SensorBagReport report;
  std::map<std::string, Route> routes;
  std::vector<RoutedTopic> topics;
  std::map<long long, double> exposures;  // receive time [ns] → exposure [s]
  std::map<PendingKey, Pending> queue;
  std::uint64_t seq = 0;
  long long window_ns = 0;
  long long newest_ns = std::numeric_limits<long long>::min();
  long long last_emitted_ns = std::numeric_limits<long long>::min();
  std::map<std::string, long long> last_on_topic;
  bool trigger_pending = false;
  double trigger_stamp = 0.0;
  double trigger_record = -std::numeric_limits<double>::infinity();
  WheelSide left, right;
  PointCloudMessage last_cloud;
  std::function<void(const std::string&)> sink;
  std::size_t problems = 0;

  void problem(const std::string& topic, double record, const std::string& why) {
    keep("topic '" + escape_bytes(topic) + "' record time " + format_double(record) + " s: " + why);
  }
  void keep(std::string text) {
    ++problems;
    if (sink) sink(text);
    if (report.problems.size() < kMaxProblems) report.problems.push_back(std::move(text));
  }
  int add_sensor(const std::string& name, const std::string& topic) {
    SensorReport r;
    r.sensor = name;
    r.topic = topic;
    report.sensors.push_back(r);
    return static_cast<int>(report.sensors.size()) - 1;
  }
  void route(const std::string& topic, Role role, int sensor, RosType type, SensorClock clock) {
    if (topic.empty()) return;
    if (routes.count(topic) != 0) {
      throw std::invalid_argument(cfg.source + ": topic '" + topic +
                                  "' is configured for two sensors");
    }
    routes[topic] = Route{role, sensor, std::move(type), clock};
  }
  void build_routes();
  void exposure(const std::string& topic, const Route& r, const std::string& md5sum,
                const std::uint8_t* d, std::size_t n, long long receive_ns);
  double exposure_at(long long receive_ns);
  void decode(const std::string& topic, const Route& r, const std::uint8_t* d, std::size_t n,
              long long receive_ns);
  void enqueue(const std::string& topic, const Route& r, double stamp, double record,
               Measurement&& m, std::shared_ptr<PointCloudMessage> cloud = nullptr);
  void pair_wheel(const std::string& topic, const Route& r, double stamp, double record, double v);
  bool release(Measurement& m, bool drain);
};

void SensorMessageRouter::Impl::build_routes() {
  const SensorBagConfig& c = cfg;
  if (c.imu) {
    const int i = add_sensor("imu", c.imu->topic);
    route(c.imu->topic, Role::kImu, i, ros_type<sensor_msgs::Imu>(), c.imu->clock);
  }
  if (c.lidar) {
    const int i = add_sensor("lidar", c.lidar->topic);
    RosType type = ros_type<sensor_msgs::PointCloud2>();
    if (c.lidar->type != LidarMessageType::kPointCloud2) {
      type = ros_type<io_detail::livox::CustomMsg>();
      // driver2: the same message (and md5sum) under its own package name.
      if (c.lidar->type == LidarMessageType::kLivox2CustomMsg) {
        type.datatype = "livox_ros_driver2/CustomMsg";
      }
    }
    route(c.lidar->topic, Role::kLidar, i, type, c.lidar->clock);
  }
  if (c.radar) {
    const RadarBagOptions& b = c.radar->front_end.bag;
    const int i = add_sensor("radar", b.radar_topic);
    route(b.radar_topic, Role::kRadar, i,
          c.radar->type == RadarMessageType::kPointCloud2 ? ros_type<sensor_msgs::PointCloud2>()
                                                          : ros_type<sensor_msgs::PointCloud>(),
          c.radar->clock);
    route(b.trigger_topic, Role::kTrigger, i, ros_type<std_msgs::Header>(), c.radar->clock);
  }
  if (c.camera) {
    const int i = add_sensor("camera", c.camera->topic);
    route(c.camera->topic, Role::kCamera, i,
          c.camera->type == CameraMessageType::kImage ? ros_type<sensor_msgs::Image>()
                                                      : ros_type<sensor_msgs::CompressedImage>(),
          c.camera->clock);
    route(c.camera->exposure_topic, Role::kExposure, i, ros_type<std_msgs::Float64>(),
          c.camera->clock);
  }
  if (c.wheel) {
    const WheelTopicConfig& w = *c.wheel;
    if (w.type == WheelSource::kLeftRight) {
      if (!(w.track_width_m > 0.0)) {
        throw std::invalid_argument(cfg.source + ": sensors.wheel.track_width_m = " +
                                    format_double(w.track_width_m) + ": must be > 0");
      }
      const int i = add_sensor("wheel", w.left_topic + " + " + w.right_topic);
      route(w.left_topic, Role::kWheelLeft, i, ros_type<geometry_msgs::TwistStamped>(), w.clock);
      route(w.right_topic, Role::kWheelRight, i, ros_type<geometry_msgs::TwistStamped>(), w.clock);
    } else {
      const int i = add_sensor("wheel", w.topic);
      const RosType t = w.type == WheelSource::kOdometry ? ros_type<nav_msgs::Odometry>()
                        : w.type == WheelSource::kTwistStamped
                            ? ros_type<geometry_msgs::TwistStamped>()
                            : ros_type<geometry_msgs::TwistWithCovarianceStamped>();
      route(w.topic, Role::kWheel, i, t, w.clock);
    }
  }
  if (report.sensors.empty()) throw std::invalid_argument(cfg.source + ": no sensor configured");
  for (const auto& [topic, r] : routes) {
    topics.push_back(RoutedTopic{topic, r.type.datatype, r.type.md5, r.sensor, r.aux(),
                                 r.role == Role::kExposure});
  }
}

/// An exposure message: kept for the images (a wrong definition is skipped silently, as the
/// exposure is optional).
void SensorMessageRouter::Impl::exposure(const std::string& topic, const Route& r,
                                         const std::string& md5sum, const std::uint8_t* d,
                                         std::size_t n, long long receive_ns) {
  if (md5sum != r.type.md5) return;
  try {
    exposures[receive_ns] = decode_float64(d, n);
    ++report.exposures;
  } catch (const std::invalid_argument& e) {
    problem(topic, seconds_of(receive_ns), e.what());
  }
}

/// The exposure of an image received at `receive_ns` (0 when none).
double SensorMessageRouter::Impl::exposure_at(long long receive_ns) {
  if (options.exposure_max_age_s < 0.0) {
    const auto e = exposures.find(receive_ns);
    return e == exposures.end() ? 0.0 : e->second;
  }
  auto e = exposures.upper_bound(receive_ns);
  if (e == exposures.begin()) return 0.0;
  --e;
  const double v = receive_ns - e->first <= ns_of(options.exposure_max_age_s) ? e->second : 0.0;
  exposures.erase(exposures.begin(), e);  // live: older ones can no longer match
  return v;
}

/// Queues a decoded measurement after the stamp checks (zero handled by the caller).
void SensorMessageRouter::Impl::enqueue(const std::string& topic, const Route& r, double stamp,
                                        double record, Measurement&& m,
                                        std::shared_ptr<PointCloudMessage> cloud) {
  SensorReport& s = report.sensors[static_cast<std::size_t>(r.sensor)];
  const long long key = ns_of(stamp);
  const auto last = last_on_topic.find(topic);
  if (last != last_on_topic.end() && key < last->second) {
    ++s.backwards;
    problem(topic, record,
            "stamp " + format_double(stamp) + " s is before the previous message's (" +
                format_double(static_cast<double>(last->second) / 1e9) + " s)");
    return;
  }
  last_on_topic[topic] = key;
  newest_ns = std::max(newest_ns, key);
  queue.emplace(PendingKey{key, static_cast<int>(m.index()), seq++},
                Pending{std::move(m), r.sensor, std::move(cloud)});
}

void SensorMessageRouter::Impl::pair_wheel(const std::string& topic, const Route& r, double stamp,
                                           double record, double v) {
  SensorReport& s = report.sensors[static_cast<std::size_t>(r.sensor)];
  const long long key = ns_of(stamp);
  const auto last = last_on_topic.find(topic);
  if (last != last_on_topic.end() && key < last->second) {
    ++s.backwards;
    problem(topic, record, "stamp " + format_double(stamp) + " s is before the previous one");
    return;
  }
  last_on_topic[topic] = key;
  WheelSide& mine = r.role == Role::kWheelLeft ? left : right;
  WheelSide& other = r.role == Role::kWheelLeft ? right : left;
  const long long max_dt = ns_of(cfg.wheel->pair_max_dt_s);
  if (mine.have) ++s.unpaired;  // the previous one of this side found no partner
  mine = WheelSide{true, key, stamp, v};
  if (other.have && other.ns < key - max_dt) {  // too old to pair with anything
    ++s.unpaired;
    other.have = false;
  }
  if (!other.have) return;
  const double t = 0.5 * (left.t + right.t);
  WheelTwist w = combine_wheel_pair(t, left.v, right.v, cfg.wheel->track_width_m);
  left.have = right.have = false;
  const long long k = ns_of(t);
  newest_ns = std::max(newest_ns, k);
  queue.emplace(PendingKey{k, static_cast<int>(SensorKind::kWheel), seq++},
                Pending{Measurement(std::move(w)), r.sensor, nullptr});
}

/// Decodes one message of the right type and queues what it gives.
void SensorMessageRouter::Impl::decode(const std::string& topic, const Route& r,
                                       const std::uint8_t* d, std::size_t n, long long receive_ns) {
  const double record = seconds_of(receive_ns);
  SensorReport& s = report.sensors[static_cast<std::size_t>(r.sensor)];
  const std::string what =
      "topic '" + escape_bytes(topic) + "' record time " + format_double(record) + " s";
  const bool header_clock = r.clock.stamp == StampSource::kHeader;
  // The stamp of a message whose header stamp is `header` [s]; false (counted) when unset.
  auto resolve = [&](double header, double& stamp) {
    if (header_clock && header == 0.0 && receive_ns > kRealTimeNs) {
      ++s.zero_stamp;
      problem(topic, record,
              "header stamp is zero: the driver left it unset (not placed at t = 0)");
      return false;
    }
    stamp = (header_clock ? header : record) + r.clock.time_offset_s;
    return true;
  };
  try {
    double stamp = 0.0;
    switch (r.role) {
      case Role::kImu: {
        ImuSample x = decode_imu(d, n, cfg.imu->decode, what);
        if (!resolve(x.t, stamp)) return;
        x.t = stamp;
        return enqueue(topic, r, stamp, record, Measurement(std::move(x)));
      }
      case Role::kLidar: {
        LidarScan scan;
        if (cfg.lidar->type != LidarMessageType::kPointCloud2) {  // a Livox CustomMsg
          decode_livox_custom_msg(d, n, scan, what);
          if (!resolve(scan.t, stamp)) return;
          scan.t = stamp;
        } else {
          PointCloudMessage c = decode_pointcloud2(d, n, what);
          if (!resolve(c.header_stamp, stamp)) return;
          c.t = stamp;
          c.record_time = record;
          decode_lidar_cloud(c, cfg.lidar->format, scan, what);
        }
        return enqueue(topic, r, scan.t, record, Measurement(std::move(scan)));
      }
      case Role::kRadar: {
        auto c = std::make_shared<PointCloudMessage>(
            cfg.radar->type == RadarMessageType::kPointCloud2 ? decode_pointcloud2(d, n, what)
                                                              : decode_pointcloud_v1(d, n, what));
        c->record_time = record;
        const RadarBagOptions& b = cfg.radar->front_end.bag;
        if (!b.trigger_topic.empty()) {
          if (!trigger_pending || record - trigger_record > b.trigger_max_age_s) {
            ++s.no_trigger;
            problem(topic, record,
                    "no unused trigger on '" + b.trigger_topic + "' within " +
                        format_double(b.trigger_max_age_s) + " s before the scan");
            return;
          }
          trigger_pending = false;
          stamp = trigger_stamp + r.clock.time_offset_s;
        } else if (!resolve(c->header_stamp, stamp)) {
          return;
        }
        c->t = stamp;
        RadarScan scan;
        decode_radar_cloud(*c, cfg.radar->front_end.fields, scan, what);
        if (const PointFieldInfo* fl = c->field("label")) {  // simulator ground truth
          for (std::size_t i = 0; i < scan.points.size(); ++i) {
            const double v = c->value(c->point(i), *fl);
            scan.points[i].label = v >= 0.0 && v <= 255.0 ? static_cast<std::uint8_t>(v) : 0;
          }
        }
        if (!options.keep_radar_clouds) c.reset();
        return enqueue(topic, r, stamp, record, Measurement(std::move(scan)), std::move(c));
      }
      case Role::kCamera: {
        Image img;
        if (cfg.camera->type == CameraMessageType::kImage) {
          decode_image(d, n, cfg.camera->decode, img, what);
        } else {
          decode_compressed_image(d, n, cfg.camera->decode, img, what);
        }
        if (!resolve(img.t, stamp)) return;
        img.t = stamp;
        img.exposure_s = exposure_at(receive_ns);
        return enqueue(topic, r, stamp, record, Measurement(std::move(img)));
      }
      case Role::kWheel: {
        const WheelTopicConfig& w = *cfg.wheel;
        const WheelMessageType type = w.type == WheelSource::kOdometry ? WheelMessageType::kOdometry
                                      : w.type == WheelSource::kTwistStamped
                                          ? WheelMessageType::kTwistStamped
                                          : WheelMessageType::kTwistWithCovarianceStamped;
        WheelTwist x = decode_wheel_twist(d, n, type, w.yaw_rate, what);
        if (!resolve(x.t, stamp)) return;
        x.t = stamp;
        return enqueue(topic, r, stamp, record, Measurement(std::move(x)));
      }
      case Role::kWheelLeft:
      case Role::kWheelRight: {
        const WheelTwist x = decode_wheel_speed(d, n, what);
        if (!resolve(x.t, stamp)) return;
        return pair_wheel(topic, r, stamp, record, x.v_W.x());
      }
      case Role::kTrigger: {
        const double h = decode_header_stamp(d, n, what);
        ++report.triggers;
        trigger_pending = true;
        trigger_stamp = header_clock ? h : record;
        trigger_record = record;
        return;
      }
      case Role::kExposure:
        return;  // exposure()
    }
  } catch (const std::invalid_argument& e) {
    ++s.malformed;
    problem(topic, record, e.what());
  }
}

/// Moves the oldest queued measurement into `m` once nothing earlier can still arrive.
bool SensorMessageRouter::Impl::release(Measurement& m, bool drain) {
  while (!queue.empty() && (drain || std::get<0>(queue.begin()->first) + window_ns <= newest_ns)) {
    auto node = queue.extract(queue.begin());
    Pending& p = node.mapped();
    SensorReport& s = report.sensors[static_cast<std::size_t>(p.sensor)];
    const long long key = std::get<0>(node.key());
    if (key < last_emitted_ns) {
      ++s.out_of_window;
      keep("topic '" + escape_bytes(s.topic) + "' stamp " + format_double(stamp_of(p.m)) +
           " s: more than " + format_double(cfg.reorder_window_s) +
           " s out of order (reorder_window_s): dropped");
      continue;
    }
    last_emitted_ns = key;
    ++s.measurements;
    if (p.cloud) {
      last_cloud = std::move(*p.cloud);
    } else if (options.keep_radar_clouds && m.index() == 2) {
      last_cloud = PointCloudMessage{};
    }
    m = std::move(p.m);
    return true;
  }
  return false;
}

SensorMessageRouter::SensorMessageRouter(SensorBagConfig config, SensorMessageRouterOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.cfg = std::move(config);
  s.options = options;
  if (!(s.cfg.reorder_window_s >= 0.0) || !std::isfinite(s.cfg.reorder_window_s)) {
    throw std::invalid_argument(s.cfg.source + ": reorder_window_s = " +
                                format_double(s.cfg.reorder_window_s) + ": must be >= 0");
  }
  s.window_ns = ns_of(s.cfg.reorder_window_s);
  s.build_routes();
}

SensorMessageRouter::~SensorMessageRouter() = default;

const std::vector<RoutedTopic>& SensorMessageRouter::topics() const { return impl_->topics; }

const RoutedTopic* SensorMessageRouter::find(const std::string& topic) const {
  const auto& t = impl_->topics;
  const auto it =
      std::lower_bound(t.begin(), t.end(), topic,
                       [](const RoutedTopic& a, const std::string& b) { return a.topic < b; });
  return it != t.end() && it->topic == topic ? &*it : nullptr;
}

void SensorMessageRouter::check_types(const std::map<std::string, std::string>& types,
                                      const std::string& container) {
  Impl& s = *impl_;
  std::vector<int> present(s.report.sensors.size(), 0), needed(s.report.sensors.size(), 0);
  for (const auto& [topic, r] : s.routes) {
    const bool main = !r.aux();
    if (main) ++needed[static_cast<std::size_t>(r.sensor)];
    const auto t = types.find(topic);
    if (t == types.end()) continue;
    if (t->second != r.type.datatype) {
      throw std::invalid_argument(container + ": topic '" + topic + "' holds " +
                                  escape_bytes(t->second) + ", but " + s.cfg.source +
                                  " configures it as " + r.type.datatype);
    }
    if (main) {
      ++present[static_cast<std::size_t>(r.sensor)];
      s.report.sensors[static_cast<std::size_t>(r.sensor)].bag_type = t->second;
    }
  }
  for (std::size_t i = 0; i < s.report.sensors.size(); ++i) {
    s.report.sensors[i].available = present[i] == needed[i];
  }
}

bool SensorMessageRouter::push(const std::string& topic, const std::string& datatype,
                               const std::string& md5sum, const std::uint8_t* data,
                               std::size_t size, long long receive_ns) {
  Impl& s = *impl_;
  const auto it = s.routes.find(topic);
  if (it == s.routes.end()) return false;
  const Route& r = it->second;
  if (r.role == Role::kExposure) {
    s.exposure(topic, r, md5sum, data, size, receive_ns);
    return true;
  }
  SensorReport& rep = s.report.sensors[static_cast<std::size_t>(r.sensor)];
  if (!r.aux()) ++rep.messages;
  const double record = seconds_of(receive_ns);
  if (datatype != r.type.datatype) {
    ++rep.malformed;
    s.problem(topic, record,
              "message type '" + escape_bytes(datatype) + "', expected '" + r.type.datatype + "'");
    return true;
  }
  if (md5sum != r.type.md5) {
    ++rep.malformed;
    s.problem(topic, record,
              "message definition (md5sum " + escape_bytes(md5sum) + ") differs from " +
                  r.type.datatype + "'s (" + r.type.md5 + ")");
    return true;
  }
  s.decode(topic, r, data, size, receive_ns);
  return true;
}

void SensorMessageRouter::reject(const std::string& topic, long long receive_ns,
                                 const std::string& why) {
  Impl& s = *impl_;
  const auto it = s.routes.find(topic);
  if (it == s.routes.end()) return;
  SensorReport& rep = s.report.sensors[static_cast<std::size_t>(it->second.sensor)];
  if (!it->second.aux()) ++rep.messages;
  ++rep.malformed;
  s.problem(topic, seconds_of(receive_ns), why);
}

void SensorMessageRouter::note_problem(const std::string& topic, double receive_s,
                                       const std::string& why) {
  impl_->problem(topic, receive_s, why);
}

void SensorMessageRouter::set_problem_sink(std::function<void(const std::string&)> sink) {
  impl_->sink = std::move(sink);
}

std::size_t SensorMessageRouter::problem_count() const { return impl_->problems; }

bool SensorMessageRouter::next(Measurement& m, bool drain) { return impl_->release(m, drain); }

std::size_t SensorMessageRouter::pending() const { return impl_->queue.size(); }

const PointCloudMessage& SensorMessageRouter::last_radar_cloud() const { return impl_->last_cloud; }

const SensorBagReport& SensorMessageRouter::report() const { return impl_->report; }

const SensorBagConfig& SensorMessageRouter::config() const { return impl_->cfg; }

}  // namespace fire_livwo
