# Vision experiment (issue 10: "on a texture-rich but geometrically weak segment, LIV drifts less
# than LIO"; docs/vision.md, "Not there yet"): 12 m of feature-rich tunnel, then a 150 m straight,
# smooth corridor without clutter and beyond the LiDAR's reach of an end wall — no geometry along
# its axis — whose walls are coal with seams (rich visible texture). 1 m/s, a light LiDAR.
#   fire_livwo run --scenario tests/fusion/data/textured_corridor.yaml --modes lio,base --out DIR
name: textured_corridor
seed: 616
control_points: 8
tunnel: {width_m: 4.0, wall_height_m: 2.2, arch_height_m: 1.0}
sections:
  - {name: rich, length_m: 12, turn_deg: 10, grade_pct: 0.0, texture: rich, roughness_m: 0.08,
     pillars_per_100m: 12, niches_per_100m: 6, roof_bolt_spacing_m: 1.2, pipe: true, cable_tray: true}
  - {name: corridor, length_m: 150, texture: rich, roughness_m: 0.0}
trajectory: {speed_mps: 1.0, accel_time_s: 3, still_start_s: 1.5, still_end_s: 0.5,
             sensor_height_m: 0.6, max_yaw_rate_radps: 0.2}
lidar: {points_per_scan: 3000}
camera: {width_px: 320, height_px: 256}
