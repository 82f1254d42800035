// The mine world: mesh construction (tunnel rings, recesses, clutter) and embree ray casting.
#include <fire_livwo/sim/world.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <embree3/rtcore.h>

#include <fire_livwo/sim/random.hpp>

namespace fire_livwo {
namespace detail {

/// Hash of a lattice point to [0, 1).
inline double lattice(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t salt) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ULL ^ salt;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDULL;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ULL;
  h ^= h >> 33;
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

/// Smooth value noise in [0, 1).
double value_noise(const Eigen::Vector3d& p, std::uint64_t salt) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy),
             iz = static_cast<std::int64_t>(fz);
  auto fade = [](double t) { return t * t * (3.0 - 2.0 * t); };
  const double ux = fade(p.x() - fx), uy = fade(p.y() - fy), uz = fade(p.z() - fz);
  double c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 2; ++d) c[a][b][d] = lattice(ix + a, iy + b, iz + d, salt);
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  const double x00 = lerp(c[0][0][0], c[1][0][0], ux), x10 = lerp(c[0][1][0], c[1][1][0], ux);
  const double x01 = lerp(c[0][0][1], c[1][0][1], ux), x11 = lerp(c[0][1][1], c[1][1][1], ux);
  return lerp(lerp(x00, x10, uy), lerp(x01, x11, uy), uz);
}

/// Fractal sum of value noise (octaves halve in amplitude), in [0, 1).
double fbm(const Eigen::Vector3d& p, int octaves, std::uint64_t salt) {
  double sum = 0.0, amp = 0.5, norm = 0.0, f = 1.0;
  for (int i = 0; i < octaves; ++i) {
    sum += amp * value_noise(p * f, salt + static_cast<std::uint64_t>(i));
    norm += amp;
    amp *= 0.5;
    f *= 2.03;
  }
  return sum / norm;
}

/// Value noise from a 32³ lattice table (float, 128 kB: stays in cache; periodic over 32 units,
/// which the per-octave rotation hides): a cheap variant of value_noise() for the camera, which
/// shades ~10⁶ hits per second.
class FastNoise {
 public:
  explicit FastNoise(std::uint64_t salt) : table_(kN * kN * kN) {
    for (int z = 0; z < kN; ++z)
      for (int y = 0; y < kN; ++y)
        for (int x = 0; x < kN; ++x)
          table_[index(x, y, z)] = static_cast<float>(lattice(x, y, z, salt));
  }
  /// Smooth noise in [0, 1).
  [[nodiscard]] float noise(float x, float y, float z) const {
    const float fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
    auto fade = [](float t) { return t * t * (3.0f - 2.0f * t); };
    const float ux = fade(x - fx), uy = fade(y - fy), uz = fade(z - fz);
    auto at = [&](int a, int b, int c) { return table_[index(ix + a, iy + b, iz + c)]; };
    auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    const float x00 = lerp(at(0, 0, 0), at(1, 0, 0), ux), x10 = lerp(at(0, 1, 0), at(1, 1, 0), ux);
    const float x01 = lerp(at(0, 0, 1), at(1, 0, 1), ux), x11 = lerp(at(0, 1, 1), at(1, 1, 1), ux);
    return lerp(lerp(x00, x10, uy), lerp(x01, x11, uy), uz);
  }
  /// Fractal sum in [0, 1); each octave rotated and shifted so that the table's period and axes
  /// do not show.
  [[nodiscard]] float fbm(const Eigen::Vector3d& p, double freq, int octaves) const {
    float sum = 0.0f, amp = 0.5f, norm = 0.0f;
    float x = static_cast<float>(p.x() * freq), y = static_cast<float>(p.y() * freq),
          z = static_cast<float>(p.z() * freq);
    for (int i = 0; i < octaves; ++i) {
      sum += amp * noise(x + 17.3f * static_cast<float>(i), y, z);
      norm += amp;
      amp *= 0.5f;
      // Next octave: ×2.03 and a rotation about (1, 1, 1)/√3 by ≈ 37°.
      const float nx = 2.03f * (0.865f * x - 0.313f * y + 0.448f * z);
      const float ny = 2.03f * (0.448f * x + 0.865f * y - 0.313f * z);
      const float nz = 2.03f * (-0.313f * x + 0.448f * y + 0.865f * z);
      x = nx, y = ny, z = nz;
    }
    return sum / norm;
  }

