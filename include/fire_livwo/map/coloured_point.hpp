#pragma once
/// @file A map point with a colour: what the coloured map (vision/colour_map.hpp) exports and
/// map_io writes as a coloured PCD (pcd_io.hpp).

#include <Eigen/Core>
#include <cstdint>

namespace fire_livwo {

/// One cell of the coloured map.
struct ColouredPoint {
  Eigen::Vector3f p_G = Eigen::Vector3f::Zero();  ///< mean position of the cell's points [m]
  std::uint8_t r = 0, g = 0, b = 0;               ///< mean colour
  std::uint32_t samples = 0;                      ///< colour samples averaged (not in the file)
};

}  // namespace fire_livwo
