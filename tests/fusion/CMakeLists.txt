if(NOT TARGET fire_livwo::fusion)
  return()
endif()
if(TARGET fire_livwo::sim)
  fire_livwo_add_test(test_lio_clip SOURCES test_lio_clip.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
  fire_livwo_add_test(test_lio_bad_input SOURCES test_lio_bad_input.cpp
                      LIBS fire_livwo::fusion fire_livwo::sim fire_livwo::eval)
endif()
fire_livwo_add_test(test_lio_synthetic SOURCES test_lio_synthetic.cpp LIBS fire_livwo::fusion)
fire_livwo_add_test(test_frame_assembler SOURCES test_frame_assembler.cpp LIBS fire_livwo::fusion)