 private:
  static constexpr int kN = 32;
  static std::size_t index(int x, int y, int z) {
    return static_cast<std::size_t>(((z & (kN - 1)) * kN + (y & (kN - 1))) * kN + (x & (kN - 1)));
  }
  std::vector<float> table_;
};

/// 64-bit hash of a surface cell (glint facets).
inline std::uint64_t cell_hash(const Eigen::Vector3d& p, double cell, std::uint64_t salt) {
  const auto ix = static_cast<std::int64_t>(std::floor(p.x() / cell));
  const auto iy = static_cast<std::int64_t>(std::floor(p.y() / cell));
  const auto iz = static_cast<std::int64_t>(std::floor(p.z() / cell));
  std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL ^
                    static_cast<std::uint64_t>(iz) * 0x165667B19E3779F9ULL ^ salt;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDULL;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ULL;
  return h ^ (h >> 33);
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
void TriangleMesh::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, Material m,
                                WallTexture tex) {
  triangles.emplace_back(a, b, c);
  materials.push_back(m);
  textures.push_back(tex);
}

std::uint32_t TriangleMesh::add_vertex(const Eigen::Vector3d& p, double s) {
  vertices.push_back(p.cast<float>());
  vertex_s.push_back(static_cast<float>(s));
  return static_cast<std::uint32_t>(vertices.size() - 1);
}

