# detect: degeneracy detectors (header-only; the geometric one needs Eigen and the core only).
fire_livwo_add_module(detect HEADER_ONLY DEPENDS fire_livwo::core fire_livwo::factors)
