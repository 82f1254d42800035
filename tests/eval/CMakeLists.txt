fire_livwo_add_test(test_eval SOURCES test_odometry_metrics.cpp test_boundary_score.cpp
                    LIBS fire_livwo::eval)
