# LIV test clip: 12 m of the feature-rich, smoke-free test tunnel (lio_tunnel.yaml's first
# section) with a 256×200 camera (the other clips render 64×48, too small for 8×8 patches on 3
# pyramid levels), so LIV and LIO can be compared on the same stream in a few seconds.
name: liv_tunnel
seed: 4242
control_points: 6
tunnel: {width_m: 4.6, wall_height_m: 2.3, arch_height_m: 1.1}
sections:
  - {name: rich_a, length_m: 12, turn_deg: 8, grade_pct: 1.5, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 12, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
trajectory: {speed_mps: 1.0, accel_time_s: 3, still_start_s: 1.5, still_end_s: 0.5,
             lateral_offset_m: 0.2, sensor_height_m: 0.6, max_yaw_rate_radps: 0.2}
lidar: {points_per_scan: 3000}
camera: {width_px: 256, height_px: 200}
