fire_livwo_add_test(test_map
  SOURCES test_voxel_key.cpp test_point_noise.cpp test_plane_covariance.cpp
          test_octree.cpp test_query_brute_force.cpp test_gate_and_input.cpp
          test_sliding_window.cpp test_config.cpp
          test_planarity_rates.cpp test_plane_pose_covariance.cpp test_point_plane_association.cpp
  LIBS fire_livwo::map)

if(TARGET fire_livwo::map_io)
  fire_livwo_add_test(test_map_io SOURCES test_pcd_io.cpp LIBS fire_livwo::map_io)
endif()
