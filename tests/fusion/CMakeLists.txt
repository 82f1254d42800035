if(NOT TARGET fire_livwo::fusion)
  return()
endif()
if(TARGET fire_livwo::sim)
  fire_livwo_add_test(test_lio_clip SOURCES test_lio_clip.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  fire_livwo_add_test(test_lio_bad_input SOURCES test_lio_bad_input.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  fire_livwo_add_test(test_odometry_health SOURCES test_odometry_health.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  fire_livwo_add_test(test_liw_clip SOURCES test_liw_clip.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  fire_livwo_add_test(test_radar_truth SOURCES test_radar_truth.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
endif()
fire_livwo_add_test(test_lio_synthetic SOURCES test_lio_synthetic.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_lidar_echo_filter SOURCES test_lidar_echo_filter.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_frame_assembler SOURCES test_frame_assembler.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_degeneracy_projection SOURCES test_degeneracy_projection.cpp
                    LIBS fire_livwo::fusion)
fire_livwo_add_test(test_mode_policy SOURCES test_mode_policy.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_wheel_channel SOURCES test_wheel_channel.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_doppler_channel SOURCES test_doppler_channel.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_tracking_monitor SOURCES test_tracking_monitor.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_odometry_stages SOURCES test_odometry_stages.cpp LIBS fire_livwo::fusion)
# The camera channel and the LIV odometry need the vision module (OpenCV).
if(TARGET fire_livwo::vision AND TARGET fire_livwo::detect_visual)
  fire_livwo_add_test(test_camera_channel SOURCES test_camera_channel.cpp LIBS fire_livwo::fusion)
  if(TARGET fire_livwo::sim)
    fire_livwo_add_test(test_liv_clip SOURCES test_liv_clip.cpp
                        LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
    fire_livwo_add_test(test_camera_truth SOURCES test_camera_truth.cpp
                        LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  endif()
endif()
fire_livwo_add_test(test_plane_fit_error SOURCES test_plane_fit_error.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_map_error_model SOURCES test_map_error_model.cpp LIBS fire_livwo::fusion)

# The `fire_livwo run` command end to end on the clip (one mode, and several fanned out from one
# stream), and a mode that does not exist.
if(TARGET fire_livwo_cli AND TARGET fire_livwo::sim)
  add_test(NAME fire_livwo_run_lio_clip
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                   -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/lio_tunnel.yaml
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_lio_clip
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_summary.cmake)
  add_test(NAME fire_livwo_run_livw_clip
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli> -DMODE=livw
                   -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/wheel_corridor.yaml
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_livw_clip
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_summary.cmake)
  add_test(NAME fire_livwo_run_modes_clip
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                   -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/lio_tunnel.yaml
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_modes_clip
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_modes.cmake)
  add_test(NAME fire_livwo_run_modes_unknown
           COMMAND fire_livwo_cli run --scenario ${CMAKE_CURRENT_SOURCE_DIR}/data/lio_tunnel.yaml
                   --modes lio,nosuch --out ${CMAKE_CURRENT_BINARY_DIR}/run_modes_unknown --quiet)
  if(TARGET fire_livwo::vision AND TARGET fire_livwo::detect_visual)
    set(available_modes "full, base, lio, livw, livr, livrw, rio, all")
    add_test(NAME fire_livwo_run_base_bag
             COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                     -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/liv_tunnel.yaml
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_base_bag
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_base.cmake)
    # The bag path against the in-process run: `all` (the five sensors) on the LIV clip, 12 s,
    # simulated into a bag and replayed, the trajectory within 1e-9 m of the in-process run's.
    find_program(FIRE_LIVWO_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
    find_program(FIRE_LIVWO_PYTHON3 NAMES python3)
    if(FIRE_LIVWO_PYTHON3)
      add_test(NAME fire_livwo_run_bag_replay_matches_in_process
               COMMAND ${FIRE_LIVWO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_bag_replay.py
                       --cli $<TARGET_FILE:fire_livwo_cli>
                       --scenario ${CMAKE_CURRENT_SOURCE_DIR}/data/liv_tunnel.yaml
                       --mode all --max-time 12 --out ${CMAKE_CURRENT_BINARY_DIR}/run_bag_replay)
    endif()
    add_test(NAME fire_livwo_run_full_clip
             COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                     -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/liv_tunnel.yaml
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_full_clip
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_full.cmake)
    # The visual switch against the truth: D_V within ±3 m of the smoke's true boundaries.
    add_test(NAME fire_livwo_run_switch_clip
             COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:fire_livwo_cli>
                     -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/data/smoke_switch.yaml
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_switch_clip
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_run_switch.cmake)
  else()
    set(available_modes "full, lio, livw, livr, rio")
  endif()
  set_tests_properties(fire_livwo_run_modes_unknown PROPERTIES
    PASS_REGULAR_EXPRESSION "--modes: unknown mode 'nosuch' \\(available: ${available_modes}\\)")
  add_test(NAME fire_livwo_run_unknown_mode
           COMMAND fire_livwo_cli run --scenario ${CMAKE_CURRENT_SOURCE_DIR}/data/lio_tunnel.yaml
                   --mode nosuch --out ${CMAKE_CURRENT_BINARY_DIR}/run_unknown_mode --quiet)
  set_tests_properties(fire_livwo_run_unknown_mode PROPERTIES
    PASS_REGULAR_EXPRESSION "--mode = 'nosuch': must be one of")
endif()
