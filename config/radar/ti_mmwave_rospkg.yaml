# Radar front end of the TI mmWave radar + IMU demo bag (christopherdoer/reve demo_datasets,
# ../shared/data/real/ti_mmwave_radar_imu). Keys, units and defaults: docs/radar.md.
bag:
  radar_topic: /ti_mmwave/radar_scan_pcl
  # The driver leaves header.stamp at zero; the trigger before each scan gives its time.
  trigger_topic: /sensor_platform/radar_right/trigger
  trigger_max_age_s: 0.08         # the trigger precedes its scan by ~26 ms (bag record time)
  stamp_offset_s: 0.00925         # stamp the middle of the 18.5 ms radar frame
  imu_topic: /sensor_platform/imu
fields:
  doppler: velocity               # range rate, positive receding
  power: intensity                # SNR [dB]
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
