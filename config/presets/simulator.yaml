# The bags `fire_livwo sim` writes (src/io/bag_writer.cpp; layouts in docs/file_formats.md),
# read through the configured path. Every topic, type and field here is the writer's own, so
# nothing is unverified. Keys, units and defaults: docs/bags.md.
name: fire_livwo simulator bag
# calibration.yaml and (when present) ground_truth.tum / control_points.csv beside the bag.
calibration: beside_bag
# The writer stores each message at its header stamp: nothing is out of order by more than this.
reorder_window_s: 1.0
sensors:
  imu:
    topic: /imu/data
    acc_unit: m/s2
  lidar:
    topic: /lidar/points
    type: sensor_msgs/PointCloud2
    time_field: time        # float32, seconds since header.stamp (the scan start)
    time_unit: s
    time_reference: relative
    scan_stamp: start
  radar:
    topic: /radar/points
    type: sensor_msgs/PointCloud2
    fields:
      doppler: doppler      # range rate, positive receding
      power: power          # SNR [dB]
      doppler_sign: range_rate
    # No `odometry` section: the odometry takes the radar filter, estimator and noise from the
    # calibration, as for an in-process simulation.
  camera:
    topic: /camera/image_raw
    type: sensor_msgs/Image
    exposure_topic: /camera/exposure
  wheel:
    type: nav_msgs/Odometry
    topic: /wheel/odom
