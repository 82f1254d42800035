if(NOT TARGET fire_livwo::io)
  return()
endif()
fire_livwo_add_test(test_io_file_formats SOURCES test_file_formats.cpp LIBS fire_livwo::io)