void TriangleMesh::add_box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
                           const Eigen::Vector3d& half, double s, Material m, WallTexture tex) {
  std::uint32_t v[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d sgn((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    v[i] = add_vertex(centre + axes * sgn.cwiseProduct(half), s);
  }
  static const int kFaces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                   {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : kFaces) {
    add_triangle(v[f[0]], v[f[1]], v[f[2]], m, tex);
    add_triangle(v[f[0]], v[f[2]], v[f[3]], m, tex);
  }
}

namespace {

constexpr double kRingStep = 0.25;  // spacing of the tunnel cross-section rings [m]
constexpr double kEndMargin = 4.0;  // tunnel continues this far behind the route's start [m]

/// One point of the cross-section profile: lateral y (left +), height z, material, which wall.
struct ProfilePoint {
  double y, z;
  Material material;
  int side;  // +1 left wall, −1 right wall, 0 floor/roof
};

std::vector<ProfilePoint> cross_section(const Scenario& sc) {
  const double hw = 0.5 * sc.width_m;
  std::vector<ProfilePoint> pts;
  constexpr int kFloor = 6, kWall = 6, kArch = 14;
  for (int i = 0; i < kFloor; ++i) {  // floor, right to left
    pts.push_back({-hw + sc.width_m * i / kFloor, 0.0, Material::kFloor, 0});
  }
  for (int i = 0; i < kWall; ++i) {  // left wall, bottom to top
    pts.push_back({hw, sc.wall_height_m * i / kWall, Material::kWall, +1});
  }
  for (int i = 0; i < kArch; ++i) {  // arch, left to right
    const double phi = M_PI * i / kArch;
    pts.push_back({hw * std::cos(phi), sc.wall_height_m + sc.arch_height_m * std::sin(phi),
                   Material::kWall, 0});
  }
  for (int i = 0; i < kWall; ++i) {  // right wall, top to bottom
    pts.push_back({-hw, sc.wall_height_m * (kWall - i) / kWall, Material::kWall, -1});
  }
  return pts;
}

/// A recess in a side wall over [s0, s1]: wall points below `top` pushed out by `depth`.
struct Recess {
  double s0, s1, depth, top;
  int side;
};

}  // namespace

TriangleMesh build_tunnel_mesh(const Scenario& sc, const CentreLine& line,
                               std::vector<ClutterItem>* clutter) {
  TriangleMesh mesh;
  Random rng(sc.seed, 101);
  const double L = line.length();
  const double hw = 0.5 * sc.width_m;
  std::vector<ClutterItem> items;

  // --- recesses (niches, galleries) and clutter positions, section by section -------------
  std::vector<Recess> recesses;
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const TunnelSection& sec = sc.sections[i];
    const double s0 = line.section_start(static_cast<int>(i));
    auto place = [&](double per_100m, double len, auto&& make) {
      const int n = static_cast<int>(std::floor(per_100m * sec.length_m / 100.0 + rng.uniform()));
      for (int k = 0; k < n; ++k) {
        const double s = s0 + (k + rng.uniform(0.2, 0.8)) * sec.length_m / n;
        if (s - len < 0.5 || s + len > L - 0.5) continue;
        make(s, rng.uniform() < 0.5 ? 1 : -1);
      }
    };
    place(sec.niches_per_100m, 0.75, [&](double s, int side) {
      recesses.push_back({s - 0.75, s + 0.75, rng.uniform(0.8, 1.3), 2.0, side});
      items.push_back({Material::kWall, s, 1.5, "niche"});
    });
    place(sec.galleries_per_100m, 2.0, [&](double s, int side) {
      recesses.push_back({s - 2.0, s + 2.0, 6.0, sc.wall_height_m + 0.01, side});
      items.push_back({Material::kWall, s, 4.0, "gallery"});
    });
  }
  auto recess_depth = [&](double s, int side, double z) {
    double d = 0.0;
    for (const auto& r : recesses) {
      if (r.side == side && s >= r.s0 && s <= r.s1 && z <= r.top) d = std::max(d, r.depth);
    }
    return d;
  };
  auto section_of = [&](double s) -> const TunnelSection& {
    return sc.sections[static_cast<std::size_t>(line.at(std::clamp(s, 0.0, L)).section)];
  };

  // --- ring positions: regular grid plus sharp recess edges -------------------------------
  std::vector<double> ring_s;
  const double end_s = L + sc.end_extension_m;  // the far end wall
  for (double s = -kEndMargin; s <= end_s + 1e-9; s += kRingStep) ring_s.push_back(s);
  for (const auto& r : recesses) {
    for (double e : {r.s0 - 0.02, r.s0, r.s1, r.s1 + 0.02}) ring_s.push_back(e);
  }
  std::sort(ring_s.begin(), ring_s.end());
  ring_s.erase(std::unique(ring_s.begin(), ring_s.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-6; }),
               ring_s.end());

  const std::vector<ProfilePoint> profile = cross_section(sc);
  const auto m = static_cast<std::uint32_t>(profile.size());
  std::uint32_t prev_first = 0;
  for (std::size_t r = 0; r < ring_s.size(); ++r) {
    const double s = ring_s[r];
    const CentreLinePoint c = line.at(s);
    const TunnelSection& sec = section_of(s);
    const Eigen::Vector3d left = c.left();
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (std::uint32_t j = 0; j < m; ++j) {
      const ProfilePoint& pp = profile[j];
      double y = pp.y, z = pp.z;
      // Relief: displace along the outward profile direction by smooth noise.
      const Eigen::Vector2d out = pp.material == Material::kFloor
                                      ? Eigen::Vector2d(0.0, -1.0)
                                      : Eigen::Vector2d(y, z - sc.wall_height_m * 0.5).normalized();
      const double relief_scale = pp.material == Material::kFloor ? 0.3 : 1.0;
      const double n = detail::fbm(Eigen::Vector3d(s * 1.7, y * 1.7, z * 1.7), 3, sc.seed) - 0.5;
      y += out.x() * 2.0 * n * sec.roughness_m * relief_scale;
      z += out.y() * 2.0 * n * sec.roughness_m * relief_scale;
      if (pp.side != 0) y += pp.side * recess_depth(s, pp.side, pp.z);
      mesh.add_vertex(c.c + y * left + z * Eigen::Vector3d::UnitZ(), s);
    }
    if (r > 0) {
      const WallTexture tex = sec.texture;
      for (std::uint32_t j = 0; j < m; ++j) {
        const std::uint32_t j1 = (j + 1) % m;
        const Material mat = profile[j].material;
        mesh.add_triangle(prev_first + j, first + j, first + j1, mat, tex);
        mesh.add_triangle(prev_first + j, first + j1, prev_first + j1, mat, tex);
      }
    }
    prev_first = first;
  }
  // End walls: flat caps closing the tunnel at both margins.
  for (double s_end : {-kEndMargin, end_s}) {
    const CentreLinePoint c = line.at(s_end);
    const Eigen::Vector3d centre = c.c + Eigen::Vector3d(0, 0, 0.5 * sc.wall_height_m);
    Eigen::Matrix3d axes;
    axes.col(0) = c.tangent();
    axes.col(1) = c.left();
    axes.col(2) = Eigen::Vector3d::UnitZ();
    mesh.add_box(centre, axes, Eigen::Vector3d(0.05, hw + 0.5, sc.wall_height_m + sc.arch_height_m),
                 s_end, Material::kEndWall, WallTexture::kWeak);
  }

  // --- clutter along each section ---------------------------------------------------------
  auto frame_at = [&](double s) {
    const CentreLinePoint c = line.at(s);
    Eigen::Matrix3d axes;
    axes.col(0) = c.tangent();
    axes.col(1) = c.left();
    axes.col(2) = Eigen::Vector3d::UnitZ();
    return std::make_pair(c, axes);
  };
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const TunnelSection& sec = sc.sections[i];
    const double s0 = line.section_start(static_cast<int>(i));
    const double s1 = s0 + sec.length_m;
    const int n_pillars =
        static_cast<int>(std::floor(sec.pillars_per_100m * sec.length_m / 100.0 + rng.uniform()));
    for (int k = 0; k < n_pillars; ++k) {
      const double s = s0 + (k + rng.uniform(0.2, 0.8)) * sec.length_m / n_pillars;
      const int side = rng.uniform() < 0.5 ? 1 : -1;
      if (recess_depth(s, side, 0.5) > 0.0 || s < 0.5 || s > L - 0.5) continue;
      const auto [c, axes] = frame_at(s);
      const double size = rng.uniform(0.15, 0.25);
      const double height = sc.wall_height_m + 0.6 * sc.arch_height_m;
      mesh.add_box(c.c + axes * Eigen::Vector3d(0, side * (hw - size - 0.1), 0.5 * height), axes,
                   Eigen::Vector3d(size, size, 0.5 * height), s, Material::kPillar, sec.texture);
      items.push_back({Material::kPillar, s, 2 * size, "pillar"});
    }
    // Pipe (left) and cable tray (right) as chains of short prisms along the line.
    constexpr double kPiece = 0.5;
    for (double s = std::max(s0, 0.0); s < s1 - 1e-9; s += kPiece) {
      const double sm = std::min(s + 0.5 * kPiece, s1);
      const auto [c, axes] = frame_at(sm);
      if (sec.pipe) {
        mesh.add_box(c.c + axes * Eigen::Vector3d(0, hw - 0.3, 1.6), axes,
                     Eigen::Vector3d(0.5 * kPiece + 0.01, 0.1, 0.1), sm, Material::kPipe,
                     sec.texture);
      }
      if (sec.cable_tray) {
        mesh.add_box(c.c + axes * Eigen::Vector3d(0, -(hw - 0.25), 1.9), axes,
                     Eigen::Vector3d(0.5 * kPiece + 0.01, 0.15, 0.04), sm, Material::kCableTray,
                     sec.texture);
      }
    }
    if (sec.pipe) items.push_back({Material::kPipe, 0.5 * (s0 + s1), sec.length_m, "pipe"});
    if (sec.cable_tray) {
      items.push_back({Material::kCableTray, 0.5 * (s0 + s1), sec.length_m, "cable_tray"});
    }
    if (sec.roof_bolt_spacing_m > 0.0) {
      for (double s = s0 + 0.5 * sec.roof_bolt_spacing_m; s < s1; s += sec.roof_bolt_spacing_m) {
        const auto [c, axes] = frame_at(s);
        // Plates (16 × 16 cm, `roof_bolt_plate_thickness_m` thick) lie flat on the arch: their
        // face protrudes by the thickness below the deepest roof relief.
        const double t = sec.roof_bolt_plate_thickness_m;
        for (double phi : {M_PI / 3.0, M_PI / 2.0, 2.0 * M_PI / 3.0}) {
          const double y = hw * std::cos(phi);
          const double z = sc.wall_height_m + sc.arch_height_m * std::sin(phi);
          // Outward normal of the elliptic arch (y/hw)² + ((z − h)/a)² = 1 at φ.
          const Eigen::Vector2d n_yz =
              Eigen::Vector2d(std::cos(phi) / hw, std::sin(phi) / std::max(sc.arch_height_m, 1e-3))
                  .normalized();
          const Eigen::Vector3d n = n_yz.x() * axes.col(1) + n_yz.y() * axes.col(2);
          Eigen::Matrix3d plate;
          plate.col(0) = axes.col(0);
          plate.col(2) = n;
          plate.col(1) = n.cross(axes.col(0));
          const double inset = sec.roughness_m + 0.5 * t - 0.005;  // 5 mm inside the rock
          mesh.add_box(c.c + axes * Eigen::Vector3d(0, y, z) - inset * n, plate,
                       Eigen::Vector3d(0.08, 0.08, 0.5 * t + 0.005), s, Material::kRoofBolt,
                       sec.texture);
        }
        items.push_back({Material::kRoofBolt, s, 0.16, "roof_bolt"});
      }
    }
  }
  std::sort(items.begin(), items.end(),
            [](const ClutterItem& a, const ClutterItem& b) { return a.s < b.s; });
  if (clutter) *clutter = std::move(items);
  return mesh;
}

