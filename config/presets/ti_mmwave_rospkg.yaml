# The real TI mmWave radar + IMU demo bag (christopherdoer/reve demo_datasets;
# ../shared/data/real/ti_mmwave_radar_imu/README.md). The same settings as
# config/radar/ti_mmwave_rospkg.yaml (the `--radar-config` file, which keeps working), in the
# preset form of `fire_livwo run --config` and `fire_livwo ego-velocity --config`. Topics,
# fields and clocks are checked against the bag (tests/io/test_sensor_bag_reader.cpp).
# Keys, units and defaults: docs/bags.md; the radar sections: docs/radar.md.
name: TI mmWave radar + IMU (reve demo bag)
sensors:
  imu:
    # Header stamps are in the platform's clock (about 338,525 s behind the record times): the
    # radar below is stamped in the same clock through its trigger.
    topic: /sensor_platform/imu
    stamp: header
    acc_unit: m/s2
    # The platform's IMU (an ADIS16448: datasheet 1.9e-4 rad/s/√Hz and 2.3e-3 m/s²/√Hz); the
    # accelerometer density inflated to 0.06 for the handheld motion and the residual timing and
    # extrinsic errors (see config/radar/ti_mmwave_rospkg.yaml for the figures).
    noise:
      gyro_noise_density: 1.0e-3
      acc_noise_density: 6.0e-2
      gyro_bias_random_walk: 1.0e-5
      acc_bias_random_walk: 1.0e-4
  radar:
    topic: /ti_mmwave/radar_scan_pcl
    type: sensor_msgs/PointCloud2
    # The driver leaves header.stamp at zero; the trigger before each scan gives its time.
    trigger_topic: /sensor_platform/radar_right/trigger
    trigger_max_age_s: 0.08   # the trigger precedes its scan by ~26 ms (bag record time)
    stamp: header
    time_offset_s: 0.00925    # stamp the middle of the 18.5 ms radar frame
    fields:
      doppler: velocity       # range rate, positive receding
      power: intensity        # SNR [dB]
      doppler_sign: range_rate
    filter:
      min_range_m: 0.25
      max_range_m: 100.0
      max_azimuth_deg: 60.0
      max_elevation_deg: 60.0
      min_power_db: 5.0
    ego_velocity:
      inlier_threshold_mps: 0.15
      zero_velocity_threshold_mps: 0.05
      seed: 1
    # What the odometry's radar channels take from here (`fire_livwo run --mode rio`): the
    # Doppler σ and a further time offset (the Doppler describes the motion ~80 ms before the
    # frame middle; see config/radar/ti_mmwave_rospkg.yaml).
    odometry:
      doppler_sigma_mps: 0.12
      time_offset_s: -0.09
    # Radar → IMU: R_I_R = R(q_b_r)·Rz(+90°) of calib_ti_mmwave_rospkg.yaml (the driver's cloud
    # has x forward, y left; the published calibration is for the sensor's own frame).
    extrinsic:
      R_I_R:
        - [0.690246124326, -0.715823862867, -0.105624264273]
        - [-0.706099325573, -0.698248574504, 0.117782301843]
        - [-0.158063374245, -0.006717555594, -0.987406119167]
      p_I_R_m: [0.03, 0.03, -0.06]
