fire_livwo_add_test(test_detect SOURCES test_geometric_degeneracy.cpp test_degeneracy_scenes.cpp
                    LIBS fire_livwo::detect fire_livwo::map)

if(TARGET fire_livwo::detect_visual)
  fire_livwo_add_test(test_detect_visual SOURCES test_visual_degeneracy.cpp
                      LIBS fire_livwo::detect_visual)
endif()

if(TARGET fire_livwo::detect_visual AND TARGET fire_livwo::sim)
  fire_livwo_add_test(test_detect_visual_mine SOURCES test_visual_degeneracy_mine.cpp
                      LIBS fire_livwo::detect_visual fire_livwo::sim)
endif()
