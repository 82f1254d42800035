// The ROS bag writer (see bag_io.hpp): measurements -> messages (bag_codec.hpp) -> rosbag.
#include <fire_livwo/io/bag_io.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <rosbag/bag.h>
#include <std_msgs/Float64.h>

#include "bag_codec.hpp"

namespace fire_livwo {

using io_detail::bag_time;

struct BagWriter::Impl {
  std::string path;
  BagTopics topics;
  std::string exposure;
  rosbag::Bag bag;
  bool open = false;
};

BagWriter::BagWriter(const std::string& path, BagTopics topics) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->topics = std::move(topics);
  impl_->exposure = io_detail::exposure_topic(impl_->topics.camera);
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
    impl_->bag.setCompression(rosbag::compression::Uncompressed);
  } catch (const std::exception& e) {
    throw std::runtime_error("ROS bag '" + path + "' cannot be created: " + e.what());
  }
  impl_->open = true;
}

void BagWriter::write(const Measurement& m) {
  Impl& s = *impl_;
  if (!s.open) throw std::runtime_error("BagWriter '" + s.path + "': write after close()");
  // Each message's bag time is its header stamp.
  const auto put = [&s](const std::string& topic, const auto& msg, const ros::Time& stamp) {
    s.bag.write(topic, bag_time(stamp), msg);
  };
  try {
    switch (kind_of(m)) {
      case SensorKind::kImu: {
        const auto msg = io_detail::imu_message(std::get<ImuSample>(m));
        put(s.topics.imu, msg, msg.header.stamp);
        break;
      }
      case SensorKind::kLidar: {
        const auto msg = io_detail::lidar_message(std::get<LidarScan>(m));
        put(s.topics.lidar, msg, msg.header.stamp);
        break;
      }
      case SensorKind::kRadar: {
        const auto msg = io_detail::radar_message(std::get<RadarScan>(m));
        put(s.topics.radar, msg, msg.header.stamp);
        break;
      }
      case SensorKind::kCamera: {
        const Image& img = std::get<Image>(m);
        const auto msg = io_detail::image_message(img);
        std_msgs::Float64 exposure;
        exposure.data = img.exposure_s;
        put(s.exposure, exposure, msg.header.stamp);
        put(s.topics.camera, msg, msg.header.stamp);
        break;
      }
      case SensorKind::kWheel: {
        const auto msg = io_detail::wheel_message(std::get<WheelTwist>(m));
        put(s.topics.wheel, msg, msg.header.stamp);
        break;
      }
    }
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error("BagWriter '" + s.path + "': " + e.what());
  }
}

void BagWriter::close() {
  if (!impl_ || !impl_->open) return;
  impl_->open = false;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    throw std::runtime_error("BagWriter '" + impl_->path + "': closing failed: " + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {
  }
}

}  // namespace fire_livwo
