#pragma once
/// @file The ROS1 node `fire_livwo_node` (docs/ros.md): subscribes to a preset's topics
/// (config/presets/*.yaml, what `fire_livwo run --bag F --config PRESET.yaml` reads) as raw
/// bytes, routes them to measurements with the bag reader's SensorMessageRouter, runs them in
/// stamp order through `fire_livwo run`'s pipeline of one mode (app::ModeRun) and publishes what
/// every frame gives: odometry, path, TF, the registered scan, the map (throttled), the mode,
/// the status (tracking / degraded / lost / failed) and O_V, O_G. Only the sensors the mode
/// reads are subscribed to.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include <fire_livwo/io/sensor_message_router.hpp>

#include "mode_run.hpp"
#include "run_options.hpp"
#include "run_source.hpp"

namespace fire_livwo::ros_node {

/// The node's private parameters (docs/ros.md has them with their defaults).
struct NodeParams {
  std::string config;               ///< ~config: the preset (required)
  std::string mode = "lio";         ///< ~mode: one of app::available_modes()
  std::string calib;                ///< ~calib: calibration.yaml ("" = the preset's)
  std::string ground_truth;         ///< ~ground_truth: a TUM file whose first pose starts the run
  std::string odom_frame = "odom";  ///< ~odom_frame
  std::string base_frame = "base_link";  ///< ~base_frame (the IMU frame I)
  bool publish_tf = true;                ///< ~publish_tf
  double map_rate_hz = 1.0;              ///< ~map_rate_hz: map messages per second of data
  double map_voxel_m = 0.2;              ///< ~map_voxel_m: map downsampling cube [m]
  int path_max_poses = 10000;            ///< ~path_max_poses: newest poses kept in the path
  int queue_size = 1000;                 ///< ~queue_size: subscriber queue per topic
  double drain_after_s = 0.5;  ///< ~drain_after_s: input pause [wall s] that flushes the window
  double exposure_max_age_s = 0.05;  ///< ~exposure_max_age_s: image ↔ exposure match [s]

  /// Reads them from the private node handle.
  /// @throws std::invalid_argument naming the parameter and the value.
  static NodeParams read(const ros::NodeHandle& pnh);
};

/// The node (see the file comment). Single-threaded: callbacks run from ros::spin().
class LivwoNode {
 public:
  /// Loads the preset and the calibration, builds the mode's pipeline, subscribes and
  /// advertises. @throws std::exception with a message naming the parameter and the file.
  LivwoNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeParams params);
  ~LivwoNode();
  LivwoNode(const LivwoNode&) = delete;
  LivwoNode& operator=(const LivwoNode&) = delete;

  /// The counts of the input so far (per sensor: messages, measurements, refused).
  [[nodiscard]] const SensorBagReport& input_report() const { return router_.report(); }
  /// A one-paragraph summary of the run (for the log at shutdown).
  [[nodiscard]] std::string summary() const;

 private:
  using Event = ros::MessageEvent<topic_tools::ShapeShifter const>;
  void on_message(const std::string& topic, const Event& event);
  void on_idle(const ros::WallTimerEvent& event);
  void feed(bool drain);
  void on_frame(const app::FrameOutput& f);
  void publish_status(const std::string& status, const std::string& mode);

  NodeParams params_;
  SensorBagConfig preset_;      // the whole preset (calibration, warnings)
  SensorMessageRouter router_;  // its sensors the mode reads
  app::RunOptions options_;
  std::unique_ptr<app::RunSource> source_;
  std::unique_ptr<app::ModeRun> run_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher odometry_pub_, path_pub_, scan_pub_, map_pub_, mode_pub_, status_pub_, o_v_pub_,
      o_g_pub_, tf_pub_, problems_pub_;
  ros::WallTimer idle_timer_;
  ros::WallTime last_input_;
  nav_msgs::Path path_;
  std::vector<std::uint8_t> buffer_;
  std::size_t frames_ = 0, poses_ = 0, pipeline_errors_ = 0, problems_published_ = 0;
  double last_map_t_ = -1e300;
  bool reported_failure_ = false;
  std::string last_status_;
};

}  // namespace fire_livwo::ros_node
