fire_livwo_add_test(test_so3 SOURCES test_so3.cpp LIBS fire_livwo::core fire_livwo::testing)
fire_livwo_add_test(test_manifold_state SOURCES test_manifold_state.cpp
                    LIBS fire_livwo::core fire_livwo::testing)
fire_livwo_add_test(test_ieskf SOURCES test_ieskf.cpp
                    LIBS fire_livwo::core fire_livwo::factors fire_livwo::testing)
fire_livwo_add_test(test_imu SOURCES test_imu.cpp LIBS fire_livwo::core fire_livwo::testing)
fire_livwo_add_test(test_filter_consistency SOURCES test_filter_consistency.cpp
                    LIBS fire_livwo::core fire_livwo::factors fire_livwo::testing)
fire_livwo_add_test(test_augmented_process_model SOURCES test_augmented_process_model.cpp
                    LIBS fire_livwo::core fire_livwo::testing)
