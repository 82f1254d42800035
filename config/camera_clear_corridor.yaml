# The camera channel as a relative (odometric) measurement, for clear air: fire_livwo run
# --config config/camera_clear_corridor.yaml (with --scenario or --bag; docs/vision.md, "The lamps
# and the inherited map error"). The visual map's error is the pose covariance of the views the
# patches were warped from, its position inherited by the pose, so the camera may shrink the
# covariance without counting the same map twice; the patches' gain and offset under the robot's
# lamps are marginalised; the camera leaves roll and pitch to gravity.
# Measured on tests/fusion/data/textured_corridor.yaml (150 m of smooth, coal-textured corridor):
# `base` (LIV) completes 163.6 m with AvgErr 0.242 m, drift 0.27 % where LIO fails at 105.3 m.
# Not for smoke: on the `mine`, `base` and `full` fail in Tunnel1's smoke (s ≈ 13 m) with it.
odometry:
  camera:
    update_covariance: true
    map_error: true
    map_error_inherited: true
    inform_tilt: false
    patch_gain_sigma: 0.2
    patch_offset_sigma_grey: 5.0
