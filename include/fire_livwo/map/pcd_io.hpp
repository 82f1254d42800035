#pragma once
/// @file PCD files of map points (target fire_livwo::map_io, built when PCL is found). This header
/// does not include PCL: it speaks plain Eigen / fire_livwo types.

#include <Eigen/Core>
#include <string>
#include <vector>

#include <fire_livwo/map/coloured_point.hpp>
#include <fire_livwo/map/map_point.hpp>

namespace fire_livwo {

class VoxelMap;

/// Writes `points` as a binary PCD with fields x y z (float32; about 0.1 mm resolution at 1 km)
/// and `source` (uint8: 0 LiDAR, 1 radar). Throws std::runtime_error naming `path` if the file
/// cannot be written.
void write_points_pcd(const std::string& path, const std::vector<ExportedPoint>& points);

/// Writes every point stored in `map` (VoxelMap::export_points) to `path`; see write_points_pcd.
void save_map_pcd(const std::string& path, const VoxelMap& map);

/// Reads the x y z fields of any PCD file (ASCII, binary or binary_compressed). Points are returned
/// as stored, NaN included (VoxelMap::insert drops and counts those). A uint8 `source` field (as
/// written by write_points_pcd) sets the source, 1 = radar; without it every point is LiDAR.
/// Throws std::runtime_error naming `path` if the file is missing or cannot be parsed.
std::vector<ExportedPoint> read_points_pcd(const std::string& path);

/// Writes a coloured cloud (vision/colour_map.hpp) as a binary PCD with PCL's PointXYZRGB fields
/// x y z rgb (the packed float of CloudCompare, PCL and RViz). Throws std::runtime_error naming
/// `path` if the file cannot be written.
void write_coloured_pcd(const std::string& path, const std::vector<ColouredPoint>& points);

/// Reads x y z rgb from a PCD file (as written by write_coloured_pcd; `samples` is 0). Throws
/// std::runtime_error naming `path` if the file is missing, cannot be parsed or has no rgb field.
std::vector<ColouredPoint> read_coloured_pcd(const std::string& path);

}  // namespace fire_livwo
