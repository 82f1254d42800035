include(GoogleTest)

# Real recordings shared by the project (never copied into the repository).
set(FIRE_LIVWO_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding shared/data/real (the project's real sensor recordings)")

# The two paths the tests read files from (support/test_paths.hpp), compiled into this one
# library only, so that no test's command line holds an absolute path (ccache reuses the objects
# across clones: scripts/build.sh sets CCACHE_BASEDIR).
add_library(fire_livwo_test_paths STATIC support/test_paths.cpp)
target_include_directories(fire_livwo_test_paths PUBLIC "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(fire_livwo_test_paths PRIVATE
  FIRE_LIVWO_TEST_SHARED_DIR="${FIRE_LIVWO_SHARED_DIR}"
  FIRE_LIVWO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fire_livwo_target_defaults(fire_livwo_test_paths)

# fire_livwo_add_test(<name> SOURCES ... [LIBS ...]): one gtest executable, tests discovered by ctest.
function(fire_livwo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} fire_livwo_test_paths GTest::gtest
                                        GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  fire_livwo_target_defaults(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

foreach(module IN ITEMS core factors sensors radar map vision detect registration sim io eval fusion app fuzz ros)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt"
     AND NOT module IN_LIST FIRE_LIVWO_DISABLE_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()

add_subdirectory(install_consumer)
