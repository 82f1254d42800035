#pragma once
/// @file The mine world: a triangle mesh of tunnel walls and clutter, ray cast with embree
/// (kept out of this header), plus procedural wall texture.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <fire_livwo/sim/centre_line.hpp>
#include <fire_livwo/sim/scenario.hpp>

namespace fire_livwo {

/// What a triangle is made of (drives albedo and radar cross-section).
enum class Material : std::uint8_t {
  kWall = 0,
  kFloor = 1,
  kPillar = 2,
  kPipe = 3,
  kCableTray = 4,
  kRoofBolt = 5,
  kEndWall = 6,
};

/// A clutter object, listed for the overview picture and the feature-density ground truth.
struct ClutterItem {
  Material material = Material::kPillar;  ///< kind (niches/galleries use kWall)
  double s = 0.0;                         ///< path position [m]
  double length_m = 0.0;                  ///< extent along the path [m]
  std::string kind;                       ///< "pillar", "niche", "gallery", "roof_bolt", ...
};

/// A triangle soup with per-triangle material and per-vertex path position (texture coordinate).
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;                      ///< vertex positions in G [m]
  std::vector<float> vertex_s;                                ///< path position of each vertex [m]
  std::vector<Eigen::Matrix<std::uint32_t, 3, 1>> triangles;  ///< vertex indices
  std::vector<Material> materials;                            ///< one per triangle
  std::vector<WallTexture> textures;                          ///< one per triangle

  /// Appends a triangle.
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, Material m, WallTexture tex);
  /// Appends a vertex, returning its index.
  std::uint32_t add_vertex(const Eigen::Vector3d& p, double s);
  /// Appends an oriented box (centre, unit axes as columns, half extents).
  void add_box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
               const Eigen::Vector3d& half, double s, Material m, WallTexture tex);
};

/// A ray-surface intersection.
struct RayHit {
  double range = 0.0;                                ///< distance along the unit ray [m]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< hit point in G [m]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit normal facing the ray origin
  Material material = Material::kWall;               ///< surface material
  WallTexture texture = WallTexture::kRich;          ///< texture class of the surface
  double s = 0.0;                                    ///< path position of the hit [m]
};

/// The static scene. Thread-safe for concurrent intersect() calls once built.
class World {
 public:
  /// Builds tunnel, recesses and clutter from a scenario (deterministic for its seed).
  explicit World(const Scenario& scenario);
  /// Wraps an arbitrary mesh (tests: a plane at a known distance).
  explicit World(TriangleMesh mesh);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Casts a unit-direction ray; true and `hit` filled when a surface lies within max_range.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                 RayHit& hit) const;
  /// Casts n unit rays from one origin in packets of 16 (much faster than intersect() for
  /// coherent rays, e.g. a camera's in small tiles): found[i] says whether hits[i] was filled.
  void intersect_many(const Eigen::Vector3d& origin, const Eigen::Vector3d* dirs, std::size_t n,
                      double max_range, RayHit* hits, std::uint8_t* found) const;
  /// Near-infrared (905 nm) diffuse reflectivity at a hit, as the LiDAR sees it (procedural
  /// texture by material and texture class; the LiDAR calibration rests on it) [0..1].
  [[nodiscard]] double albedo(const RayHit& hit) const;
  /// Visible-light diffuse albedo at a hit, as the camera sees it: coal is dark (≈ 0.05–0.15),
  /// rock dust and shotcrete brighter; same texture classes as albedo(), cheaper noise [0..1].
  [[nodiscard]] double visible_albedo(const RayHit& hit) const;
  /// Specular facet at a hit (coal cleat faces, metal): its peak specular reflectance (0 where
  /// the facet is matte) and its tilted normal, drawn per ~1.5–3 cm cell of the surface.
  [[nodiscard]] double glint_facet(const RayHit& hit, Eigen::Vector3d* facet_normal) const;
  /// The mesh that was ray cast.
  [[nodiscard]] const TriangleMesh& mesh() const;
  /// Clutter objects placed by the builder (empty for a wrapped mesh).
  [[nodiscard]] const std::vector<ClutterItem>& clutter() const;
  /// Count of distinctive clutter objects (pillars, niches, galleries) meeting
  /// [s − half_window, s + half_window]: the geometric-richness ground truth.
  [[nodiscard]] int clutter_near(double s, double half_window) const;

 private:
  void fill_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, float tfar,
                unsigned prim, float u, float v, Eigen::Vector3d n, RayHit& hit) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Builds the tunnel mesh for a scenario; exposed for tests and the overview picture.
TriangleMesh build_tunnel_mesh(const Scenario& scenario, const CentreLine& line,
                               std::vector<ClutterItem>* clutter);

}  // namespace fire_livwo
