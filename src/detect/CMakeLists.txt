# detect: degeneracy detectors (header-only; the geometric one needs Eigen and the core only).
fire_livwo_add_module(detect HEADER_ONLY DEPENDS fire_livwo::core fire_livwo::factors)

# detect_visual: the visual degeneracy detector (dark channel prior, OpenCV; compiled). Its
# public header takes a fire_livwo::Image and does not include OpenCV; visual_degeneracy_cv.hpp
# adds the cv::Mat overload, hence opencv_core in the public interface.
if(FIRE_LIVWO_HAVE_OPENCV)
  fire_livwo_add_module(detect_visual SOURCES visual_degeneracy.cpp
                        DEPENDS fire_livwo::detect fire_livwo::sensors
                        PACKAGES "OpenCV COMPONENTS core imgproc")
  target_include_directories(fire_livwo_detect_visual SYSTEM PUBLIC
                             $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>
                             $<INSTALL_INTERFACE:${OpenCV_INCLUDE_DIRS}>)
  target_link_libraries(fire_livwo_detect_visual PUBLIC opencv_core PRIVATE opencv_imgproc)
else()
  message(STATUS "fire_livwo: detect_visual skipped (OpenCV not found)")
endif()
