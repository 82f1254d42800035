# Visual degeneracy detector (dark channel prior) per 640×512 frame; baselines in the same binary:
# OpenCV's 15×15 erosion alone and a naive per-pixel dark channel.
if(TARGET fire_livwo::detect_visual)
  fire_livwo_add_benchmark(bench_visual_degeneracy SOURCES bench_visual_degeneracy.cpp
                           LIBS fire_livwo::detect_visual)
  target_link_libraries(bench_visual_degeneracy PRIVATE opencv_imgproc)
endif()
