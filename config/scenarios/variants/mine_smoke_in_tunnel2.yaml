# A variant of the built-in `mine` (config/scenarios/mine.yaml) for checking that the mode policy
# has no constants tuned to the mine's layout: another seed, a robot 1.5× faster (0.45 m/s), one
# smoke plume across the end of Tunnel1 and the start of Tunnel2 (70–125 m, densest at 95 m), no
# lingering haze, a shorter, milder slip zone. Same tunnels, so Tunnel3 (135–280 m) stays the
# degenerate corridor.
#   fire_livwo run --scenario config/scenarios/variants/mine_smoke_in_tunnel2.yaml --all-modes
name: mine_smoke_in_tunnel2
seed: 7
control_points: 20
tunnel:
  width_m: 4.6
  wall_height_m: 2.3
  arch_height_m: 1.1
  end_extension_m: 60  # the route stops in the final bend, 60 m before the end wall
sections:
  - {name: Tunnel1, length_m: 30, turn_deg: 0, grade_pct: 1.5, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 12, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
  - {name: Tunnel1, length_m: 30, turn_deg: 20, grade_pct: 3.0, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 10, niches_per_100m: 6, galleries_per_100m: 3.5, roof_bolt_spacing_m: 1.2,
     pipe: true, cable_tray: true}
  - {name: Tunnel1, length_m: 35, turn_deg: 0, grade_pct: 0.0, texture: rich, roughness_m: 0.07,
     pillars_per_100m: 10, niches_per_100m: 5, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
  - {name: Tunnel2, length_m: 40, turn_deg: -25, grade_pct: -1.0, texture: weak, roughness_m: 0.03,
     pillars_per_100m: 2, cable_tray: true}
  - {name: Tunnel3, length_m: 100, turn_deg: 0, grade_pct: 0.0, texture: repetitive,
     roughness_m: 0.004, roof_bolt_spacing_m: 1.0}
  - {name: Tunnel3, length_m: 45, turn_deg: 12, grade_pct: 0.0, texture: repetitive,
     roughness_m: 0.004, roof_bolt_spacing_m: 1.0}
smoke:
  - {start_m: 70, peak_m: 95, end_m: 125, beta_per_m: 0.8, airlight: 0.7, lidar_beta_factor: 0.6}
slip:
  - {start_m: 200, end_m: 210, slip_ratio: 0.1, lateral_mps: 0.02}
trajectory:
  speed_mps: 0.45
  accel_time_s: 4
  still_start_s: 2
  still_end_s: 1
  lateral_offset_m: 0.2
  sensor_height_m: 0.6
  max_yaw_rate_radps: 0.2
  start_position_m: [-6.261, 1.222, -0.332]
  start_heading_deg: 0
imu:
  rate_hz: 200
lidar:
  rate_hz: 10
  points_per_scan: 10000
  fov_horizontal_deg: 70.4
  fov_vertical_deg: 77.2
  range_noise_m: 0.02
radar:
  rate_hz: 12.5
camera:
  rate_hz: 10
  width_px: 320
  height_px: 256
  exposure_ms: 10
wheel:
  rate_hz: 50
  scale: 1.02
