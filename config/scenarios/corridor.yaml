# Test scenario: a 40 m straight, smooth, repetitive corridor (LiDAR degeneracy along the axis).
name: corridor
seed: 11
tunnel: {width_m: 4.0, wall_height_m: 2.2, arch_height_m: 1.0}
sections:
  - {name: corridor, length_m: 40, texture: repetitive, roughness_m: 0.0, roof_bolt_spacing_m: 1.0}
trajectory: {speed_mps: 0.3, accel_time_s: 2, still_start_s: 1, still_end_s: 0.5, sensor_height_m: 0.6}
lidar: {points_per_scan: 3000}
camera: {width_px: 160, height_px: 128}
