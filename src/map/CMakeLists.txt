# map: the VoxelMap (header-only, Eigen + core; the point-to-plane variance formula is the one of
# the header-only factors module).
fire_livwo_add_module(map HEADER_ONLY DEPENDS fire_livwo::core fire_livwo::factors)

# map_io: PCD export/import of the map through PCL (compiled; its header does not include PCL).
if(FIRE_LIVWO_HAVE_PCL)
  fire_livwo_add_module(map_io SOURCES pcd_io.cpp DEPENDS fire_livwo::map
                        PACKAGES "PCL 1.10 COMPONENTS common io")
  target_include_directories(fire_livwo_map_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(fire_livwo_map_io PRIVATE pcl_common pcl_io)
else()
  message(STATUS "fire_livwo: map_io skipped (PCL not found)")
endif()