// ---------------------------------------------------------------------------------------------
struct World::Impl {
  TriangleMesh mesh;
  std::vector<ClutterItem> clutter;
  std::uint64_t seed = 0;
  std::unique_ptr<detail::FastNoise> noise;  // visible texture (camera)
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;

  void build() {
    if (mesh.triangles.empty()) throw std::invalid_argument("World: the mesh has no triangles");
    noise = std::make_unique<detail::FastNoise>(seed * 31 + 101);
    device = rtcNewDevice("threads=1");
    if (!device) throw std::runtime_error("World: embree rtcNewDevice failed");
    scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                           RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                           mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      vb[3 * i + 0] = mesh.vertices[i].x();
      vb[3 * i + 1] = mesh.vertices[i].y();
      vb[3 * i + 2] = mesh.vertices[i].z();
    }
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k) ib[3 * i + static_cast<std::size_t>(k)] = mesh.triangles[i][k];
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcCommitScene(scene);
  }
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>()) {
  const CentreLine line(scenario);
  impl_->mesh = build_tunnel_mesh(scenario, line, &impl_->clutter);
  impl_->seed = scenario.seed;
  impl_->build();
}

World::World(TriangleMesh mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = std::move(mesh);
  impl_->build();
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

bool World::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range,
                      RayHit& hit) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(dir.x());
  rh.ray.dir_y = static_cast<float>(dir.y());
  rh.ray.dir_z = static_cast<float>(dir.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(max_range);
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.0f;
  rh.ray.id = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  fill_hit(origin, dir, rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v,
           Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z), hit);
  return true;
}

