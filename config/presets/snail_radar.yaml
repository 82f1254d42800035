# SNAIL-Radar (Continental ARS548, Oculii Eagle, Hesai XT32, Xsens MTi IMU; tunnels).
# From ../shared/REFERENCES.md: the sensor set and the radars' field sets (Eagle `Doppler Power
# Range Alpha Beta` with x y z; ARS548 `v r RCS azimuth elevation`). The Eagle is read here.
# The ARS548 publishes no x y z; to read it instead, replace the radar section's fields with the
# spherical layout (docs/radar.md; angle unit and Doppler sign UNVERIFIED):
#   fields: {range: r, azimuth: azimuth, elevation: elevation, angle_unit: rad, doppler: v,
#            power: RCS}
# The Hesai driver's per-point `timestamp` is float64 absolute seconds (time_field auto
# picks it; Hesai's header stamp is the scan end in some driver versions: scan_stamp end is
# harmless for absolute point times, it matters only without them).
# UNVERIFIED (no SNAIL-Radar bag was available here): every topic name, the IMU's unit, the
# Eagle's Doppler sign. Keys: docs/bags.md.
name: SNAIL-Radar
reorder_window_s: 1.0
sensors:
  imu:
    topic: /mti3dk/imu             # UNVERIFIED
    acc_unit: m/s2                 # UNVERIFIED
  lidar:
    topic: /hesai/pandar           # UNVERIFIED (HesaiLidar_General_ROS default)
    type: sensor_msgs/PointCloud2
    time_field: auto               # Hesai `timestamp`: float64 absolute s
    scan_stamp: start
  radar:
    topic: /radar_enhanced_pcl     # UNVERIFIED (Eagle)
    type: sensor_msgs/PointCloud2
    fields:
      doppler: Doppler
      power: Power
      doppler_sign: range_rate     # UNVERIFIED
