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
# What the odometry's radar channels take from this file (`fire_livwo run --mode rio`).
odometry:
  # Per-point Doppler σ [m/s] (see `imu` below).
  doppler_sigma_mps: 0.12
  # Added to the scan stamps: the Doppler describes the motion about 80 ms before the frame
  # middle. With the RIO the moving scans' Doppler NIS is smallest for -0.07 to -0.09 s before
  # the stamp_offset_s above (at 0: mean NIS 14 and more, and the gate locks the radar out
  # without its reset); EKF-RIO estimates this offset online on the same data.
  time_offset_s: -0.09
# Radar → IMU, for the radar–inertial odometry (`fire_livwo run --mode rio`). The published
# calibration (calib_ti_mmwave_rospkg.yaml: q_b_r, l_b_r) is for the TI sensor's own frame
# (y forward, x right); the driver's cloud has x forward, y left, i.e. p_sensor = Rz(+90°)·p_cloud,
# so R_I_R here = R(q_b_r)·Rz(+90°). With q_b_r applied to the cloud as it stands, the IMU
# predicts the radar's velocity changes worse than a constant velocity does
# (tests/radar/test_radar_real_bag.cpp, ConsecutiveVelocitiesAgreeWithTheIntegratedImu).
extrinsic:
  R_I_R:
    - [0.690246124326, -0.715823862867, -0.105624264273]
    - [-0.706099325573, -0.698248574504, 0.117782301843]
    - [-0.158063374245, -0.006717555594, -0.987406119167]
  p_I_R_m: [0.03, 0.03, -0.06]
# The platform's IMU (an ADIS16448: datasheet 1.9e-4 rad/s/√Hz and 2.3e-3 m/s²/√Hz). The
# accelerometer density is inflated to 0.06 for the handheld motion and the residual timing and
# extrinsic errors between IMU and radar: with it and a Doppler σ of 0.12 m/s the RIO's Doppler
# NIS over the 201 moving scans has mean 2.9 (3 if consistent), 93 % inside χ²(3, 95 %); with
# 0.01 and 0.05 m/s the mean was 14 and the gate locked the radar out.
imu:
  gyro_noise_density: 1.0e-3
  acc_noise_density: 6.0e-2
  gyro_bias_random_walk: 1.0e-5
  acc_bias_random_walk: 1.0e-4