void World::fill_hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, float tfar,
                     unsigned prim, float u_bary, float v_bary, Eigen::Vector3d n,
                     RayHit& hit) const {
  const TriangleMesh& m = impl_->mesh;
  const std::size_t tri = prim;
  hit.range = static_cast<double>(tfar);
  hit.point = origin + hit.range * dir;
  n.normalize();
  if (n.dot(dir) > 0.0) n = -n;
  hit.normal = n;
  hit.material = m.materials[tri];
  hit.texture = m.textures[tri];
  const auto& t = m.triangles[tri];
  const double u = u_bary, v = v_bary;
  hit.s = (1.0 - u - v) * m.vertex_s[t[0]] + u * m.vertex_s[t[1]] + v * m.vertex_s[t[2]];
}

void World::intersect_many(const Eigen::Vector3d& origin, const Eigen::Vector3d* dirs,
                           std::size_t n, double max_range, RayHit* hits,
                           std::uint8_t* found) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const auto ox = static_cast<float>(origin.x()), oy = static_cast<float>(origin.y()),
             oz = static_cast<float>(origin.z());
  for (std::size_t base = 0; base < n; base += 16) {
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[16];
    const std::size_t lanes = std::min<std::size_t>(16, n - base);
    for (std::size_t k = 0; k < 16; ++k) {
      const bool on = k < lanes;
      valid[k] = on ? -1 : 0;
      const Eigen::Vector3d& d = dirs[base + (on ? k : 0)];
      rh.ray.org_x[k] = ox;
      rh.ray.org_y[k] = oy;
      rh.ray.org_z[k] = oz;
      rh.ray.dir_x[k] = static_cast<float>(d.x());
      rh.ray.dir_y[k] = static_cast<float>(d.y());
      rh.ray.dir_z[k] = static_cast<float>(d.z());
      rh.ray.tnear[k] = 0.0f;
      rh.ray.tfar[k] = static_cast<float>(max_range);
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.flags[k] = 0;
      rh.ray.time[k] = 0.0f;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->scene, &ctx, &rh);
    for (std::size_t k = 0; k < lanes; ++k) {
      const std::size_t i = base + k;
      found[i] = rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID;
      if (found[i]) {
        fill_hit(origin, dirs[i], rh.ray.tfar[k], rh.hit.primID[k], rh.hit.u[k], rh.hit.v[k],
                 Eigen::Vector3d(rh.hit.Ng_x[k], rh.hit.Ng_y[k], rh.hit.Ng_z[k]), hits[i]);
      }
    }
  }
}

