fire_livwo_add_test(test_position_factor SOURCES test_position_factor.cpp
                    LIBS fire_livwo::factors fire_livwo::testing)
fire_livwo_add_test(test_point_to_plane_factor SOURCES test_point_to_plane_factor.cpp
                    LIBS fire_livwo::factors fire_livwo::testing)
fire_livwo_add_test(test_doppler_factor SOURCES test_doppler_factor.cpp
                    LIBS fire_livwo::factors fire_livwo::testing)
