# LIO test clip: a 30 m feature-rich, smoke-free tunnel (Tunnel1-like walls: pillars, niches,
# pipe, cable tray, roof bolts) with a gentle bend and grade, driven at 1 m/s with a lighter
# LiDAR (3000 points per scan) so that simulation + odometry take a few seconds.
name: lio_tunnel
seed: 4242
control_points: 10
tunnel: {width_m: 4.6, wall_height_m: 2.3, arch_height_m: 1.1}
sections:
  - {name: rich_a, length_m: 15, turn_deg: 0, grade_pct: 1.5, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 12, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
  - {name: rich_b, length_m: 15, turn_deg: 15, grade_pct: 0.0, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 10, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
trajectory: {speed_mps: 1.0, accel_time_s: 3, still_start_s: 1.5, still_end_s: 0.5,
             lateral_offset_m: 0.2, sensor_height_m: 0.6, max_yaw_rate_radps: 0.2}
lidar: {points_per_scan: 3000}
camera: {width_px: 64, height_px: 48}