double World::albedo(const RayHit& hit) const {
  const Eigen::Vector3d& p = hit.point;
  const std::uint64_t salt = impl_->seed * 31 + 7;
  switch (hit.material) {
    case Material::kFloor:
      return 0.18 + 0.2 * detail::fbm(p * 3.0, 4, salt + 1);
    case Material::kPillar:
      return 0.35 + 0.3 * detail::fbm(p * 6.0, 3, salt + 2);
    case Material::kPipe:
      return 0.65 + 0.1 * detail::fbm(p * 4.0, 2, salt + 3);
    case Material::kCableTray:
      return 0.55 + 0.15 * (std::fmod(std::abs(hit.s) * 4.0, 1.0) < 0.5 ? 1.0 : 0.0);
    case Material::kRoofBolt:
      return 0.85;
    case Material::kEndWall:
      return 0.4;
    case Material::kWall:
      break;
  }
  switch (hit.texture) {
    case WallTexture::kRich: {
      // Coal/rock: strong multi-scale contrast plus horizontal seams.
      const double seam = 0.5 + 0.5 * std::sin(p.z() * 5.0 + 2.0 * detail::value_noise(p, salt));
      return std::clamp(0.08 + 0.6 * detail::fbm(p * 2.5, 5, salt + 4) + 0.2 * seam * seam, 0.02,
                        0.95);
    }
    case WallTexture::kWeak:
      return 0.35 + 0.08 * detail::fbm(p * 1.5, 3, salt + 5);
    case WallTexture::kRepetitive: {
      // Shotcrete with regular ribs every metre: locally similar everywhere.
      const double rib = std::cos(2.0 * M_PI * hit.s);
      return 0.45 + 0.12 * rib * rib * rib * rib + 0.03 * detail::fbm(p * 2.0, 2, salt + 6);
    }
  }
  return 0.4;
}

