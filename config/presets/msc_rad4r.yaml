# MSC-RAD4R (Oculii Eagle 4D radar, Ouster OS1-128, Xsens MTi-630 IMU, wheel odometry).
# From ../shared/REFERENCES.md: the wheel odometry is a left/right pair of
# geometry_msgs/TwistStamped at 100 Hz; the Eagle's fields are `Doppler Power Range Alpha Beta`
# (with x y z). The Ouster cloud's per-point time is `t` (uint32 ns since the scan start; the
# ouster_ros driver's layout).
# UNVERIFIED (no MSC-RAD4R bag was available here): every topic name (drivers' defaults), that
# the wheel messages carry each wheel's speed in twist.linear.x [m/s], the track width (a
# placeholder for the vehicle's, measure yours), and the Eagle's Doppler sign. Keys: docs/bags.md.
name: MSC-RAD4R
reorder_window_s: 1.0
sensors:
  imu:
    topic: /imu/data               # UNVERIFIED (xsens driver default)
    acc_unit: m/s2
  lidar:
    topic: /os_cloud_node/points   # UNVERIFIED (ouster_ros default)
    type: sensor_msgs/PointCloud2
    time_field: auto               # picks Ouster's `t` (uint32 ns, relative)
    scan_stamp: start
  radar:
    topic: /oculii_radar/point_cloud   # UNVERIFIED
    type: sensor_msgs/PointCloud2
    fields:
      doppler: Doppler             # REFERENCES.md field set
      power: Power                 # REFERENCES.md field set
      doppler_sign: range_rate     # UNVERIFIED
  wheel:
    type: left_right
    left_topic: /wheel/left        # UNVERIFIED
    right_topic: /wheel/right      # UNVERIFIED
    track_width_m: 1.5             # UNVERIFIED placeholder
    pair_max_dt_s: 0.005           # half the 100 Hz period
