# radar: radar front end: field mapping of a driver's cloud, scan preprocessing, RANSAC ego
# velocity (Eigen only; the Doppler factor itself is in factors/).
fire_livwo_add_module(radar
  SOURCES radar_cloud_decoder.cpp radar_scan_filter.cpp ego_velocity_estimator.cpp
  DEPENDS fire_livwo::core fire_livwo::sensors)
