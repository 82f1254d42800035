# The third-party packages of the optional modules, found once at the top level so that every
# directory (src/, tests/, benchmarks/) sees the same imported targets. Each module under src/
# checks the FIRE_LIVWO_HAVE_* flag it needs and is skipped with a message when it is missing.
# The Debian package names live in scripts/debian-packages.txt.

find_package(yaml-cpp QUIET)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
find_package(TBB QUIET)
find_package(embree 3 QUIET)

# Debian's PCL config with the io component pulls VTK, whose config needs the C language and MPI.
enable_language(C)
find_package(MPI QUIET COMPONENTS C)
find_package(PCL 1.10 QUIET COMPONENTS common io kdtree search filters registration)

# ROS1 bag storage (Debian's catkin-built configs run Python helpers: configure with
# -DPython3_EXECUTABLE=/usr/bin/python3).
find_package(rosbag_storage QUIET)

foreach(dep yaml-cpp OpenCV TBB embree PCL rosbag_storage)
  string(TOUPPER "${dep}" DEP)
  string(REPLACE "-" "_" DEP "${DEP}")
  if(${dep}_FOUND)
    set(FIRE_LIVWO_HAVE_${DEP} ON)
  else()
    set(FIRE_LIVWO_HAVE_${DEP} OFF)
  endif()
  message(STATUS "fire_livwo: ${dep} found: ${FIRE_LIVWO_HAVE_${DEP}}")
endforeach()
