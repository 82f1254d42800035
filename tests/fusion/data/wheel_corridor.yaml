# Wheel test clip: 12 m of feature-rich tunnel (the map, the wheel scale and lever arm become
# observable), then a 36 m smooth, repetitive corridor whose axis the LiDAR cannot constrain,
# driven at 1 m/s with a light LiDAR (3000 points per scan). LIO keeps the IMU-propagated σ on the
# axis there; the wheel channel has to bound it (tests/fusion/test_wheel_channel.cpp).
name: wheel_corridor
seed: 515
control_points: 8
tunnel: {width_m: 4.0, wall_height_m: 2.2, arch_height_m: 1.0}
sections:
  - {name: rich, length_m: 12, turn_deg: 10, grade_pct: 0.0, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 12, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
  - {name: corridor, length_m: 36, texture: repetitive, roughness_m: 0.0}
trajectory: {speed_mps: 1.0, accel_time_s: 3, still_start_s: 1.5, still_end_s: 0.5,
             sensor_height_m: 0.6, max_yaw_rate_radps: 0.2}
lidar: {points_per_scan: 3000}
camera: {width_px: 64, height_px: 48}
wheel: {rate_hz: 50, scale: 1.02}
