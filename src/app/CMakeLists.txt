# app: the `fire_livwo` command-line program. Each subcommand lives in its own cmd_<name>.cpp and
# registers itself (command_registry.hpp), so adding a subcommand touches no other file.
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  message(STATUS "fire_livwo: program fire_livwo skipped (CLI11 not found)")
  return()
endif()
file(GLOB FIRE_LIVWO_APP_COMMANDS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp")
find_package(Threads REQUIRED)
# The per-mode pipeline of `fire_livwo run` (source, mode run, recorder, figures), a static
# library of its own so that the ROS node (src/ros) runs the same compiled pipeline. Internal:
# not installed.
add_library(fire_livwo_run STATIC run_source.cpp run_report.cpp run_options.cpp mode_run.cpp
            frame_output.cpp switch_score.cpp)
# The run report's PNG figures (run_figures.hpp) need OpenCV's core, imgproc and imgcodecs.
if(FIRE_LIVWO_HAVE_OPENCV)
  target_sources(fire_livwo_run PRIVATE run_figures.cpp)
  target_link_libraries(fire_livwo_run PUBLIC ${OpenCV_LIBS})
  target_compile_definitions(fire_livwo_run PUBLIC FIRE_LIVWO_HAVE_FIGURES)
endif()
target_include_directories(fire_livwo_run PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(fire_livwo_run PUBLIC fire_livwo::core fire_livwo::factors Threads::Threads)
# Link every module that was built; a command's source includes only what it needs.
get_property(modules GLOBAL PROPERTY FIRE_LIVWO_MODULES)
foreach(m IN LISTS modules)
  if(NOT m STREQUAL "testing")
    target_link_libraries(fire_livwo_run PUBLIC fire_livwo::${m})
  endif()
endforeach()
fire_livwo_target_defaults(fire_livwo_run)

add_executable(fire_livwo_cli main.cpp command_registry.cpp mode_table.cpp
               ${FIRE_LIVWO_APP_COMMANDS})
set_target_properties(fire_livwo_cli PROPERTIES OUTPUT_NAME fire_livwo
                      RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_link_libraries(fire_livwo_cli PRIVATE CLI11::CLI11 fire_livwo_run)
fire_livwo_target_defaults(fire_livwo_cli)
install(TARGETS fire_livwo_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
