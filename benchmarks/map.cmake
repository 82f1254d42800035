# VoxelMap benchmarks; the baseline (PCL KdTreeFLANN 5-NN + plane fit) lives in the same binary.
if(TARGET fire_livwo::map AND FIRE_LIVWO_HAVE_PCL)
  fire_livwo_add_benchmark(bench_voxel_map SOURCES bench_voxel_map.cpp LIBS fire_livwo::map)
  target_include_directories(bench_voxel_map SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(bench_voxel_map PRIVATE pcl_common pcl_kdtree)
endif()
