# Helpers that keep every fire_livwo module target shaped the same way:
# an ALIAS fire_livwo::<name> equal to the exported name, headers under include/fire_livwo/<name>/,
# install + export, and the package dependencies recorded for fire_livwoConfig.cmake.

set_property(GLOBAL PROPERTY FIRE_LIVWO_MODULES "")
set_property(GLOBAL PROPERTY FIRE_LIVWO_PACKAGES "")

# Warnings (and optional sanitizers) on fire_livwo's own compiled targets only; never global flags.
function(fire_livwo_target_defaults target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual)
    if(FIRE_LIVWO_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    if(FIRE_LIVWO_SANITIZE)
      target_compile_options(${target} PRIVATE -fsanitize=${FIRE_LIVWO_SANITIZE}
                                               -fno-omit-frame-pointer -fno-sanitize-recover=all)
      target_link_options(${target} PRIVATE -fsanitize=${FIRE_LIVWO_SANITIZE})
    endif()
    if(FIRE_LIVWO_FUZZ)  # coverage feedback for libFuzzer in every own target
      target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    endif()
  endif()
  target_compile_features(${target} PRIVATE cxx_std_17)
endfunction()

# fire_livwo_add_module(<name> [HEADER_ONLY] [SOURCES src...] [DEPENDS targets...]
#                       [PACKAGES "<find_dependency args>"...])
function(fire_livwo_add_module name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;DEPENDS;PACKAGES" ${ARGN})
  set(target fire_livwo_${name})
  if(ARG_HEADER_ONLY)
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  else()
    add_library(${target} ${ARG_SOURCES})
    set(scope PUBLIC)
    fire_livwo_target_defaults(${target})
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  add_library(fire_livwo::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(${target} ${scope} cxx_std_17)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ARG_DEPENDS)
    target_link_libraries(${target} ${scope} ${ARG_DEPENDS})
  endif()
  install(TARGETS ${target} EXPORT fire_livwoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(EXISTS "${PROJECT_SOURCE_DIR}/include/fire_livwo/${name}")
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/fire_livwo/${name}"
            DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/fire_livwo")
  endif()
  if(EXISTS "${PROJECT_SOURCE_DIR}/include/fire_livwo/${name}.hpp")  # the module's umbrella header
    install(FILES "${PROJECT_SOURCE_DIR}/include/fire_livwo/${name}.hpp"
            DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/fire_livwo")
  endif()
  set_property(GLOBAL APPEND PROPERTY FIRE_LIVWO_MODULES ${name})
  foreach(pkg IN LISTS ARG_PACKAGES)
    set_property(GLOBAL APPEND PROPERTY FIRE_LIVWO_PACKAGES "${pkg}")
  endforeach()
endfunction()

# fire_livwo::fire_livwo links every module that was configured.
function(fire_livwo_add_umbrella)
  get_property(modules GLOBAL PROPERTY FIRE_LIVWO_MODULES)
  add_library(fire_livwo_fire_livwo INTERFACE)
  add_library(fire_livwo::fire_livwo ALIAS fire_livwo_fire_livwo)
  set_target_properties(fire_livwo_fire_livwo PROPERTIES EXPORT_NAME fire_livwo)
  foreach(m IN LISTS modules)
    if(NOT m STREQUAL "testing")  # test helpers pull GTest: opt-in only
      target_link_libraries(fire_livwo_fire_livwo INTERFACE fire_livwo::${m})
    endif()
  endforeach()
  install(TARGETS fire_livwo_fire_livwo EXPORT fire_livwoTargets)
endfunction()

function(fire_livwo_install_package)
  set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/fire_livwo")
  get_property(modules GLOBAL PROPERTY FIRE_LIVWO_MODULES)
  get_property(packages GLOBAL PROPERTY FIRE_LIVWO_PACKAGES)
  list(REMOVE_DUPLICATES packages)
  set(FIRE_LIVWO_FIND_DEPENDENCIES "")
  foreach(pkg IN LISTS packages)
    if(pkg MATCHES "^PCL")
      # Debian's PCL config pulls VTK, whose config needs the C language and MPI (as at the top of
      # cmake/FireLivwoDependencies.cmake): prepare both in the consumer before PCL.
      string(APPEND FIRE_LIVWO_FIND_DEPENDENCIES
             "if(NOT CMAKE_C_COMPILER_LOADED)\n  enable_language(C)\nendif()\n"
             "find_package(MPI QUIET COMPONENTS C)\n")
    endif()
    string(APPEND FIRE_LIVWO_FIND_DEPENDENCIES "find_dependency(${pkg})\n")
  endforeach()
  string(REPLACE ";" " " FIRE_LIVWO_MODULES "${modules}")
  configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/fire_livwoConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/fire_livwoConfig.cmake"
    INSTALL_DESTINATION "${config_dir}")
  write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/fire_livwoConfigVersion.cmake"
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(EXPORT fire_livwoTargets NAMESPACE fire_livwo:: DESTINATION "${config_dir}")
  install(FILES "${PROJECT_BINARY_DIR}/fire_livwoConfig.cmake"
                "${PROJECT_BINARY_DIR}/fire_livwoConfigVersion.cmake"
          DESTINATION "${config_dir}")
endfunction()
