# A variant of the built-in `mine` (config/scenarios/mine.yaml) with both degradations at once:
# another seed, 0.35 m/s, a short thin plume in Tunnel1 (40–60 m) and dense smoke in the middle of
# Tunnel3's degenerate straight (170–225 m, densest at 195 m), where the paper's LIVRW mode applies.
#   fire_livwo run --scenario config/scenarios/variants/mine_smoke_in_corridor.yaml --all-modes
name: mine_smoke_in_corridor
seed: 4242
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
  - {start_m: 40, peak_m: 50, end_m: 60, beta_per_m: 0.6, airlight: 0.8, lidar_beta_factor: 0.6}
  - {start_m: 170, peak_m: 195, end_m: 225, beta_per_m: 1.0, airlight: 0.75, lidar_beta_factor: 0.6}
slip:
  - {start_m: 150, end_m: 165, slip_ratio: 0.15, lateral_mps: 0.03}
trajectory:
  speed_mps: 0.35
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
