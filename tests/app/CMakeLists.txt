# The run report's figure writer on synthetic runs (src/app/run_figures.cpp, OpenCV only).
if(FIRE_LIVWO_HAVE_OPENCV)
  fire_livwo_add_test(test_run_figures
    SOURCES test_run_figures.cpp "${PROJECT_SOURCE_DIR}/src/app/run_figures.cpp"
    LIBS fire_livwo::core ${OpenCV_LIBS})
  target_include_directories(test_run_figures PRIVATE "${PROJECT_SOURCE_DIR}/src/app")
endif()

# The switch scores against the simulator's truth (src/app/switch_score.cpp: header-only deps).
fire_livwo_add_test(test_switch_score
  SOURCES test_switch_score.cpp "${PROJECT_SOURCE_DIR}/src/app/switch_score.cpp"
  LIBS fire_livwo::eval fire_livwo::sensors)
target_include_directories(test_switch_score PRIVATE "${PROJECT_SOURCE_DIR}/src/app")

# The fan-out queue of `run --modes` (src/app/measurement_fanout.hpp, header-only).
find_package(Threads REQUIRED)
fire_livwo_add_test(test_measurement_fanout SOURCES test_measurement_fanout.cpp
                    LIBS fire_livwo::sensors Threads::Threads)
target_include_directories(test_measurement_fanout PRIVATE "${PROJECT_SOURCE_DIR}/src/app")

# The fire_livwo program end to end: each test runs one subcommand on small fixtures.
if(NOT TARGET fire_livwo_cli)
  return()
endif()
set(data "${CMAKE_CURRENT_SOURCE_DIR}/data")

# run: the report's figures on the wheel corridor clip (--modes lio,full, a failed run,
# --no-figures) and summary.json's switches.
if(FIRE_LIVWO_HAVE_OPENCV AND TARGET fire_livwo::sim)
  add_test(NAME cli_run_writes_the_figures
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/tests/fusion/data/wheel_corridor.yaml
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_figures
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_figures.cmake)
endif()

# run --config FILE.yaml: the odometry's configuration file on 7 s of the LIO clip (the shipped
# defaults change nothing, a key and policy.mode change the run, the camera keys reach `base`,
# flags override the file, bad keys and values are named).
if(TARGET fire_livwo::sim)
  set(camera_scenario "")  # and the bag preset
  if(TARGET fire_livwo::vision AND TARGET fire_livwo::detect_visual)
    set(camera_scenario -DCAMERA_SCENARIO=${PROJECT_SOURCE_DIR}/tests/fusion/data/liv_tunnel.yaml)
  endif()
  if(FIRE_LIVWO_HAVE_ROSBAG_STORAGE)
    list(APPEND camera_scenario -DPRESET=${PROJECT_SOURCE_DIR}/config/presets/simulator.yaml)
  endif()
  add_test(NAME cli_run_odometry_config
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/tests/fusion/data/lio_tunnel.yaml
                   -DSHIPPED=${PROJECT_SOURCE_DIR}/config/odometry.yaml
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_config ${camera_scenario}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_config.cmake)
endif()

# eval: the estimate drifts 1 mm/s along x, so at the control points (t = 2, 7, ..., 97 s) the
# error is 1 mm·t: AvgErr = 0.0495 m, final error 0.100 m over 50.5 m.
add_test(NAME cli_eval_scores_a_trajectory
         COMMAND fire_livwo_cli eval --traj "${data}/eval_estimate.tum" --gt "${data}/eval_gt")
set_tests_properties(cli_eval_scores_a_trajectory PROPERTIES
  PASS_REGULAR_EXPRESSION "AvgErr +0\\.050 m over 20/20 control points.*drift +0\\.198 %")
add_test(NAME cli_eval_names_a_missing_folder
         COMMAND fire_livwo_cli eval --traj "${data}/eval_estimate.tum" --gt "${data}/no_such_dir")
set_tests_properties(cli_eval_names_a_missing_folder PROPERTIES
  PASS_REGULAR_EXPRESSION "fire_livwo eval: error: --gt .*no_such_dir is not a folder")
add_test(NAME cli_eval_names_the_bad_line
         COMMAND fire_livwo_cli eval --traj "${data}/eval_gt/control_points.csv" --gt "${data}/eval_gt")
set_tests_properties(cli_eval_names_the_bad_line PROPERTIES
  PASS_REGULAR_EXPRESSION "control_points.csv:1: 'id,t,s,x,y,z'")

# register: the real LiDAR scan pair (shared/data/real/lidar_scan_pair); the published relative
# pose has t = (0.4857, 0.1064, -0.0132) m, so the first row must end near 0.486 and the second
# near 0.106 (the accuracy itself is tested in tests/registration).
set(pair "${FIRE_LIVWO_SHARED_DIR}/data/real/lidar_scan_pair")
if(EXISTS "${pair}/251371071.pcd")
  add_test(NAME cli_register_aligns_the_real_pair
           COMMAND fire_livwo_cli register "${pair}/251371071.pcd" "${pair}/251370668.pcd")
  set_tests_properties(cli_register_aligns_the_real_pair PROPERTIES
    PASS_REGULAR_EXPRESSION
    "0\\.4(8[5-9]|9[0-4])[0-9]*\n[^\n]*0\\.1(0[2-9]|1[0-1])[0-9]*\n.*status +converged")
