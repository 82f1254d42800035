# sensors: the typed, stamped measurements shared by the simulator, the bag reader, the
# pipeline and ROS (header-only; Eigen via core).
fire_livwo_add_module(sensors HEADER_ONLY DEPENDS fire_livwo::core)
