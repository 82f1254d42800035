<!-- fire_livwo_node (docs/ros.md): the odometry of one mode on a preset's topics, live.
     The node is found as the ROS package `fire_livwo`: after a build, put the build's ros/
     folder on the package path (ROS_PACKAGE_PATH=build/release/ros:$ROS_PACKAGE_PATH); an
     installed copy is found under PREFIX/share and PREFIX/lib/fire_livwo.
       roslaunch config/ros/fire_livwo.launch mode:=livw calib:=DIR/calibration.yaml -->
<launch>
  <arg name="config" default="$(dirname)/../presets/simulator.yaml"
       doc="the preset: topics, message types, field layouts, clocks (config/presets/*.yaml)"/>
  <arg name="mode" default="lio" doc="full, base, lio, livw, livr, livrw, rio or all"/>
  <arg name="calib" default="" doc="calibration.yaml (default: the preset's calibration)"/>
  <arg name="ground_truth" default="" doc="TUM file whose first pose starts the run (optional)"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link" doc="the IMU frame"/>
  <arg name="publish_tf" default="true"/>
  <arg name="map_rate_hz" default="1.0" doc="map messages per second of data (0: none)"/>
  <arg name="map_voxel_m" default="0.2" doc="map downsampling cube [m] (0: every point)"/>
  <arg name="use_sim_time" default="false" doc="true with `rosbag play --clock`"/>
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <node name="fire_livwo" pkg="fire_livwo" type="fire_livwo_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="calib" value="$(arg calib)"/>
    <param name="ground_truth" value="$(arg ground_truth)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="map_rate_hz" value="$(arg map_rate_hz)"/>
    <param name="map_voxel_m" value="$(arg map_voxel_m)"/>
  </node>
</launch>
