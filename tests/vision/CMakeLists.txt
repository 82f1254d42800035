if(NOT TARGET fire_livwo::vision)
  return()
endif()
# cv::projectPoints (calib3d) is the projection's reference; only the test links it.
find_package(OpenCV QUIET COMPONENTS core imgproc calib3d)
if(TARGET opencv_calib3d)
  fire_livwo_add_test(test_vision_camera
    SOURCES test_pinhole_camera.cpp test_image_pyramid.cpp
    LIBS fire_livwo::vision fire_livwo::testing)
  target_link_libraries(test_vision_camera PRIVATE opencv_core opencv_imgproc opencv_calib3d)
  target_include_directories(test_vision_camera SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
else()
  message(STATUS "fire_livwo: test_vision_camera skipped (needs OpenCV calib3d)")
endif()
fire_livwo_add_test(test_photometric_factor SOURCES test_photometric_factor.cpp
                    LIBS fire_livwo::vision fire_livwo::testing)
fire_livwo_add_test(test_colour_map SOURCES test_colour_map.cpp LIBS fire_livwo::vision)
