# Visual switch clip: the built-in `smoke` tunnel (30 m, feature-rich, dense smoke between 8 and
# 22 m) driven at 0.6 m/s, so that `full` crosses into the smoke and out of it in ~55 s of data.
# check_run_switch.cmake scores where D_V turned on and off against the true camera
# transmittance (conditions, below the policy's O_V threshold): within ±3 m (issue 11).
name: smoke_switch
seed: 12
control_points: 6
tunnel: {width_m: 4.5, wall_height_m: 2.2, arch_height_m: 1.0}
sections:
  - {name: smoky, length_m: 30, texture: rich, roughness_m: 0.06, pillars_per_100m: 10,
     niches_per_100m: 5, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
smoke:
  - {start_m: 8, peak_m: 15, end_m: 22, beta_per_m: 1.0, airlight: 0.75}
trajectory: {speed_mps: 0.6, accel_time_s: 2, still_start_s: 1, still_end_s: 0.5,
             sensor_height_m: 0.6}
lidar: {points_per_scan: 3000}
camera: {width_px: 160, height_px: 128}
