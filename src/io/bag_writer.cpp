// The ROS bag writer (see bag_io.hpp): measurements -> messages (bag_codec.hpp) -> rosbag.
#include <fire_livwo/io/bag_io.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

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
  const std::string& topic = io_detail::topic_of(s.topics, kind_of(m));
  try {
    std::visit(
        [&](const auto& x) {
          const auto msg = io_detail::to_message(x);
          const ros::Time t = bag_time(msg.header.stamp);  // bag time = header stamp
          if constexpr (std::is_same_v<std::decay_t<decltype(x)>, Image>) {
            std_msgs::Float64 exposure;
            exposure.data = x.exposure_s;
            s.bag.write(s.exposure, t, exposure);
          }
          s.bag.write(topic, t, msg);
        },
        m);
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
