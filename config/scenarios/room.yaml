# Test scenario: a short, wide, cluttered chamber with a gentle bend (all sensors well conditioned).
name: room
seed: 13
tunnel: {width_m: 7.0, wall_height_m: 2.8, arch_height_m: 1.2}
sections:
  - {name: room, length_m: 8, turn_deg: 15, grade_pct: 2, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 40, niches_per_100m: 20, pipe: true, cable_tray: true, roof_bolt_spacing_m: 1.0}
trajectory: {speed_mps: 0.3, accel_time_s: 2, still_start_s: 1, still_end_s: 0.5, sensor_height_m: 0.6}
lidar: {points_per_scan: 3000}
camera: {width_px: 160, height_px: 128}
