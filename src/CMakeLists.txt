# Compiled and heavier modules, one folder each; a folder's CMakeLists.txt calls
# fire_livwo_add_module(). Listed in data-flow order (later ones may link earlier ones); `ros` is
# the ROS node (a program, optional: FIRE_LIVWO_BUILD_ROS).
foreach(module IN ITEMS sensors radar map vision detect registration sim io eval fusion app ros)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt"
     AND NOT module IN_LIST FIRE_LIVWO_DISABLE_MODULES)
    add_subdirectory(${module})
  endif()
endforeach()
