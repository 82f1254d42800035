#pragma once
/// @file The coloured point-cloud map (the paper's motivation: "digital-twin colored point-cloud
/// maps"; R3LIVE and FAST-LIVO2 export one). World points are binned into cubic cells; each cell
/// keeps the mean position of the points that fell into it and the mean colour the images gave
/// them: the pixel a point projects to (nearest), for points in front of the camera, within
/// max_depth_m, inside the image and not occluded by a nearer scan point (the scan's sparse depth
/// image, patch_screen.hpp). Mono images give grey colours, rgb8 / bgr8 their colour. map_io writes
/// the cloud as a coloured PCD (write_coloured_pcd, PCL's x y z rgb); `fire_livwo run` writes
/// DIR/map_coloured.pcd.
///
/// The cloud covers the whole run, independent of the VoxelMap's sliding window (it is an export
/// product, like a map for a mine survey); max_cells bounds its memory and the cells it refuses
/// are counted. Deterministic: cells come out in the order they were created.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/map/coloured_point.hpp>
#include <fire_livwo/map/detail/voxel_table.hpp>
#include <fire_livwo/map/voxel_key.hpp>
#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

namespace fire_livwo {

/// Configuration of the coloured map (odometry.camera.colour_map; docs/configuration.md).
struct ColourMapConfig {
  bool enabled = true;        ///< build it (and write DIR/map_coloured.pcd in `run`)
  double cell_m = 0.1;        ///< cell edge: one output point per cell [m]
  double max_depth_m = 15.0;  ///< points farther from the camera get no colour [m]
  int image_stride = 5;       ///< colour from every k-th image the camera channel accepts
  int max_cells = 2000000;    ///< cells at most (≈ 100 bytes each); more are refused

  /// Throws std::invalid_argument naming the key and the value. Inline: the configuration
  /// reader (io) validates it without linking the vision module.
  void validate() const {
    constexpr const char* kOwner = "ColourMapConfig";
    detail::require(std::isfinite(cell_m) && cell_m > 0.0, kOwner, "cell_m", cell_m,
                    "must be finite and > 0 [m]");
    detail::require(std::isfinite(max_depth_m) && max_depth_m > 0.0, kOwner, "max_depth_m",
                    max_depth_m, "must be finite and > 0 [m]");
    detail::require(image_stride >= 1, kOwner, "image_stride", image_stride, "must be >= 1");
    detail::require(max_cells >= 1, kOwner, "max_cells", max_cells, "must be >= 1");
  }
};

/// Counts of what ColourMap::add did with the points it was offered.
struct ColourMapStats {
  std::size_t images = 0;          ///< images used
  std::size_t images_refused = 0;  ///< images of another size than the camera, or empty
  std::size_t points = 0;          ///< points offered
  std::size_t coloured = 0;        ///< colour samples added
  std::size_t not_in_view = 0;     ///< behind the camera, too far, outside the image, non-finite
  std::size_t occluded = 0;        ///< a nearer scan point covers them
  std::size_t cells_refused = 0;   ///< samples dropped because max_cells was reached
};

/// The coloured map; see the file comment.
class ColourMap {
 public:
  /// Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit ColourMap(const ColourMapConfig& config = ColourMapConfig{});

  /// Colours the world points `points_G` from `image`, taken by `camera` at pose T_G_C (camera →
  /// world). `depth` (optional): the sparse depth image of the same scan from the same pose
  /// (render_sparse_depth), against which occlusion is tested with `screen`'s margin and radius.
  void add(const std::vector<Vec3d>& points_G, const Image& image, const PinholeCamera& camera,
           const Eigen::Isometry3d& T_G_C, const GreyImage* depth,
           const PatchScreenOptions& screen = PatchScreenOptions{});

  /// The cells as points, in creation order.
  [[nodiscard]] std::vector<ColouredPoint> points() const;
  /// Cells so far.
  [[nodiscard]] std::size_t size() const { return cells_.size(); }
  /// What add() did.
  [[nodiscard]] const ColourMapStats& stats() const { return stats_; }
  /// The configuration in use.
  [[nodiscard]] const ColourMapConfig& config() const { return config_; }

 private:
  struct Cell {
    Eigen::Vector3d p_sum = Eigen::Vector3d::Zero();
    Eigen::Vector3f rgb_sum = Eigen::Vector3f::Zero();
    std::uint32_t n = 0;
  };
  ColourMapConfig config_;
  // Cell index by key: open addressing (a std::unordered_map of 10⁶ cells cost a cache miss per
  // node and was the colour map's main cost).
  detail::VoxelTable<std::uint32_t> index_;
  std::vector<Cell> cells_;
  ColourMapStats stats_;
};

}  // namespace fire_livwo
