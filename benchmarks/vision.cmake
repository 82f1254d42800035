# vision: the photometric factor (analytic vs its Ceres Jet version, the baseline) and the
# linearisation of a frame's patches (≈ 400 points × 3 levels), pyramid and warps.
if(TARGET fire_livwo::vision AND TARGET Ceres::ceres)
  fire_livwo_add_benchmark(bench_vision SOURCES bench_vision.cpp
                           LIBS fire_livwo::vision Ceres::ceres)
endif()
