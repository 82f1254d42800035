# registration: point-to-plane alignment of a source cloud to a VoxelMap built from a target cloud
# (header-only: Eigen, core, factors, map).
fire_livwo_add_module(registration HEADER_ONLY
                      DEPENDS fire_livwo::core fire_livwo::factors fire_livwo::map)
