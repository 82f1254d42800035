// Radar clouds and IMU of a ROS bag, fields kept, stamps from the header or a trigger topic
// (radar_bag_reader.hpp).
#include <fire_livwo/io/radar_bag_reader.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Header.h>

#include "bag_codec.hpp"
#include "bag_structure.hpp"
#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;
using io_detail::time_key;
using io_detail::to_seconds;

constexpr std::size_t kMaxProblems = 20;

PointCloudMessage to_cloud(const sensor_msgs::PointCloud2& c) {
  PointCloudMessage m;
  m.header_stamp = to_seconds(c.header.stamp);
  m.t = m.header_stamp;
  m.frame_id = c.header.frame_id;
  m.height = c.height;
  m.width = c.width;
  m.point_step = c.point_step;
  m.row_step = c.row_step;
  m.is_bigendian = c.is_bigendian != 0;
  m.fields.reserve(c.fields.size());
  for (const auto& f : c.fields) m.fields.push_back({f.name, f.offset, f.datatype, f.count});
  m.data = c.data;
  return m;
}

}  // namespace

struct RadarBagReader::Impl {
  RadarBagOptions o;
  rosbag::Bag bag;
  std::unique_ptr<rosbag::View> view;
  rosbag::View::iterator it;
  io_detail::DamagedMessages damaged;
  bool trigger_pending = false;  // a trigger not yet used by a cloud
  double trigger_stamp = 0.0;    // its header stamp [s]
  double trigger_record = -std::numeric_limits<double>::infinity();  // its record time [s]
};

RadarBagReader::RadarBagReader(const std::string& path, RadarBagOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.o = std::move(options);
  if (s.o.radar_topic.empty()) throw std::invalid_argument("RadarBagReader: radar topic is empty");
  if (!(s.o.trigger_max_age_s >= 0.0) || !std::isfinite(s.o.stamp_offset_s)) {
    throw std::invalid_argument(
        "RadarBagReader: trigger_max_age_s = " + format_double(s.o.trigger_max_age_s) +
        ", stamp_offset_s = " + format_double(s.o.stamp_offset_s) + ": need >= 0 and finite");
  }
  s.damaged = io_detail::check_bag_structure(path);  // throws when unsafe to read
  std::vector<std::string> topics{s.o.radar_topic};
  if (!s.o.trigger_topic.empty()) topics.push_back(s.o.trigger_topic);
  if (!s.o.imu_topic.empty()) topics.push_back(s.o.imu_topic);
  try {
    s.bag.open(path, rosbag::bagmode::Read);
    s.view = std::make_unique<rosbag::View>(s.bag, rosbag::TopicQuery(topics));
    s.it = s.view->begin();
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be read: " + e.what());
  }
}

RadarBagReader::~RadarBagReader() = default;

bool RadarBagReader::next(RadarBagItem& item) {
  Impl& s = *impl_;
  auto problem = [this](const std::string& topic, double record, const std::string& why) {
    if (report_.problems.size() < kMaxProblems) {
      report_.problems.push_back("topic '" + topic + "' record time " + format_double(record) +
                                 " s: " + why);
    }
  };
  try {
    while (s.it != s.view->end()) {
      const rosbag::MessageInstance& mi = *s.it;
      const std::string topic = mi.getTopic();
      const double record = to_seconds(mi.getTime());
      const auto bad = s.damaged.find({topic, time_key(mi.getTime())});
      if (bad != s.damaged.end()) {
        ++report_.skipped_malformed;
        problem(topic, record, bad->second);
        ++s.it;
        continue;
      }
      std::string why;
      if (topic == s.o.radar_topic) {
        const auto msg = io_detail::instantiate<sensor_msgs::PointCloud2>(mi, why);
        ++s.it;
        if (!msg) {
          ++report_.skipped_malformed;
          problem(topic, record, why);
          continue;
        }
        PointCloudMessage cloud = to_cloud(*msg);
        cloud.record_time = record;
        if (!s.o.trigger_topic.empty()) {
          if (!s.trigger_pending || record - s.trigger_record > s.o.trigger_max_age_s) {
            ++report_.skipped_no_stamp;
            problem(topic, record,
                    "no unused trigger on '" + s.o.trigger_topic + "' within " +
                        format_double(s.o.trigger_max_age_s) + " s before the cloud");
            continue;
          }
          cloud.t = s.trigger_stamp;
          s.trigger_pending = false;
        } else if (time_key(msg->header.stamp) == 0) {
          ++report_.skipped_no_stamp;
          problem(topic, record, "header.stamp is zero and no trigger topic is set");
          continue;
        }
        cloud.t += s.o.stamp_offset_s;
        ++report_.clouds;
        item = std::move(cloud);
        return true;
      }
      if (topic == s.o.trigger_topic) {
        const auto msg = io_detail::instantiate<std_msgs::Header>(mi, why);
        ++s.it;
        if (!msg) {
          ++report_.skipped_malformed;
          problem(topic, record, why);
          continue;
        }
        ++report_.triggers;
        s.trigger_pending = true;
        s.trigger_stamp = to_seconds(msg->stamp);
        s.trigger_record = record;
        continue;
      }
      // the IMU topic
      const auto msg = io_detail::instantiate<sensor_msgs::Imu>(mi, why);
      ++s.it;
      if (!msg) {
        ++report_.skipped_malformed;
        problem(topic, record, why);
        continue;
      }
      ++report_.imu;
      item = io_detail::decode_imu(*msg);
      return true;
    }
  } catch (const std::exception& e) {
    ++report_.skipped_malformed;
    problem("<bag>", 0.0, std::string("reading stopped: ") + e.what());
    s.it = s.view->end();
  }
  return false;
}

}  // namespace fire_livwo
