fire_livwo_add_test(test_registration
  SOURCES test_registration_synthetic.cpp test_pose_text.cpp
  LIBS fire_livwo::registration fire_livwo::detect)

if(TARGET fire_livwo::map_io)
  fire_livwo_add_test(test_registration_real SOURCES test_registration_real.cpp
                      LIBS fire_livwo::registration fire_livwo::map_io)
endif()
