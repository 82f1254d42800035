# sim: the mine world (embree ray casting), ground-truth trajectory, the five sensor models and
# the scenarios (yaml-cpp). Heavy headers (embree, yaml-cpp, OpenCV) stay in the .cpp files.
if(NOT FIRE_LIVWO_HAVE_YAML_CPP OR NOT FIRE_LIVWO_HAVE_EMBREE OR NOT FIRE_LIVWO_HAVE_OPENCV)
  message(STATUS "fire_livwo: module sim skipped (needs yaml-cpp, embree 3 and OpenCV)")
  return()
endif()

# Embed config/scenarios/<name>.yaml as raw strings (re-run when a file changes).
set(FIRE_LIVWO_SCENARIO_ENTRIES "")
foreach(name IN ITEMS mine corridor smoke room)
  set(file "${PROJECT_SOURCE_DIR}/config/scenarios/${name}.yaml")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${file}")
  file(READ "${file}" yaml)
  string(APPEND FIRE_LIVWO_SCENARIO_ENTRIES
         "      {\"${name}\", R\"fire_livwo_yaml(${yaml})fire_livwo_yaml\"},\n")
endforeach()
configure_file(builtin_scenarios.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp" @ONLY)

fire_livwo_add_module(sim
  SOURCES
    scenario.cpp
    centre_line.cpp
    trajectory.cpp
    smoke_field.cpp
    world.cpp
    imu_model.cpp
    wheel_model.cpp
    lidar_link_budget.cpp
    lidar_model.cpp
    radar_model.cpp
    camera_model.cpp
    simulator.cpp
    overview.cpp
    "${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cpp"
  DEPENDS fire_livwo::sensors fire_livwo::detect
  PACKAGES "yaml-cpp" "embree 3" "OpenCV COMPONENTS core imgproc imgcodecs")
target_link_libraries(fire_livwo_sim PRIVATE yaml-cpp embree opencv_core opencv_imgproc
                                             opencv_imgcodecs)
target_include_directories(fire_livwo_sim PRIVATE ${OpenCV_INCLUDE_DIRS})
# The camera renders its tiles over TBB when it is there (serially otherwise; same output).
if(FIRE_LIVWO_HAVE_TBB)
  target_link_libraries(fire_livwo_sim PRIVATE TBB::tbb)
  target_compile_definitions(fire_livwo_sim PRIVATE FIRE_LIVWO_SIM_HAVE_TBB)
  set_property(GLOBAL APPEND PROPERTY FIRE_LIVWO_PACKAGES "TBB")
endif()

install(DIRECTORY "${PROJECT_SOURCE_DIR}/config/scenarios"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/fire_livwo")
