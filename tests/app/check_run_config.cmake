# `fire_livwo run --config FILE.yaml` on a short clip: cmake -DCLI=... -DSCENARIO=... -DOUT=...
# -DSHIPPED=config/odometry.yaml -P check_run_config.cmake. Checks that
#   - the shipped defaults change nothing: the same trajectory as without --config;
#   - an odometry key changes the run: lidar.max_update_points = 300 caps the matched points
#     (summary.json matched_median, above 1000 without it; the run still completes), policy.mode selects the mode when
#     no mode option is given, and DIR/odometry.yaml holds the key;
#   - with -DCAMERA_SCENARIO=... (the vision module built): the section's `camera` keys reach the
#     camera channel of `--mode base`;
#   - with -DPRESET=config/presets/simulator.yaml (ROS bags built): a bag preset carrying an
#     `odometry` section, read with --bag on the clip's simulated bag, applies it;
#   - an explicit CLI flag overrides the file (--print-config);
#   - a bad key fails naming the file, the key path and the value; a bag preset is refused with
#     --scenario.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
set(max_time 7)

function(run_cli name)
  execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --max-time ${max_time} --quiet
                          --no-figures --out "${OUT}/${name}" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fire_livwo run (${name}) failed (${rc}): ${err}")
  endif()
endfunction()

function(summary_value name key var)
  file(READ "${OUT}/${name}/summary.json" json)
  string(JSON value GET "${json}" ${key})
  set(${var} "${value}" PARENT_SCOPE)
endfunction()

# 1. Without --config and with the shipped file: the same run.
run_cli(plain --mode lio)
run_cli(shipped --mode lio --config "${SHIPPED}")
file(READ "${OUT}/plain/trajectory.tum" plain_traj)
file(READ "${OUT}/shipped/trajectory.tum" shipped_traj)
if(NOT plain_traj STREQUAL shipped_traj)
  message(FATAL_ERROR "the shipped config/odometry.yaml changed the trajectory")
endif()
file(READ "${OUT}/plain/odometry.yaml" plain_cfg)
file(READ "${OUT}/shipped/odometry.yaml" shipped_cfg)
if(NOT plain_cfg STREQUAL shipped_cfg)
  message(FATAL_ERROR "the shipped config/odometry.yaml changed the effective configuration")
endif()

# 2. A file that changes a key and the mode.
file(WRITE "${OUT}/odometry.yaml"
     "odometry:\n  lidar:\n    max_update_points: 300\n  policy:\n    mode: livw\n")
run_cli(changed --config "${OUT}/odometry.yaml")
summary_value(plain matched_median plain_matched)
summary_value(changed matched_median changed_matched)
summary_value(changed mode changed_mode)
summary_value(changed failed changed_failed)
if(NOT changed_mode STREQUAL "livw")
  message(FATAL_ERROR "policy.mode: livw in the file, but the run's mode is ${changed_mode}")
endif()
if(NOT changed_failed STREQUAL "OFF" OR changed_matched GREATER 300
   OR NOT plain_matched GREATER 600)
  message(FATAL_ERROR "lidar.max_update_points: 300 did not cap the matches: matched_median "
                      "${changed_matched} with it (failed ${changed_failed}), ${plain_matched} "
                      "without")
endif()
file(READ "${OUT}/changed/odometry.yaml" changed_cfg)
if(NOT changed_cfg MATCHES "\n    max_update_points: 300\n" OR NOT changed_cfg MATCHES "\n    mode: livw\n")
  message(FATAL_ERROR "DIR/odometry.yaml does not hold the file's keys:\n${changed_cfg}")
endif()

# 2b. The camera keys: too few patches in every image, no visual update.
if(DEFINED CAMERA_SCENARIO)
  file(WRITE "${OUT}/camera.yaml" "odometry:\n  camera: {min_patches: 100000, max_patches: 100000}\n")
  execute_process(COMMAND "${CLI}" run --scenario "${CAMERA_SCENARIO}" --mode base --max-time 5
                          --quiet --no-figures --config "${OUT}/camera.yaml" --out "${OUT}/camera"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "camera +[0-9]+ images: 0 updates")
    message(FATAL_ERROR "camera.min_patches did not reach the camera channel (${rc}): ${out}${err}")
  endif()
endif()

# 2c. The section inside a bag preset, on the clip's bag.
if(DEFINED PRESET)
  execute_process(COMMAND "${CLI}" sim --scenario "${SCENARIO}" --out "${OUT}/sim"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fire_livwo sim failed (${rc}): ${err}")
  endif()
  file(READ "${PRESET}" preset_text)
  file(WRITE "${OUT}/preset_odometry.yaml"
       "${preset_text}\nodometry:\n  lidar:\n    max_update_points: 300\n")
  execute_process(COMMAND "${CLI}" run --bag "${OUT}/sim/sim.bag" --config "${OUT}/preset_odometry.yaml"
                          --calib "${OUT}/sim/calibration.yaml" --max-time ${max_time} --quiet
                          --no-figures --out "${OUT}/preset_run"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fire_livwo run --bag --config PRESET failed (${rc}): ${err}")
  endif()
  summary_value(preset_run matched_median preset_matched)
  if(preset_matched GREATER 300)
    message(FATAL_ERROR "the preset's odometry section did not apply: matched_median ${preset_matched}")
  endif()
endif()

# 3. An explicit flag wins over the file; --mode wins over policy.mode.
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --config "${OUT}/odometry.yaml"
                        --max-points 45 --mode lio --print-config
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "--print-config failed (${rc}): ${err}")
endif()
if(NOT out MATCHES "\n    max_update_points: 45\n" OR NOT out MATCHES "\n    mode: lio\n")
  message(FATAL_ERROR "--max-points / --mode did not override the file:\n${out}")
endif()

# 4. Errors: an unknown key, a bad value, a bag preset with --scenario.
file(WRITE "${OUT}/bad_key.yaml" "odometry:\n  lidar:\n    downsample_m: 0.3\n")
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --config "${OUT}/bad_key.yaml"
                        --out "${OUT}/bad_key" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "bad_key\\.yaml: key 'odometry\\.lidar\\.downsample_m' = '0\\.3': unknown key")
  message(FATAL_ERROR "an unknown key was not named (${rc}): ${err}")
endif()
file(WRITE "${OUT}/bad_value.yaml" "odometry:\n  map:\n    voxel_size_m: -0.5\n")
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --config "${OUT}/bad_value.yaml"
                        --out "${OUT}/bad_value" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "key 'odometry\\.map\\.voxel_size_m' = '-0\\.5': must be > 0")
  message(FATAL_ERROR "a bad value was not named (${rc}): ${err}")
endif()
file(WRITE "${OUT}/preset.yaml" "sensors:\n  imu: {topic: /imu}\n")
execute_process(COMMAND "${CLI}" run --scenario "${SCENARIO}" --config "${OUT}/preset.yaml"
                        --out "${OUT}/preset" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "is a bag preset")
  message(FATAL_ERROR "a bag preset with --scenario was not refused (${rc}): ${err}")
endif()