// Visible (≈ 550 nm) albedo, separate from the near-infrared albedo() of the LiDAR: coal is
// a dark target in the visible (≈ 0.05–0.15) while its 905 nm reflectivity, on which the LiDAR's
// calibration tables rest, is left as it was.
double World::visible_albedo(const RayHit& hit) const {
  const detail::FastNoise& n = *impl_->noise;
  const Eigen::Vector3d& p = hit.point;
  switch (hit.material) {
    case Material::kFloor:  // coal fines and gravel
      return 0.06 + 0.12 * n.fbm(p, 3.0, 3);
    case Material::kPillar:
      return 0.3 + 0.25 * n.fbm(p, 6.0, 3);
    case Material::kPipe:
      return 0.6 + 0.1 * n.fbm(p, 4.0, 2);
    case Material::kCableTray:
      return 0.5 + 0.15 * (std::fmod(std::abs(hit.s) * 4.0, 1.0) < 0.5 ? 1.0 : 0.0);
    case Material::kRoofBolt:
      return 0.7;
    case Material::kEndWall:
      return 0.4;
    case Material::kWall:
      break;
  }
  switch (hit.texture) {
    case WallTexture::kRich: {
      // Coal: dark, multi-scale contrast, brighter mineral seams (mean ≈ 0.11, 0.04–0.2).
      const double seam =
          0.5 + 0.5 * std::sin(p.z() * 5.0 + 2.0 * n.noise(static_cast<float>(p.x()),
                                                           static_cast<float>(p.y()),
                                                           static_cast<float>(p.z())));
      return std::clamp(0.035 + 0.12 * n.fbm(p, 2.5, 4) + 0.06 * seam * seam, 0.02, 0.3);
    }
    case WallTexture::kWeak:  // rock-dusted walls
      return 0.35 + 0.08 * n.fbm(p, 1.5, 3);
    case WallTexture::kRepetitive: {
      const double rib = std::cos(2.0 * M_PI * hit.s);
      return 0.45 + 0.12 * rib * rib * rib * rib + 0.03 * n.fbm(p, 2.0, 2);
    }
  }
  return 0.4;
}

double World::glint_facet(const RayHit& hit, Eigen::Vector3d* facet_normal) const {
  // Coal breaks into bright cleat faces (vitrain); metal clutter has scratched, bent faces.
  double cell = 0.0, prob = 0.0, tilt = 0.0, strength = 1.0;
  switch (hit.material) {
    case Material::kWall:
      if (hit.texture != WallTexture::kRich) return 0.0;
      cell = 0.015, prob = 0.15, tilt = 0.45, strength = 1.0;
      break;
    case Material::kPipe:
    case Material::kCableTray:
    case Material::kRoofBolt:
      cell = 0.03, prob = 0.5, tilt = 0.2, strength = 0.5;
      break;
    default:
      return 0.0;
  }
  const std::uint64_t h = detail::cell_hash(hit.point, cell, impl_->seed * 131 + 17);
  if (static_cast<double>(h & 0xFFFFu) * (1.0 / 65536.0) >= prob) return 0.0;
  const double a = (static_cast<double>((h >> 16) & 0xFFFFu) * (1.0 / 32768.0) - 1.0) * tilt;
  const double b = (static_cast<double>((h >> 32) & 0xFFFFu) * (1.0 / 32768.0) - 1.0) * tilt;
  const Eigen::Vector3d& nrm = hit.normal;
  const Eigen::Vector3d t1 =
      nrm.cross(std::abs(nrm.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX())
          .normalized();
  const Eigen::Vector3d t2 = nrm.cross(t1);
  if (facet_normal) *facet_normal = (nrm + a * t1 + b * t2).normalized();
  return strength;
}

const TriangleMesh& World::mesh() const { return impl_->mesh; }
const std::vector<ClutterItem>& World::clutter() const { return impl_->clutter; }

int World::clutter_near(double s, double half_window) const {
  int n = 0;
  for (const auto& c : impl_->clutter) {
    // Continuous or regularly repeated items (pipe, cable tray, roof bolts) do not make a place
    // distinctive; pillars, niches and galleries do.
    if (c.material == Material::kPipe || c.material == Material::kCableTray ||
        c.material == Material::kRoofBolt) {
      continue;
    }
    if (c.s + 0.5 * c.length_m >= s - half_window && c.s - 0.5 * c.length_m <= s + half_window) {
      ++n;
    }
  }
  return n;
}

}  // namespace fire_livwo
