# Compiled and heavier modules, one folder each; a folder's CMakeLists.txt calls
# fire_livwo_add_module(). Listed in data-flow order (later ones may link earlier ones).
foreach(module IN ITEMS sensors radar map vision detect registration sim io eval fusion app)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt"
     AND NOT module IN_LIST FIRE_LIVWO_DISABLE_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
