include(GoogleTest)

# Real recordings shared by the project (never copied into the repository).
set(FIRE_LIVWO_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding shared/data/real (the project's real sensor recordings)")

# fire_livwo_add_test(<name> SOURCES ... [LIBS ...]): one gtest executable, tests discovered by ctest.
function(fire_livwo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
  target_compile_definitions(${name} PRIVATE
    FIRE_LIVWO_SHARED_DIR="${FIRE_LIVWO_SHARED_DIR}"
    FIRE_LIVWO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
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
