# Registration of the real scan pair: ours vs PCL GICP and NDT in the same binary.
if(TARGET fire_livwo::registration AND TARGET fire_livwo::map_io AND FIRE_LIVWO_HAVE_PCL)
  fire_livwo_add_benchmark(bench_registration SOURCES bench_registration.cpp
                           LIBS fire_livwo::registration fire_livwo::map_io)
  # The real scan pair's folder (only this benchmark's command line holds an absolute path).
  target_compile_definitions(bench_registration
                             PRIVATE FIRE_LIVWO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  target_include_directories(bench_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_registration PRIVATE pcl_common pcl_io pcl_kdtree pcl_search
                                                   pcl_filters pcl_registration)
  # GCC 12 reports a false -Warray-bounds inside Eigen's SSE loads, instantiated by PCL's GICP
  # (Eigen::umeyama on float matrices); it is not in our code.
  target_compile_options(bench_registration PRIVATE -Wno-array-bounds)
endif()
