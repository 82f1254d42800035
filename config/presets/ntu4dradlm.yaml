# NTU4DRadLM (Oculii Eagle 4D radar, Livox LiDAR, VectorNav IMU, camera).
# From ../shared/REFERENCES.md: the radar topic is sensor_msgs/PointCloud (v1) with the Doppler
# in channel 0 and the power in channel 2; Livox drivers publish livox_ros_driver/CustomMsg.
# UNVERIFIED (no NTU4DRadLM bag was available here): every topic name below (taken from the
# dataset's usual companions, 4DRadarSLAM's launch files, as remembered, not read), the Eagle's
# Doppler sign, and whether the VectorNav reports m/s². Check with `rosbag info` and the first
# run's report (unavailable sensors are named, not an error). No extrinsics: give them with
# --calib or add `extrinsic` under the radar. Keys: docs/bags.md.
name: NTU4DRadLM
reorder_window_s: 1.0
sensors:
  imu:
    topic: /vectornav/imu          # UNVERIFIED
    acc_unit: m/s2                 # UNVERIFIED
  lidar:
    topic: /livox/lidar            # UNVERIFIED (Livox driver default)
    type: livox_ros_driver/CustomMsg
  radar:
    topic: /radar_enhanced_pcl     # UNVERIFIED
    type: sensor_msgs/PointCloud
    fields:
      doppler: channel0            # REFERENCES.md: Doppler in channel 0
      power: channel2              # REFERENCES.md: power in channel 2
      doppler_sign: range_rate     # UNVERIFIED
  camera:
    topic: /rgb_cam/image_raw/compressed   # UNVERIFIED
    type: sensor_msgs/CompressedImage
