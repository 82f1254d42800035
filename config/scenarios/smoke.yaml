# Test scenario: 30 m of feature-rich tunnel with dense smoke between 8 m and 22 m.
name: smoke
seed: 12
tunnel: {width_m: 4.5, wall_height_m: 2.2, arch_height_m: 1.0}
sections:
  - {name: smoky, length_m: 30, texture: rich, roughness_m: 0.06, pillars_per_100m: 10,
     niches_per_100m: 5, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
smoke:
  - {start_m: 8, peak_m: 15, end_m: 22, beta_per_m: 1.0, airlight: 0.75}
trajectory: {speed_mps: 0.3, accel_time_s: 2, still_start_s: 1, still_end_s: 0.5, sensor_height_m: 0.6}
lidar: {points_per_scan: 3000}
camera: {width_px: 160, height_px: 128}
