fire_livwo_add_test(test_eval SOURCES test_odometry_metrics.cpp LIBS fire_livwo::eval)
