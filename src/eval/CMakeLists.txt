# eval: AvgErr at control points, ATE with SE(3) alignment, drift (header-only, Eigen + core).
fire_livwo_add_module(eval HEADER_ONLY DEPENDS fire_livwo::core)
