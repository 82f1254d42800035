# The odometry's configuration: every key with its unit, meaning and default (fire_livwo
# run --config FILE.yaml; docs/configuration.md). A key absent or ~ keeps what the code,
# the calibration or the sensor description says; the keys left ~ here are filled from
# the calibration or the radar front end, so running with this file equals running
# without it. Generated from the code: tests/io/test_odometry_config_io.cpp.
# The odometry configuration (docs/configuration.md).
odometry:
  # [s] An IMU interval longer than this is reported as a gap.
  imu_max_gap_s: 0.05
  # With a start pose: take its roll and pitch and start the accelerometer bias at the static
  #   residual; false: roll and pitch from gravity, bias 0.
  use_initial_tilt: true
  # [m/s²] use_initial_tilt falls back to gravity when that residual exceeds this.
  max_initial_acc_bias_m_s2: 0.3
  # IMU noise densities (continuous time).
  imu_noise:
    # [rad/s/√Hz] Gyroscope white noise σ_g. ~: from calibration
    #   imu.gyro_noise_density_radps_rthz (or a preset's sensors.imu.noise), else 0.001.
    gyro_noise_density: ~
    # [m/s²/√Hz] Accelerometer white noise σ_a. ~: from calibration
    #   imu.acc_noise_density_mps2_rthz (or a preset's sensors.imu.noise), else 0.01.
    acc_noise_density: ~
    # [rad/s²/√Hz] Gyroscope bias random walk σ_bg. ~: from calibration
    #   imu.gyro_bias_random_walk_radps2_rthz (or a preset's sensors.imu.noise), else 1.0e-05.
    gyro_bias_random_walk: ~
    # [m/s³/√Hz] Accelerometer bias random walk σ_ba. ~: from calibration
    #   imu.acc_bias_random_walk_mps3_rthz (or a preset's sensors.imu.noise), else 1.0e-04.
    acc_bias_random_walk: ~
  # Static IMU initialisation (gravity, gyro bias).
  initializer:
    # [samples] IMU samples averaged while standing still.
    window_samples: 100
    # [rad/s] Per-axis gyro std above which the window counts as moving.
    max_gyro_std_rad_s: 0.02
    # [m/s²] Per-axis accelerometer std above which the window counts as moving.
    max_acc_std_m_s2: 0.15
    # [m/s²] Nominal gravity (g_G and the accelerometer unit check). ~: from calibration
    #   gravity_mps2, else 9.81.
    gravity_m_s2: ~
    # Accept accelerometers that report in g (|ā| ≈ 1 is scaled by gravity).
    accept_g_units: true
  # The LiDAR channel: point filters, association, robust weights.
  lidar:
    # [m] Points closer than this to the LiDAR are dropped.
    min_range_m: 0.3
    # [m] Points farther than this are dropped (must exceed min_range_m).
    max_range_m: 100.0
    # Points with a lower intensity are dropped; 0 keeps all.
    min_intensity: 0.0
    # Smoke / dust echoes dropped by their discontinuity along each laser's track
    #   (fusion/lidar_echo_filter.hpp; needs ring = laser index, acquisition order).
    echo_filter:
      # false keeps every point.
      enabled: true
      # [m] Points farther than this are kept untested.
      max_range_m: 5.0
      # [points] Strict pass: track neighbours on each side.
      window: 2
      # [pairs] Strict pass: straddling neighbour pairs whose segment passes within δ of the point.
      min_support: 3
      # [points] Rescue pass: strict-pass survivors on each side of a rejected point.
      rescue_window: 3
      # [pairs] Rescue pass: survivor pairs whose line passes within δ of the point.
      rescue_min_support: 3
      # [σ] δ in units of the point's noise √(σ_r² + (r·σ_b)²) (noise.*), at least 5 mm.
      tolerance_sigma: 2.0
      # [deg] A scan whose median angle between consecutive points of a ring exceeds this is not in
      #   track order (or too coarse): left unfiltered.
      max_track_step_deg: 3.0
    # [m] Edge of the downsampling grid cell.
    downsample_voxel_m: 0.2
    # [points] Cap on the points in the update (evenly spread).
    max_update_points: 1800
    # [points] Fewer valid points: the scan is too sparse (no update).
    min_scan_points: 30
    # [points] Fewer plane matches at the predicted state: no update.
    min_matched_points: 20
    # Fewer matched / offered points at the predicted state: no update (the map does not explain the
    #   scan); 0 disables.
    min_match_ratio: 0.05
    # [m²] Added to every point-to-plane σ² (VoxelMap's 0.001 + σ²).
    residual_variance_floor_m2: 0.001
    # [m] While lost, planes are searched as far as 3σ of the pose moves a point, at most this far;
    #   0: the home voxel only.
    lost_search_max_m: 0.5
    # The map's pose uncertainty is one error common to the scan's matches (bounds the update);
    #   false: independent noise per point.
    map_error_common: true
    # With map_error_common: the common error includes the map's rotation; false: an offset only.
    map_error_rotation: true
    # With map_error_common: the map's position (and heading, see map_error_inherit_heading) error
    #   is part of the pose error; false: independent of the prior (Woodbury bound).
    map_error_correlated: true
    # With map_error_correlated: the heading is inherited with the position; false: the scan informs
    #   the heading.
    map_error_inherit_heading: false
    # With map_error_common: the matched planes' fitting errors are common too; false: only in the
    #   per-point σ².
    map_error_plane_fit: false
    # Noise of the LiDAR points.
    noise:
      # [m] 1σ range noise. ~: from calibration lidar.range_noise_m, else 0.02.
      range_sigma_m: ~
      # [deg] 1σ beam-direction noise, each of the two axes. ~: from calibration
      #   lidar.bearing_noise_rad (converted to deg), else 0.05.
      bearing_sigma_deg: ~
    # IRLS weights and the per-frame consistency check.
    robust:
      # [σ] Cauchy kernel scale on the whitened residual r/σ; 0: plain least squares.
      cauchy_scale: 2.0
      # Estimate the noise scale s = max(1, Σwr²/Σw) every iteration and divide the information
      #   by it; false keeps s = 1.
      estimate_noise_scale: true
      # A frame whose final noise scale exceeds this is inconsistent: update rejected, nothing
      #   inserted into the map.
      max_noise_scale: 4.0
    # Degeneracy-aware update: directions without information dropped.
    degeneracy:
      # false: the channel's information enters unchanged.
      enabled: true
      # [m] L: a rotation of 1 rad counts as L metres when eigenvalues are compared; 0: the RMS
      #   range of the matched points.
      characteristic_range_m: 0.0
      # Decide on the information minus what the planes' normal noise alone would put there.
      debias_normal_noise: true
      # s_th: directions below λ_max / s_th of their block are dropped.
      max_eigenvalue_ratio: 1000.0
      # [1/m²] λ_abs: translation directions with less information are dropped (rotation:
      #   λ_abs·L², 1/rad²).
      min_eigenvalue: 100.0
      # A dropped direction returns when its information exceeds this times the keep threshold ...
      release_ratio: 4.0
      # [frames] ... for this many frames in a row.
      release_frames: 10
  # The wheel channel (eq. 12): forward speed and non-holonomic rows.
  wheel:
    # [m/s] σ of the forward speed (encoder quantisation and noise) ... ~: from calibration
    #   wheel.speed_noise_mps, else 0.02.
    sigma_forward_mps: ~
    # ... plus this fraction of the speed (track slip), in quadrature.
    sigma_forward_relative: 0.02
    # [m/s] σ of the zero lateral velocity (NHC).
    sigma_lateral_mps: 0.05
    # [m/s] σ of the zero vertical velocity (NHC).
    sigma_vertical_mps: 0.05
    # [m/s per rad/s] Skid steering: the lateral σ grows by this times |yaw rate|, in quadrature.
    lateral_sigma_per_yaw_rate: 0.1
    # [s] Added to every twist stamp to put it on the IMU clock.
    time_offset_s: 0.0
    # [s] Twists farther apart than this are not interpolated to the frame end ...
    max_interpolation_gap_s: 0.1
    # [s] ... the newest twist is then used at its own stamp if at most this old.
    max_age_s: 0.1
    # Innovation gate: squared Mahalanobis distance (3 DoF) above this drops the twist (16.27 =
    #   χ²₃ at 99.9 %).
    gate_chi2: 16.27
    # Let the NHC inform the heading (world yaw).
    inform_heading: false
    # Use the encoders' yaw rate against the gyro bias.
    use_yaw_rate: false
    # [rad/s] σ of the encoder yaw rate when used. ~: from calibration wheel.yaw_rate_noise_radps,
    #   else 0.05.
    sigma_yaw_rate_radps: ~
    # Estimate the lever arm p_I_W and the scale s_W online (when the state carries them); false
    #   keeps the calibration's.
    estimate_calibration: true
    # [m] Prior σ of p_I_W around the calibration.
    lever_arm_prior_sigma_m: 0.05
    # Prior σ of s_W around the calibration.
    scale_prior_sigma: 0.03
    # [m/√s] Random walk of p_I_W.
    lever_arm_random_walk_m: 1.0e-04
    # [1/√s] Random walk of s_W.
    scale_random_walk: 1.0e-04
  # The radar channels: Doppler (eqs. 7–8) and point-to-plane (eq. 6).
  radar:
    # The scans carry a power / SNR value to filter on (false: min_power_db is ignored). ~: from the
    #   radar front end (--radar-config, or a preset's sensors.radar with an odometry sub-section),
    #   else true.
    use_power: ~
    # [s] Added to every radar stamp to put it on the IMU clock. ~: from the radar front end
    #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 0.0.
    time_offset_s: ~
    # [m/s] Floor of the per-point Doppler σ (the sensor's Doppler resolution). ~: from calibration
    #   radar.doppler_noise_mps, or the radar front end when there is one, else 0.05.
    doppler_sigma_mps: ~
    # Use σ = max(doppler_sigma_mps, the scan's inlier residual σ̂).
    doppler_sigma_from_residuals: true
    # [σ] A point's innovation gate: |h − d| ≤ this · √(σ_d² + σ_h²).
    doppler_point_gate: 3.0
    # The scan's gate: ego-velocity squared Mahalanobis distance (3 DoF) above this drops the scan.
    scan_gate_chi2: 16.27
    # [scans] After this many scans in a row dropped by the scan gate the next is taken (0: never).
    gate_reset_scans: 5
    # [points] Inlier points per scan in the update at most (evenly spaced; 0: all).
    max_doppler_points: 100
    # [m²] Added to every radar point-to-plane σ².
    residual_variance_floor_m2: 0.01
    # [σ] Cauchy IRLS scale on whitened residuals (0: none).
    cauchy_scale: 1.0
    # [points] Fewer matched radar points: the point channel adds nothing this frame.
    min_matched_points: 8
    # Only the ego velocity's static inliers enter the map and the residuals.
    static_points_only: true
    # Insert the frame's static radar points into the shared map.
    insert_into_map: true
    # Insert them also on frames whose LiDAR scan was used (false: only while the LiDAR is blind, so
    #   radar points stay out of the planes the LiDAR builds).
    insert_beside_lidar: false
    # Radar scan filter (range, field of view, power).
    filter:
      # [m] Closer points are dropped. ~: from the radar front end (--radar-config, or a preset's
      #   sensors.radar with an odometry sub-section), else 0.25.
      min_range_m: ~
      # [m] Farther points are dropped (must exceed min_range_m). ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 100.0.
      max_range_m: ~
      # [deg] Points with |azimuth| above this are dropped. ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 60.0.
      max_azimuth_deg: ~
      # [deg] Points with |elevation| above this are dropped. ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 60.0.
      max_elevation_deg: ~
      # [dB] Weaker returns are dropped (with use_power). ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 5.0.
      min_power_db: ~
    # RANSAC + least-squares ego velocity (the static inliers).
    ego_velocity:
      # [m/s] |dᵢ + uᵢ·v| of an inlier. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 0.15.
      inlier_threshold_mps: ~
      # Chance that one sample is outlier-free (sets the iterations). ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 0.999.
      ransac_success_probability: ~
      # Assumed outlier share (sets the iterations). ~: from the radar front end (--radar-config, or
      #   a preset's sensors.radar with an odometry sub-section), else 0.4.
      ransac_outlier_ratio: ~
      # [iterations] Cap on the RANSAC iterations. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 100.
      max_ransac_iterations: ~
      # [points] Fewer points: not estimated. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 5.
      min_points: ~
      # [points] Smaller consensus: rejected. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 5.
      min_inliers: ~
      # cond(HᵀH) above this: rejected (bad geometry). ~: from the radar front end
      #   (--radar-config, or a preset's sensors.radar with an odometry sub-section), else 1000.0.
      max_condition_number: ~
      # [m/s] A σ of v above this: rejected. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 0.2.
      max_sigma_mps: ~
      # [m/s] Floor of the residual σ̂ (few inliers). ~: from the radar front end (--radar-config,
      #   or a preset's sensors.radar with an odometry sub-section), else 0.01.
      min_residual_sigma_mps: ~
      # [m/s] |d| quantile below this: zero velocity. ~: from the radar front end (--radar-config,
      #   or a preset's sensors.radar with an odometry sub-section), else 0.05.
      zero_velocity_threshold_mps: ~
      # Which quantile of |d| (1: all points). ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 0.75.
      zero_velocity_quantile: ~
      # [m/s] σ of each axis at zero velocity. ~: from the radar front end (--radar-config, or a
      #   preset's sensors.radar with an odometry sub-section), else 0.025.
      zero_velocity_sigma_mps: ~
      # RANSAC sampler seed. ~: from the radar front end (--radar-config, or a preset's
      #   sensors.radar with an odometry sub-section), else 1.
      seed: ~
    # Noise of a radar point (spherical coordinates).
    noise:
      # [m] 1σ range noise. ~: from calibration radar.range_noise_m, else 0.1.
      range_sigma_m: ~
      # [deg] 1σ azimuth noise. ~: from calibration radar.azimuth_noise_rad (in deg), else 1.0.
      azimuth_sigma_deg: ~
      # [deg] 1σ elevation noise. ~: from calibration radar.elevation_noise_rad (in deg), else 2.0.
      elevation_sigma_deg: ~
    # Degeneracy-aware update: directions without information dropped.
    degeneracy:
      # false: the channel's information enters unchanged.
      enabled: true
      # [m] L: a rotation of 1 rad counts as L metres when eigenvalues are compared; 0: the RMS
      #   range of the matched points.
      characteristic_range_m: 0.0
      # Decide on the information minus what the planes' normal noise alone would put there.
      debias_normal_noise: true
      # s_th: directions below λ_max / s_th of their block are dropped.
      max_eigenvalue_ratio: 1000.0
      # [1/m²] λ_abs: translation directions with less information are dropped (rotation:
      #   λ_abs·L², 1/rad²).
      min_eigenvalue: 100.0
      # A dropped direction returns when its information exceeds this times the keep threshold ...
      release_ratio: 4.0
      # [frames] ... for this many frames in a row.
      release_frames: 10
  # The iterated error-state Kalman filter.
  ieskf:
    # [iterations] Cap on linearisations per update (FAST-LIO2: 4).
    max_iterations: 4
    # [rad, m] Converged when every step component (|δθ| rad, |δp| m) is below this.
    convergence_threshold: 0.001
  # The VoxelMap (paper §V-A).
  map:
    # [m] Edge of a root voxel; layer l has nodes of voxel_size_m / 2^l.
    voxel_size_m: 0.5
    # Deepest octree layer (0: root only).
    max_layer: 1
    # [points] A root node is fitted when it holds more points than this.
    min_points_to_fit: 5
    # Growth of the fit threshold per octree layer.
    fit_points_growth_per_layer: 2.5
    # [points] A fitted node is refitted after this many new points.
    refit_every_points: 5
    # [points] A node freezes at this many points (must exceed min_points_to_fit).
    max_points_per_node: 50
    # [m²] Planarity: λ0 (variance along the normal) below this.
    planarity_max_min_eigenvalue_m2: 0.0025
    # Planarity: λ0 below this times the points' mean sensor variance along the normal; 0 disables.
    planarity_noise_k: 3.0
    # Planarity: λ1 above this times the mean point variance along its axis; 0 disables.
    planarity_min_mid_to_noise_ratio: 4.0
    # [σ] Match gate: point-to-plane distance below this times σ.
    gate_sigma_k: 3.0
    # Match gate: in-plane distance at most this times √λ_max.
    gate_radius_k: 3.0
    # [m] A point this close to a face of its root voxel also searches the voxel across (at most
    #   voxel_size_m / 2).
    neighbor_margin_m: 0.125
    # [m] Root voxels farther than this (per axis) from the local-map centre are dropped.
    local_map_half_size_m: 50.0
    # [m] The local-map centre moves to the robot when this far from it.
    slide_threshold_m: 8.0
    # [m] Points closer than this to their sensor are dropped (zero-range returns).
    min_range_m: 0.01
    # [m] Points with any |coordinate| beyond this are dropped.
    max_abs_coordinate_m: 1.0e+06
    # Carry the scan-pose covariance of a plane's points (added to the distance variance).
    carry_pose_covariance: true
  # Prior 1σ of the state at initialisation.
  initial:
    # [rad] Attitude (roll/pitch from gravity, yaw given).
    attitude_rad: 0.01
    # [m] Start position.
    position_m: 0.01
    # [m/s] Velocity (at rest).
    velocity_mps: 0.01
    # [rad/s] Gyroscope bias after the static window.
    gyro_bias_rad_s: 0.001
    # [m/s²] Accelerometer bias (not observable at rest).
    acc_bias_m_s2: 0.05
    # [m/s²] Gravity vector in G.
    gravity_m_s2: 0.001
  # Geometric degeneracy detector: O_G and D_G (eqs. 21–23).
  detector:
    # s_p^th: translation score threshold (eigenvalue ratio; paper: 40).
    s_p_threshold: 130.0
    # s_r^th: rotation score threshold (eigenvalue ratio; paper: 40).
    s_r_threshold: 130.0
    # [block eigenvalue] ε of eq. (21).
    epsilon: 1.0e-09
  # Fusion mode and switching (§V-C-3).
  policy:
    # lio, base (liv), livr, livw, livrw, rio, all or full (adaptive); fire_livwo run takes it when
    #   neither --mode, --modes nor --all-modes is given. ~: from fire_livwo run's --mode, else lio.
    mode: ~
    # D_V = 1 when O_V is below this (paper: 0.4).
    o_v_threshold: 0.4
    # A flag set at a threshold clears only past threshold·(1 ∓ this).
    hysteresis: 0.2
    # [frames] Consecutive frames beyond the threshold to set a flag.
    enter_frames: 3
    # [frames] Consecutive frames back past the hysteresis band to clear it.
    leave_frames: 10
    # Camera weight while D_V = 1 (LIVR, LIVRW; 0: no visual update in the smoke).
    camera_weight_degraded: 0.0
    # full: D_V = 1 switches to LIVR / LIVRW (false: D_V is computed and reported, the mode follows
    #   D_G only and the camera stays on in the smoke).
    switch_on_visual: true
    # full: radar points and Doppler on in every mode (false: only in LIVR / LIVRW, while D_V = 1,
    #   as the paper).
    radar_always: true
  # Tracking health: tracking / degraded / lost, recovery.
  tracking:
    # [frames] Frames without a usable update before lost.
    lost_after_frames: 10
    # [frames] Usable updates in a row that end lost.
    recover_after_frames: 3
    # [m/s²] |b_a| beyond this is a divergence.
    max_acc_bias_m_s2: 0.5
    # [rad/s] |b_g| beyond this is a divergence.
    max_gyro_bias_rad_s: 0.1
    # [rad] On entering lost the attitude covariance grows by this (1σ).
    lost_inflate_attitude_rad: 0.02
    # [m] On entering lost the position covariance grows by this (1σ).
    lost_inflate_position_m: 0.3
    # A frame updated by a velocity stage only (Doppler, wheel) counts as usable (rio); false: LiDAR
    #   odometries.
    velocity_only_usable: false
  # The camera channel (sparse direct update, eq. 11) of base / full.
  camera:
    # Pyramid levels, coarse to fine.
    levels: 3
    # [iterations] Gauss–Newton iterations on each coarse level before the update.
    coarse_iterations: 3
    # [grey levels] Photometric noise σ of a patch pixel.
    sigma_grey: 10.0
    # [px] σ of a position error common to a patch's pixels (level 0), marginalised: a patch
    #   informs at most as an image point with this σ; 0 leaves it out.
    patch_position_sigma_px: 0.0
    # σ of a relative gain of the current patch (lamps, smoke), marginalised: brightness changes
    #   are not read as motion; 0 leaves it out.
    patch_gain_sigma: 0.0
    # [grey levels] σ of an offset of the current patch (the smoke's veil, stray light),
    #   marginalised; 0 leaves it out.
    patch_offset_sigma_grey: 0.0
    # [patches] Fewer valid patches: no visual update.
    min_patches: 10
    # [patches] Map points used per image at most (must be >= min_patches).
    max_patches: 400
    # The visual update shrinks the covariance too (false: it moves the pose and τ, the covariance
    #   stays the LiDAR and velocity posterior; docs/vision.md).
    update_covariance: false
    # The visual map's pose error (about the stage prior's) enters the camera's information: it
    #   informs as a pose measurement with covariance H⁻¹ + P_m (false: exact against the map).
    map_error: true
    # With map_error: the map's error is the pose covariance of the views the patches were warped
    #   from; its position is inherited by the pose (P stays at least the views', grows like an
    #   odometry's drift), its rotation independent. false: the stage prior's pose block,
    #   independent.
    map_error_inherited: false
    # The rows inform roll and pitch too (false: of the rotation only the world yaw; gravity
    #   observes the tilt, the camera only against views at the filter's own attitude).
    inform_tilt: true
    # Squared Mahalanobis distance of the visual correction above this rejects the update (22.5:
    #   χ²₆ at 99.9 %).
    gate_chi2: 22.5
    # Prior σ of the inverse exposure τ at initialisation (τ₀ = 1).
    inv_exposure_prior_sigma: 0.1
    # [1/√s] Random walk of τ.
    inv_exposure_random_walk: 0.05
    # Use the recorded exposure time as a prior on τ.
    use_recorded_exposure: true
    # σ of that prior, relative to τ.
    recorded_exposure_sigma: 0.05
    # [s] Added to every image stamp to put it on the IMU clock.
    time_offset_s: 0.0
    # Patch rejection: clipping, texture, occlusion, outliers.
    screen:
      # [grey levels] A pixel at or above this is clipped white.
      saturation_level: 250.0
      # [grey levels] A pixel at or below this is clipped black.
      black_level: 3.0
      # More clipped pixels than this fraction: rejected.
      max_clipped_fraction: 0.1
      # [grey levels] Flatter patches are rejected (low texture).
      min_stddev: 2.0
      # [m] A scan point nearer by more than this occludes.
      occlusion_margin_m: 0.3
      # [px] Window half size of the occlusion test (level 0).
      occlusion_radius_px: 2
      # Outlier above this mean whitened r² per pixel.
      max_mean_sq_residual: 9.0
    # The visual map.
    map:
      # [px] Side of a selection-grid cell (one map point per cell).
      grid_cell_px: 32
      # Observations a point keeps (sliding window).
      max_observations: 8
      # [m] A new observation is stored when the camera moved this far ...
      new_observation_distance_m: 0.3
      # [deg] ... or the viewing direction turned by this much.
      new_observation_angle_deg: 5.0
      # [grey levels²] Smallest Shi–Tomasi score of a new point.
      min_corner_score: 4.0
      # [points] Visual points one root voxel holds at most.
      max_points_per_voxel: 16
      # [points] New points added per image at most (0: one per empty cell).
      max_new_points_per_image: 0
      # [m] Candidates farther than this from the camera are not added.
      max_depth_m: 20.0
      # Every k-th scan point is a candidate and an occluder.
      scan_stride: 1
    # The coloured point-cloud map (DIR/map_coloured.pcd in run).
    colour_map:
      # Build the coloured map from the scans and images.
      enabled: true
      # [m] Cell edge: one coloured point per cell.
      cell_m: 0.1
      # [m] Points farther than this from the camera get no colour.
      max_depth_m: 15.0
      # Colour from every k-th image the camera channel accepts.
      image_stride: 5
      # [cells] Cells at most (≈ 100 bytes each); samples for new cells beyond are dropped and
      #   counted.
      max_cells: 2000000
    # Dark-channel visual degeneracy detector: O_V, D_V (§V-C-1).
    detector:
      # [px] Side of the dark-channel patch Ω (odd).
      patch_size: 15
      # ω of t̃ = 1 − ω·dark(I/A).
      omega: 0.95
      # Share of the brightest dark-channel pixels the airlight is chosen from.
      airlight_fraction: 0.001
      # [px] Stride of the sample grid in rows and columns.
      sample_stride: 4
      # O_V^th of eq. (17): the detector's D_V = 1 when O_V ≤ this.
      threshold: 0.4
      # [fraction of full scale] Below this in every channel the frame is black (no reading).
      min_airlight: 0.02
      # [fraction of full scale] A flatter frame gives no reading.
      min_contrast: 0.01
      # [fraction of the shorter image side] Window of a local airlight; 0: one global airlight (the
      #   paper).
      airlight_window_fraction: 0.25
      # [fraction of the global airlight] The local airlight is at least this.
      local_airlight_floor: 0.5
      # Above this share of clipped pixels the frame is over-exposed (no reading).
      max_saturated_fraction: 0.5