endif()
add_test(NAME cli_register_names_an_unreadable_file
         COMMAND fire_livwo_cli register "${data}/no_such.pcd" "${data}/no_such_either.pcd")
set_tests_properties(cli_register_names_an_unreadable_file PROPERTIES
  PASS_REGULAR_EXPRESSION "fire_livwo register: error: .*no_such\\.pcd")

# ego-velocity: the real TI radar bag (shared/data/real/ti_mmwave_radar_imu) with the shipped
# config: 412 scans, 201 moving ones with mean v_x = +0.52 m/s, 211 at zero velocity.
set(ti "${FIRE_LIVWO_SHARED_DIR}/data/real/ti_mmwave_radar_imu/demo_ti_mmwave_rospkg_format.bag")
if(EXISTS "${ti}" AND FIRE_LIVWO_HAVE_ROSBAG_STORAGE)
  add_test(NAME cli_ego_velocity_on_the_real_ti_bag
           COMMAND fire_livwo_cli ego-velocity --bag "${ti}"
                   --config "${PROJECT_SOURCE_DIR}/config/radar/ti_mmwave_rospkg.yaml"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/ti_ego_velocity.csv")
  set_tests_properties(cli_ego_velocity_on_the_real_ti_bag PROPERTIES
    PASS_REGULAR_EXPRESSION
    "scans +412 \\(usable 412: moving 201, zero velocity 211.*mean v_x +\\+0\\.5[0-9][0-9] m/s")
  # run --mode rio: the radar–inertial odometry through the whole bag (408 radar frames).
  add_test(NAME cli_run_rio_on_the_real_ti_bag
           COMMAND fire_livwo_cli run --mode rio --bag "${ti}" --quiet
                   --radar-config "${PROJECT_SOURCE_DIR}/config/radar/ti_mmwave_rospkg.yaml"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/ti_rio")
  set_tests_properties(cli_run_rio_on_the_real_ti_bag PROPERTIES
    PASS_REGULAR_EXPRESSION
    "mode +rio +\\(completed\\).*0 lost.*radar +408 scans \\(201 moving, 207 zero velocity")
  # The same two through the bag preset (config/presets/ti_mmwave_rospkg.yaml), the form every
  # dataset preset takes: nothing TI-specific beyond the file.
  set(ti_preset "${PROJECT_SOURCE_DIR}/config/presets/ti_mmwave_rospkg.yaml")
  add_test(NAME cli_ego_velocity_on_the_real_ti_bag_with_its_preset
           COMMAND fire_livwo_cli ego-velocity --bag "${ti}" --config "${ti_preset}"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/ti_ego_velocity_preset.csv")
  set_tests_properties(cli_ego_velocity_on_the_real_ti_bag_with_its_preset PROPERTIES
    PASS_REGULAR_EXPRESSION
    "scans +412 \\(usable 412: moving 201, zero velocity 211.*mean v_x +\\+0\\.5[0-9][0-9] m/s")
  add_test(NAME cli_run_rio_on_the_real_ti_bag_with_its_preset
           COMMAND fire_livwo_cli run --mode rio --bag "${ti}" --config "${ti_preset}" --no-figures
                   --out "${CMAKE_CURRENT_BINARY_DIR}/ti_rio_preset")
  set_tests_properties(cli_run_rio_on_the_real_ti_bag_with_its_preset PROPERTIES
    PASS_REGULAR_EXPRESSION
    "preset [^\n]*ti_mmwave_rospkg\\.yaml.*mode +rio +\\(completed\\).*0 lost.*radar +408 scans \\(201 moving, 207 zero velocity")
  add_test(NAME cli_ego_velocity_names_the_missing_doppler_field
           COMMAND fire_livwo_cli ego-velocity --bag "${ti}" --config "${data}/radar_wrong_field.yaml"
                   --out "${CMAKE_CURRENT_BINARY_DIR}/ti_wrong_field.csv")
  set_tests_properties(cli_ego_velocity_names_the_missing_doppler_field PROPERTIES
    PASS_REGULAR_EXPRESSION
    "fire_livwo ego-velocity: error: .*no Doppler field 'doppler' \\(the cloud has: x y z intensity velocity\\)")
endif()
add_test(NAME cli_ego_velocity_names_an_unknown_config_key
         COMMAND fire_livwo_cli ego-velocity --bag "${data}/no_such.bag"
                 --config "${data}/radar_unknown_key.yaml" --out "${CMAKE_CURRENT_BINARY_DIR}/x.csv")
set_tests_properties(cli_ego_velocity_names_an_unknown_config_key PROPERTIES
  PASS_REGULAR_EXPRESSION
  "fire_livwo ego-velocity: error: .*radar_unknown_key.yaml: key 'filter.max_range' = '50': unknown key")
