// The ROS node (see livwo_node.hpp).
#include "livwo_node.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <boost/function.hpp>

#include <std_msgs/Float64.h>
#include <std_msgs/String.h>
#include <std_msgs/UInt64.h>
#include <tf2_msgs/TFMessage.h>

#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include "ros_conversions.hpp"

namespace fire_livwo::ros_node {
namespace {

template <class T>
const char* type_name();
template <>
const char* type_name<std::string>() {
  return "a string";
}
template <>
const char* type_name<double>() {
  return "a number";
}
template <>
const char* type_name<int>() {
  return "an integer";
}
template <>
const char* type_name<bool>() {
  return "true or false";
}

/// Reads an optional private parameter, keeping the default when it is not set.
template <class T>
void param(const ros::NodeHandle& pnh, const std::string& name, T& value) {
  if (!pnh.hasParam(name)) return;
  if (!pnh.getParam(name, value)) {
    throw std::invalid_argument("~" + name + " (" + pnh.resolveName(name) + "): must be " +
                                type_name<T>());
  }
}

template <class T>
void require(bool ok, const std::string& name, const T& value, const std::string& why) {
  if (!ok) {
    std::ostringstream s;
    s << "~" << name << " = " << value << ": " << why;
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

NodeParams NodeParams::read(const ros::NodeHandle& pnh) {
  NodeParams p;
  param(pnh, "config", p.config);
  param(pnh, "mode", p.mode);
  param(pnh, "calib", p.calib);
  param(pnh, "ground_truth", p.ground_truth);
  param(pnh, "odom_frame", p.odom_frame);
  param(pnh, "base_frame", p.base_frame);
  param(pnh, "publish_tf", p.publish_tf);
  param(pnh, "map_rate_hz", p.map_rate_hz);
  param(pnh, "map_voxel_m", p.map_voxel_m);
  param(pnh, "path_max_poses", p.path_max_poses);
  param(pnh, "queue_size", p.queue_size);
  param(pnh, "drain_after_s", p.drain_after_s);
  param(pnh, "exposure_max_age_s", p.exposure_max_age_s);
  require(!p.config.empty(), "config", "''",
          "required: a preset (config/presets/*.yaml), as `fire_livwo run --config`");
  const auto& modes = app::available_modes();
  require(std::find(modes.begin(), modes.end(), p.mode) != modes.end(), "mode", "'" + p.mode + "'",
          "must be one of " + app::joined(modes));
  require(!p.odom_frame.empty() && p.odom_frame != p.base_frame, "odom_frame",
          "'" + p.odom_frame + "'", "must be non-empty and differ from ~base_frame");
  require(!p.base_frame.empty(), "base_frame", "''", "must be non-empty");
  require(std::isfinite(p.map_rate_hz) && p.map_rate_hz >= 0.0, "map_rate_hz", p.map_rate_hz,
          "must be >= 0 (0: no map)");
  require(std::isfinite(p.map_voxel_m) && p.map_voxel_m >= 0.0, "map_voxel_m", p.map_voxel_m,
          "must be >= 0 [m] (0: every map point)");
  require(p.path_max_poses >= 1, "path_max_poses", p.path_max_poses, "must be >= 1");
  require(p.queue_size >= 1, "queue_size", p.queue_size, "must be >= 1");
  require(std::isfinite(p.drain_after_s) && p.drain_after_s > 0.0, "drain_after_s", p.drain_after_s,
          "must be > 0 [s]");
  require(std::isfinite(p.exposure_max_age_s) && p.exposure_max_age_s >= 0.0, "exposure_max_age_s",
          p.exposure_max_age_s, "must be >= 0 [s]");
  return p;
}

namespace {

SensorBagConfig load_preset(const std::string& path) {
  try {
    return load_sensor_bag_config(path);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("~config: ") + e.what());
  }
}

/// The preset without the sensors `mode` does not read (not subscribed, not decoded).
SensorBagConfig used_by(SensorBagConfig cfg, const std::string& mode) {
  if (!app::uses_radar(mode)) cfg.radar.reset();
  if (!app::uses_camera(mode)) cfg.camera.reset();
  if (!app::uses_wheel(mode)) cfg.wheel.reset();
  return cfg;
}

}  // namespace

LivwoNode::LivwoNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeParams params)
    : params_(std::move(params)),
      preset_(load_preset(params_.config)),
      router_(used_by(preset_, params_.mode),
              SensorMessageRouterOptions{false, params_.exposure_max_age_s}) {
  const SensorBagConfig& cfg = preset_;
  source_ = std::make_unique<app::RunSource>(
      app::RunSource::for_preset(cfg, params_.config, params_.calib, "~calib"));
  if (!params_.ground_truth.empty()) {
    try {
      source_->truth.poses = read_tum(params_.ground_truth);
    } catch (const std::exception& e) {
      throw std::invalid_argument("~ground_truth = '" + params_.ground_truth + "': " + e.what());
    }
    if (source_->truth.poses.empty()) {
      throw std::invalid_argument("~ground_truth = '" + params_.ground_truth + "': no pose");
    }
    source_->truth.finish();
  }
  options_.config = params_.config;
  options_.calib = params_.calib;
  options_.mode = params_.mode;
  options_.quiet = true;
  options_.continue_after_failure = true;  // a robot's odometry never stops on its own
  const std::string& m = params_.mode;
  if (app::uses_wheel(m) && !cfg.wheel) {
    ROS_WARN("fire_livwo: ~mode %s reads the wheel, but %s has no sensors.wheel", m.c_str(),
             params_.config.c_str());
  }
  if (app::uses_radar(m) && !cfg.radar) {
    ROS_WARN("fire_livwo: ~mode %s reads the radar, but %s has no sensors.radar", m.c_str(),
             params_.config.c_str());
  }
  if (app::uses_camera(m) && !cfg.camera) {
    ROS_WARN("fire_livwo: ~mode %s reads the camera, but %s has no sensors.camera", m.c_str(),
             params_.config.c_str());
  }
  run_ = std::make_unique<app::ModeRun>(m, options_, *source_);
  run_->set_frame_hook([this](const app::FrameOutput& f) { on_frame(f); });
  router_.set_problem_sink([](const std::string& problem) {
    ROS_WARN_THROTTLE(2.0, "fire_livwo: input refused: %s", problem.c_str());
  });

  odometry_pub_ = pnh.advertise<nav_msgs::Odometry>("odometry", 100);
  path_pub_ = pnh.advertise<nav_msgs::Path>("path", 10);
  scan_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("registered_scan", 10);
  map_pub_ = pnh.advertise<sensor_msgs::PointCloud2>("map", 1, true);
  mode_pub_ = pnh.advertise<std_msgs::String>("mode", 10, true);
  status_pub_ = pnh.advertise<std_msgs::String>("status", 10, true);
  o_v_pub_ = pnh.advertise<std_msgs::Float64>("o_v", 10);
  o_g_pub_ = pnh.advertise<std_msgs::Float64>("o_g", 10);
  problems_pub_ = pnh.advertise<std_msgs::UInt64>("input_problems", 10, true);
  if (params_.publish_tf) tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  path_.header.frame_id = params_.odom_frame;

  for (const RoutedTopic& t : router_.topics()) {
    const std::string topic = t.topic;
    boost::function<void(const Event&)> cb = [this, topic](const Event& e) {
      on_message(topic, e);
    };
    ros::SubscribeOptions so;
    so.initByFullCallbackType<const Event&>(topic, static_cast<std::uint32_t>(params_.queue_size),
                                            cb);
    so.transport_hints = ros::TransportHints().tcpNoDelay();
    subscribers_.push_back(nh.subscribe(so));
    ROS_INFO("fire_livwo: subscribed to %s (%s, %s)", topic.c_str(), t.datatype.c_str(),
             router_.report().sensors[static_cast<std::size_t>(t.sensor)].sensor.c_str());
  }
  last_input_ = ros::WallTime::now();
  idle_timer_ = nh.createWallTimer(ros::WallDuration(std::min(0.1, params_.drain_after_s / 2.0)),
                                   &LivwoNode::on_idle, this);
  publish_status("initialising", m);
  ROS_INFO("fire_livwo: mode %s, preset %s, publishing on %s/{odometry, path, ...}", m.c_str(),
           params_.config.c_str(), pnh.getNamespace().c_str());
}

LivwoNode::~LivwoNode() = default;

void LivwoNode::on_message(const std::string& topic, const Event& event) {
  last_input_ = ros::WallTime::now();
  try {
    const auto& msg = event.getConstMessage();
    buffer_.resize(msg->size());
    ros::serialization::OStream out(buffer_.data(), static_cast<std::uint32_t>(buffer_.size()));
    msg->write(out);
    const auto receive_ns = static_cast<long long>(event.getReceiptTime().toNSec());
    router_.push(topic, msg->getDataType(), msg->getMD5Sum(), buffer_.data(), buffer_.size(),
                 receive_ns);
  } catch (const std::exception& e) {
    router_.reject(topic, static_cast<long long>(event.getReceiptTime().toNSec()),
                   std::string("not read: ") + e.what());
  }
  feed(false);
}

void LivwoNode::on_idle(const ros::WallTimerEvent&) {
  if (router_.pending() == 0) return;
  if ((ros::WallTime::now() - last_input_).toSec() < params_.drain_after_s) return;
  feed(true);  // the input paused: nothing older is coming
}

void LivwoNode::feed(bool drain) {
  Measurement m;
  while (router_.next(m, drain)) {
    try {
      run_->add(std::move(m));
    } catch (const std::exception& e) {
      ++pipeline_errors_;
      ROS_ERROR_THROTTLE(2.0, "fire_livwo: the pipeline refused a measurement (%zu so far): %s",
                         pipeline_errors_, e.what());
    }
  }
  const std::size_t problems = router_.problem_count();
  if (problems != problems_published_) {
    problems_published_ = problems;
    std_msgs::UInt64 msg;
    msg.data = problems;
    problems_pub_.publish(msg);
  }
}

void LivwoNode::publish_status(const std::string& status, const std::string& mode) {
  if (status != last_status_) {
    if (status.rfind("lost", 0) == 0) {
      ROS_WARN("fire_livwo: %s", status.c_str());
    } else if (status.rfind("failed", 0) == 0) {
      ROS_ERROR("fire_livwo: %s", status.c_str());
    } else {
      ROS_INFO("fire_livwo: %s", status.c_str());
    }
    last_status_ = status;
  }
  std_msgs::String s;
  s.data = status;
  status_pub_.publish(s);
  std_msgs::String md;
  md.data = mode;
  mode_pub_.publish(md);
}

void LivwoNode::on_frame(const app::FrameOutput& f) {
  ++frames_;
  const ros::Time stamp = ros_time_of(f.t, ros::Time::now());
  std_msgs::Float64 o_v, o_g;
  o_v.data = f.o_v;
  o_g.data = f.o_g;
  o_v_pub_.publish(o_v);
  o_g_pub_.publish(o_g);
  std::string status = f.has_pose ? f.tracking : "initialising";
  if (f.failed) status = "failed: " + f.failure_reason;
  // Before the initialisation the policy has decided nothing: the configured mode.
  publish_status(status, f.has_pose ? std::string(f.mode) : params_.mode);
  if (!f.has_pose) return;
  if (!f.p_G_I.allFinite() || !f.q_G_I.coeffs().allFinite() || !f.v_G.allFinite()) {
    ROS_ERROR_THROTTLE(2.0, "fire_livwo: frame at t = %.3f s has a non-finite state: not published",
                       f.t);
    return;
  }
  ++poses_;
  odometry_pub_.publish(odometry_message(f, stamp, params_.odom_frame, params_.base_frame));
  if (params_.publish_tf) {
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(transform_message(f, stamp, params_.odom_frame, params_.base_frame));
    tf_pub_.publish(tf);
  }
  path_.header.stamp = stamp;
  path_.poses.push_back(pose_message(f, stamp, params_.odom_frame));
  if (path_.poses.size() > static_cast<std::size_t>(params_.path_max_poses)) {
    path_.poses.erase(path_.poses.begin());
  }
  path_pub_.publish(path_);
  if (scan_pub_.getNumSubscribers() > 0) {
    scan_pub_.publish(
        cloud_message(registered_points(f, source_->calibration), stamp, params_.odom_frame));
  }
  if (params_.map_rate_hz > 0.0 && f.t - last_map_t_ >= 1.0 / params_.map_rate_hz) {
    last_map_t_ = f.t;
    if (map_pub_.getNumSubscribers() > 0) {
      map_pub_.publish(cloud_message(downsample(run_->map().export_points(), params_.map_voxel_m),
                                     stamp, params_.odom_frame));
    }
  }
}

std::string LivwoNode::summary() const {
  std::ostringstream s;
  s << "fire_livwo: " << frames_ << " frames, " << poses_ << " poses published, "
    << pipeline_errors_ << " pipeline errors; input:";
  for (const SensorReport& r : router_.report().sensors) {
    s << " " << r.sensor << " " << r.messages << " msgs / " << r.measurements << " used ("
      << r.malformed << " malformed, " << r.zero_stamp << " zero stamp, " << r.backwards
      << " backwards, " << r.out_of_window << " out of window);";
  }
  s << " " << router_.problem_count() << " problems";
  if (!router_.report().problems.empty()) s << ", first: " << router_.report().problems.front();
  return s.str();
}

}  // namespace fire_livwo::ros_node
