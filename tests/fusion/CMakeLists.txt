if(NOT TARGET fire_livwo::fusion)
  return()
endif()
if(TARGET fire_livwo::sim)
  fire_livwo_add_test(test_lio_clip SOURCES test_lio_clip.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
endif()
