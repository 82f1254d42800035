# vision: camera model with Jacobians, image pyramid, the photometric patch factor (eq. (11)) and
# the OpenCV calibration reader. OpenCV stays in the .cpp files (linked PRIVATE): the public
# headers are Eigen-only, as map_io keeps PCL out of its header.
if(NOT FIRE_LIVWO_HAVE_OPENCV)
  message(STATUS "fire_livwo: module vision skipped (needs OpenCV)")
  return()
endif()

fire_livwo_add_module(vision
  SOURCES
    colour_map.cpp
    image_pyramid.cpp
    opencv_calibration.cpp
  DEPENDS fire_livwo::core fire_livwo::sensors fire_livwo::factors
  PACKAGES "OpenCV COMPONENTS core imgproc")
target_link_libraries(fire_livwo_vision PRIVATE opencv_core opencv_imgproc)
target_include_directories(fire_livwo_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
