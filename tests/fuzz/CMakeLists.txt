# Fuzzing of the decoders that read bytes from strangers (docs/fuzzing.md).
#  - fire_livwo_fuzz_targets: the bodies of the targets (fuzz_targets.hpp), plain C++.
#  - with FIRE_LIVWO_FUZZ=ON (clang only): one libFuzzer program per target, fuzz_<target>, and
#    fuzz_make_seeds, which writes the seed corpora (scripts/fuzz.sh runs them all).
#  - with the tests: test_fuzz_regressions replays tests/fuzz/regressions/<target>/* (inputs
#    that once crashed a target) through the same bodies, in the regular test suite.
if(NOT TARGET fire_livwo::io OR NOT TARGET fire_livwo::radar OR NOT FIRE_LIVWO_ROSBAG_LIBRARIES)
  if(FIRE_LIVWO_FUZZ)
    message(FATAL_ERROR "fire_livwo: FIRE_LIVWO_FUZZ=ON needs the io module with ROS bags")
  endif()
  return()
endif()

add_library(fire_livwo_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(fire_livwo_fuzz_targets PUBLIC fire_livwo::io fire_livwo::radar
                      PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
# The targets reach the io module's private codec (src/io/bag_codec.hpp) and the ROS messages.
target_include_directories(fire_livwo_fuzz_targets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}"
                           PRIVATE "${PROJECT_SOURCE_DIR}/src/io")
target_include_directories(fire_livwo_fuzz_targets SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                           "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}")
fire_livwo_target_defaults(fire_livwo_fuzz_targets)

if(FIRE_LIVWO_FUZZ)
  foreach(target IN ITEMS pointcloud2 message bag config sensor_messages)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE fire_livwo_fuzz_targets)
    fire_livwo_target_defaults(fuzz_${target})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  add_executable(fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(fuzz_make_seeds PRIVATE fire_livwo::io ${FIRE_LIVWO_ROSBAG_LIBRARIES})
  if(FIRE_LIVWO_IO_OPENCV)  # JPEG and PNG seeds of the compressed-image decoder
    target_link_libraries(fuzz_make_seeds PRIVATE opencv_core opencv_imgcodecs)
    target_compile_definitions(fuzz_make_seeds PRIVATE FIRE_LIVWO_SEEDS_OPENCV=1)
  endif()
  target_include_directories(fuzz_make_seeds PRIVATE "${PROJECT_SOURCE_DIR}/src/io")
  target_include_directories(fuzz_make_seeds SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}")
  fire_livwo_target_defaults(fuzz_make_seeds)
endif()

if(COMMAND fire_livwo_add_test)
  fire_livwo_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp
                      LIBS fire_livwo_fuzz_targets)
  target_compile_definitions(test_fuzz_regressions PRIVATE
    FIRE_LIVWO_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/regressions")
endif()
