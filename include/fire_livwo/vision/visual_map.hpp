#pragma once
/// @file The visual map on the VoxelMap (paper §V-A-1; FAST-LIVO2 `vio.cpp`): the points live in
/// the map's per-voxel VisualPointSlot (map/visual_point_slot.hpp), this file holds the logic.
///
///  - Selection per image (FAST-LIVO2 retrieveFromVisualSparseMap): the voxels the current scan
///    touches are searched, each point is projected at the prior camera pose, dropped when its
///    coarsest-level patch leaves the image, when the plane is seen edge-on or when a nearer scan
///    point covers it (the sparse depth map), and on an image grid (cells of grid_cell_px) the
///    closest point of each cell is kept.
///  - New points (FAST-LIVO2 generateVisualMapPoints): candidates are scan points on map planes,
///    from the LiDAR and — when a radar channel exists — from the radar (P^map = P^map_L ∪
///    P^map_R, paper §V-A-1); in every cell left empty by the selection the candidate with the best
///    Shi–Tomasi score above min_corner_score becomes a point, with its plane's normal and a first
///    observation (its reference).
///  - Observations (FAST-LIVO2 updateVisualMapPoints / updateReferencePatch): a point used in an
///    image gets a new observation when the camera moved or turned enough since its last one; the
///    reference is the observation whose 8×8 patch agrees best with the others (mean ZNCC) plus
///    the cosine between its viewing ray and the normal (a frontal view warps least); beyond
///    max_observations the oldest non-reference one goes (the point counts as converged). Each
///    image warps from the observation whose view is closest to its own (FAST-LIVO2's
///    getCloseViewObs), not always from the reference.
///
/// Here rather than in map/: the logic needs the camera, the pyramid and the warp of this module,
/// and the map module stays header-only on core. The windows stored per observation are float
/// grey levels of the pyramid (NaN outside the image), so a warped sample that reaches outside
/// them, or outside the image, rejects the patch (kOutsideImage) instead of reading junk.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/map/visual_point_slot.hpp>
#include <fire_livwo/map/voxel_key.hpp>
#include <fire_livwo/map/voxel_map.hpp>
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/patch_warp.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace fire_livwo {

/// The visual map: selection on an image grid, observations, new points.
struct VisualMapConfig {
  /// Side of a selection-grid cell [level-0 px]: at most one map point per cell, the closest
  /// (FAST-LIVO2: 32 or 40 px).
  int grid_cell_px = 32;
  /// Observations a point keeps (reference included), a sliding window (FAST-LIVO2 keeps up to
  /// 30; each costs a 4.8 KB window here).
  int max_observations = 8;
  /// A new observation is stored when the camera moved this far from the point's last one [m] ...
  double new_observation_distance_m = 0.3;
  /// ... or its viewing direction of the point turned by this much [deg].
  double new_observation_angle_deg = 5.0;
  /// Smallest Shi–Tomasi score (smaller eigenvalue of the 8×8 structure tensor per pixel, central
  /// differences) of a new point [grey levels²].
  double min_corner_score = 4.0;
  /// Visual points one root voxel holds at most (memory bound).
  int max_points_per_voxel = 16;
  /// New points added per image at most (0: one per empty cell).
  int max_new_points_per_image = 0;
  /// Candidates farther than this from the camera are not added [m].
  double max_depth_m = 20.0;
  /// Every k-th point of the scan is a candidate and an occluder in the depth map (cost bound).
  int scan_stride = 1;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "VisualMapConfig";
    detail::require(grid_cell_px >= 8 && grid_cell_px <= 1024, kOwner, "grid_cell_px", grid_cell_px,
                    "must be in [8, 1024]");
    detail::require(max_observations >= 1 && max_observations <= 64, kOwner, "max_observations",
                    max_observations, "must be in [1, 64]");
    detail::require(std::isfinite(new_observation_distance_m) && new_observation_distance_m > 0.0,
                    kOwner, "new_observation_distance_m", new_observation_distance_m,
                    "must be finite and > 0");
    detail::require(std::isfinite(new_observation_angle_deg) && new_observation_angle_deg > 0.0,
                    kOwner, "new_observation_angle_deg", new_observation_angle_deg,
                    "must be finite and > 0");
    detail::require(std::isfinite(min_corner_score) && min_corner_score >= 0.0, kOwner,
                    "min_corner_score", min_corner_score, "must be finite and >= 0");
    detail::require(max_points_per_voxel >= 1, kOwner, "max_points_per_voxel", max_points_per_voxel,
                    "must be >= 1");
    detail::require(max_new_points_per_image >= 0, kOwner, "max_new_points_per_image",
                    max_new_points_per_image, "must be >= 0");
    detail::require(std::isfinite(max_depth_m) && max_depth_m > 0.0, kOwner, "max_depth_m",
                    max_depth_m, "must be finite and > 0");
    detail::require(scan_stride >= 1, kOwner, "scan_stride", scan_stride, "must be >= 1");
  }
};

/// Where a visual point is stored: its voxel, its index in the slot and its id (the index is
/// checked against the id, so a stale reference after the slot changed finds nothing).
struct VisualPointRef {
  VoxelKey key;             ///< root voxel
  std::uint32_t index = 0;  ///< position in VisualPointSlot::points
  std::uint64_t id = 0;     ///< VisualPoint::id
};

/// A point selected in the current image.
struct VisibleVisualPoint {
  VisualPointRef ref;                  ///< where it is stored
  Vec2d uv = Vec2d::Zero();            ///< level-0 pixel at the prior pose
  double depth_m = 0.0;                ///< z in the camera [m]
  int cell = 0;                        ///< grid cell index
  const VisualPoint* point = nullptr;  ///< valid until the map changes
};

/// A candidate for a new point: a scan point (its plane is looked up in the map).
struct VisualCandidate {
  Vec3d p_G = Vec3d::Zero();                 ///< position in G [m]
  PointSource source = PointSource::kLidar;  ///< P^map_L or P^map_R
};

/// Shi–Tomasi score at level-0 pixel uv: the smaller eigenvalue of the structure tensor over the
/// 8×8 window centred there, per pixel, with central differences [grey levels²]; 0 when the
/// window leaves the image.
inline double shi_tomasi_score(const GreyImageView& img, const Vec2d& uv) {
  const int c0 = static_cast<int>(std::lround(uv.x())) - 4;
  const int r0 = static_cast<int>(std::lround(uv.y())) - 4;
  if (c0 < 1 || r0 < 1 || c0 + 8 >= img.width || r0 + 8 >= img.height) return 0.0;
  double a = 0.0, b = 0.0, c = 0.0;
  for (int r = r0; r < r0 + 8; ++r) {
    for (int k = c0; k < c0 + 8; ++k) {
      const double gx = 0.5 * (img.at(r, k + 1) - img.at(r, k - 1));
      const double gy = 0.5 * (img.at(r + 1, k) - img.at(r - 1, k));
      a += gx * gx, b += gx * gy, c += gy * gy;
    }
  }
  a /= 64.0, b /= 64.0, c /= 64.0;
  return 0.5 * (a + c - std::sqrt((a - c) * (a - c) + 4.0 * b * b));
}

/// An observation of a point at level-0 pixel uv in `pyramid` (levels 0..levels−1): the windows
/// around round(uv / 2^l), NaN outside the image.
/// `pose_covariance` is VisualObservation::pose_covariance (zero: not known).
inline VisualObservation make_observation(
    const ImagePyramid& pyramid, int levels, const Vec2d& uv, const Eigen::Isometry3d& T_G_C,
    double inv_exposure, std::uint64_t frame,
    const Eigen::Matrix<double, 6, 6>& pose_covariance = Eigen::Matrix<double, 6, 6>::Zero()) {
  constexpr int W = kVisualWindowSize;
  VisualObservation o;
  o.pose_covariance = pose_covariance;
  o.R_G_C = T_G_C.linear();
  o.p_G_C = T_G_C.translation();
  o.inv_exposure = inv_exposure;
  o.uv = uv;
  o.frame = frame;
  o.levels = std::min({levels, pyramid.num_levels(), kVisualMaxLevels});
  o.pixels.assign(static_cast<std::size_t>(o.levels * W * W),
                  std::numeric_limits<float>::quiet_NaN());
  for (int l = 0; l < o.levels; ++l) {
    const GreyImageView img = pyramid.level(l);
    const double s = std::ldexp(1.0, -l);
    const Eigen::Vector2i org(static_cast<int>(std::lround(uv.x() * s)) - W / 2,
                              static_cast<int>(std::lround(uv.y() * s)) - W / 2);
    o.origin[static_cast<std::size_t>(l)] = org;
    for (int r = 0; r < W; ++r) {
      const int row = org.y() + r;
      if (row < 0 || row >= img.height) continue;
      for (int c = 0; c < W; ++c) {
        const int col = org.x() + c;
        if (col < 0 || col >= img.width) continue;
        o.pixels[static_cast<std::size_t>((l * W + r) * W + c)] = img.at(row, col);
      }
    }
  }
  return o;
}

/// Eq. (11)'s reference term P_k from a stored observation (patch_warp.hpp's
/// warp_reference_patch on the observation's windows): the reference level m ≥ level is chosen
/// by reference_level(); kOutsideImage when a sample leaves the window or the image (NaN),
/// kBadLevel when the observation lacks `level`.
inline PatchRejection observation_patch(const VisualObservation& obs, const Vec2d& uv_ref,
                                        const Eigen::Matrix2d& A_ref_cur, int level,
                                        PatchVector* patch, int* ref_level = nullptr) {
  constexpr int W = kVisualWindowSize;
  if (level < 0 || level >= obs.levels) return PatchRejection::kBadLevel;
  const int m = reference_level(A_ref_cur, level, obs.levels - 1);
  const double to_m = std::ldexp(1.0, -m);
  const Eigen::Matrix2d A_m = A_ref_cur * (std::ldexp(1.0, level) * to_m);
  const Eigen::Vector2i& org = obs.origin[static_cast<std::size_t>(m)];
  const Vec2d c = uv_ref * to_m - org.cast<double>();
  const GreyImageView win{obs.pixels.data() + static_cast<std::ptrdiff_t>(m) * W * W, W, W, W};
  PatchVector out;
  for (int k = 0; k < kPatchArea; ++k) {
    const Vec2d s = c + A_m * patch_offset(k);
    if (!(s.x() >= 0.0 && s.y() >= 0.0 && s.x() <= W - 1.0 && s.y() <= W - 1.0)) {
      return PatchRejection::kOutsideImage;
    }
    out(k) = sample_bilinear(win, s.x(), s.y(), nullptr);
    if (!std::isfinite(out(k))) return PatchRejection::kOutsideImage;
  }
  *patch = out;
  if (ref_level != nullptr) *ref_level = m;
  return PatchRejection::kNone;
}

/// Zero-mean normalised cross-correlation of two patches, in [−1, 1] (0 for a flat patch).
inline double patch_zncc(const PatchVector& a, const PatchVector& b) {
  const PatchVector da = a.array() - a.mean();
  const PatchVector db = b.array() - b.mean();
  const double n = da.norm() * db.norm();
  return n > 0.0 ? da.dot(db) / n : 0.0;
}

/// Chooses the reference observation of `p` (see the file comment): mean ZNCC of its level-0
/// patch with the other observations' plus |cos| between its viewing ray and the normal.
inline void select_reference(VisualPoint& p) {
  const std::size_t n = p.observations.size();
  if (n == 0) return;
  std::vector<PatchVector> patches(n);
  std::vector<bool> ok(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    ok[i] = observation_patch(p.observations[i], p.observations[i].uv, Eigen::Matrix2d::Identity(),
                              0, &patches[i]) == PatchRejection::kNone;
  }
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    double zncc = 0.0;
    int others = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !ok[j]) continue;
      zncc += patch_zncc(patches[i], patches[j]);
      ++others;
    }
    const Vec3d ray = (p.p_G - p.observations[i].p_G_C).normalized();
    const double score = (others > 0 ? zncc / others : 0.0) + std::abs(ray.dot(p.n_G));
    if (score > best) {
      best = score;
      p.reference = static_cast<int>(i);
    }
  }
}

/// What the visual map did over a run.
struct VisualMapStats {
  std::size_t points_created = 0;        ///< points added
  std::size_t lidar_points_created = 0;  ///< ... from LiDAR candidates
  std::size_t radar_points_created = 0;  ///< ... from radar candidates
  std::size_t observations_added = 0;    ///< observations after the first
  std::size_t points_converged = 0;      ///< points that reached max_observations
  std::size_t voxels_full = 0;           ///< candidates dropped: their voxel was full
};

/// The visual map logic over a VoxelMap's slots (see the file comment). Stateless apart from its
/// configuration, the camera, the id counter and the statistics.
class VisualMap {
 public:
  /// @throws std::invalid_argument naming the key for a bad configuration.
  VisualMap(const VisualMapConfig& config, const PinholeCamera& camera)
      : config_(validated(config)), camera_(camera) {
    cols_ = (camera.width() + config.grid_cell_px - 1) / config.grid_cell_px;
    rows_ = (camera.height() + config.grid_cell_px - 1) / config.grid_cell_px;
  }

  const VisualMapConfig& config() const { return config_; }
  const PinholeCamera& camera() const { return camera_; }
  const VisualMapStats& stats() const { return stats_; }
  /// Number of grid cells.
  int cells() const { return cols_ * rows_; }
  /// Grid cell of level-0 pixel uv (inside the image).
  int cell_of(const Vec2d& uv) const {
    const int c = std::clamp(static_cast<int>(uv.x()) / config_.grid_cell_px, 0, cols_ - 1);
    const int r = std::clamp(static_cast<int>(uv.y()) / config_.grid_cell_px, 0, rows_ - 1);
    return r * cols_ + c;
  }

  /// The stored point `ref` points to, or nullptr when it is gone (voxel dropped, slot changed).
  static VisualPoint* find(VoxelMap& map, const VisualPointRef& ref) {
    VisualPointSlot* slot = map.visual_slot(ref.key);
    if (slot == nullptr || ref.index >= slot->points.size()) return nullptr;
    VisualPoint& p = slot->points[ref.index];
    return p.id == ref.id ? &p : nullptr;
  }

  /// Selection in an image at camera pose T_G_C (see the file comment): the voxels `keys`
  /// (deduplicated by the caller), patches of `levels` levels, occlusion against `depth` (a
  /// render_sparse_depth() image, or nullptr). One point per cell at most, the closest.
  std::vector<VisibleVisualPoint> select(const VoxelMap& map, const std::vector<VoxelKey>& keys,
                                         const Eigen::Isometry3d& T_G_C, int levels,
                                         const GreyImage* depth,
                                         const PatchScreenOptions& screen) const {
    std::vector<VisibleVisualPoint> best(static_cast<std::size_t>(cells()));
    const Eigen::Isometry3d T_C_G = T_G_C.inverse();
    const Vec3d c_G = T_G_C.translation();
    for (const VoxelKey& key : keys) {
      const VisualPointSlot* slot = map.visual_slot(key);
      if (slot == nullptr) continue;
      for (std::size_t i = 0; i < slot->points.size(); ++i) {
        const VisualPoint& p = slot->points[i];
        const Vec3d p_C = T_C_G * p.p_G;
        if (!PinholeCamera::is_in_front(p_C)) continue;
        const Vec3d ray = p.p_G - c_G;
        if (std::abs(ray.dot(p.n_G)) < kMinWarpViewCosine * ray.norm()) continue;  // edge-on
        const Vec2d uv = camera_.project(p_C, nullptr);
        if (!camera_.in_image(uv, kPatchHalfExtent, levels - 1)) continue;
        if (depth != nullptr &&
            screen_occlusion(depth->view(), uv, p_C.z(), screen) != PatchRejection::kNone) {
          continue;
        }
        VisibleVisualPoint& b = best[static_cast<std::size_t>(cell_of(uv))];
        if (b.point != nullptr && b.depth_m <= p_C.z()) continue;
        b = VisibleVisualPoint{VisualPointRef{key, static_cast<std::uint32_t>(i), p.id}, uv,
                               p_C.z(), cell_of(uv), &p};
      }
    }
    std::vector<VisibleVisualPoint> out;
    for (const VisibleVisualPoint& b : best) {
      if (b.point != nullptr) out.push_back(b);
    }
    return out;
  }

  /// Adds an observation of `p` seen at level-0 pixel uv from T_G_C when the camera moved or
  /// turned enough since its last one (see the file comment); re-chooses the reference and
  /// converges the point at max_observations. Returns true when an observation was added.
  /// `pose_covariance`: the camera pose's (VisualObservation::pose_covariance).
  bool observe(
      VisualPoint& p, const ImagePyramid& pyramid, int levels, const Vec2d& uv,
      const Eigen::Isometry3d& T_G_C, double inv_exposure, std::uint64_t frame,
      const Eigen::Matrix<double, 6, 6>& pose_covariance = Eigen::Matrix<double, 6, 6>::Zero()) {
    if (p.observations.empty()) return false;
    const VisualObservation& last = p.observations.back();
    const Vec3d c = T_G_C.translation();
    const double moved = (c - last.p_G_C).norm();
    const double cos_turn = (p.p_G - c).normalized().dot((p.p_G - last.p_G_C).normalized());
    const double min_cos = std::cos(config_.new_observation_angle_deg * M_PI / 180.0);
    if (moved < config_.new_observation_distance_m && cos_turn > min_cos) return false;
    p.observations.push_back(
        make_observation(pyramid, levels, uv, T_G_C, inv_exposure, frame, pose_covariance));
    ++stats_.observations_added;
    if (static_cast<int>(p.observations.size()) > config_.max_observations) {
      // Full: the oldest observation that is not the reference goes (a sliding window of views).
      const std::size_t drop = p.reference == 0 ? 1 : 0;
      p.observations.erase(p.observations.begin() + static_cast<std::ptrdiff_t>(drop));
      if (p.reference > static_cast<int>(drop)) --p.reference;
      if (!p.converged) ++stats_.points_converged;
      p.converged = true;
    }
    select_reference(p);
    return true;
  }

  /// The observation of `p` whose viewing direction is closest to the one from camera centre
  /// c_G (FAST-LIVO2's getCloseViewObs): the warp A_i^r is first order, the smaller the change
  /// of view the smaller its error, and the less a depth error of the point shows as parallax.
  static const VisualObservation& closest_view(const VisualPoint& p, const Vec3d& c_G) {
    const Vec3d ray = (p.p_G - c_G).normalized();
    std::size_t best = static_cast<std::size_t>(p.reference);
    double best_cos = -2.0;
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      const double c = ray.dot((p.p_G - p.observations[i].p_G_C).normalized());
      if (c > best_cos) best_cos = c, best = i;
    }
    return p.observations[best];
  }

  /// New points from `candidates` (positions and sources; the normal comes from the map plane
  /// each one lies on) in the cells `occupied` leaves free (true: taken by a selected point), at
  /// camera pose T_G_C; occlusion against `depth` when given. Per cell the candidates are tried
  /// in decreasing Shi–Tomasi score until one lies on a map plane (find_plane, 3 tries): the
  /// plane look-up, the costly part, runs for a few candidates per cell only. Returns the number
  /// added. `pose_covariance`: the camera pose's (VisualObservation::pose_covariance).
  std::size_t add_points(
      VoxelMap& map, const std::vector<VisualCandidate>& candidates, std::vector<bool> occupied,
      const ImagePyramid& pyramid, int levels, const Eigen::Isometry3d& T_G_C, double inv_exposure,
      std::uint64_t frame, const GreyImage* depth, const PatchScreenOptions& screen,
      const Eigen::Matrix<double, 6, 6>& pose_covariance = Eigen::Matrix<double, 6, 6>::Zero()) {
    if (pyramid.num_levels() < 1) return 0;
    occupied.resize(static_cast<std::size_t>(cells()), false);
    struct Scored {
      int cell = 0;
      double score = 0.0;
      const VisualCandidate* c = nullptr;
      Vec2d uv = Vec2d::Zero();
    };
    std::vector<Scored> scored;
    const Eigen::Isometry3d T_C_G = T_G_C.inverse();
    const GreyImageView level0 = pyramid.level(0);
    for (const VisualCandidate& cand : candidates) {
      const Vec3d p_C = T_C_G * cand.p_G;
      if (!PinholeCamera::is_in_front(p_C) || p_C.z() > config_.max_depth_m) continue;
      const Vec2d uv = camera_.project(p_C, nullptr);
      if (!camera_.in_image(uv, kPatchHalfExtent, levels - 1)) continue;
      const int cell = cell_of(uv);
      if (occupied[static_cast<std::size_t>(cell)]) continue;
      if (depth != nullptr &&
          screen_occlusion(depth->view(), uv, p_C.z(), screen) != PatchRejection::kNone) {
        continue;
      }
      const double score = shi_tomasi_score(level0, uv);
      if (score >= config_.min_corner_score) scored.push_back(Scored{cell, score, &cand, uv});
    }
    std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
      return a.cell != b.cell ? a.cell < b.cell : a.score > b.score;
    });
    std::size_t added = 0;
    const Mat3d cov = Mat3d::Identity() * (0.03 * 0.03);  // a LiDAR point's σ for the plane gate
    for (std::size_t i = 0; i < scored.size();) {
      const int cell = scored[i].cell;
      std::size_t j = i;
      int tries = 0;
      for (; j < scored.size() && scored[j].cell == cell; ++j) {
        if (tries >= 3) continue;
        ++tries;
        const VisualCandidate& c = *scored[j].c;
        PlaneMatch match;
        if (!map.find_plane(c.p_G, cov, match)) continue;
        if (config_.max_new_points_per_image > 0 &&
            added >= static_cast<std::size_t>(config_.max_new_points_per_image)) {
          return added;
        }
        VisualPointSlot* slot = map.visual_slot(voxel_key_of(c.p_G, map.config().voxel_size_m));
        if (slot == nullptr) continue;  // not a voxel of the geometric map
        if (static_cast<int>(slot->points.size()) >= config_.max_points_per_voxel) {
          ++stats_.voxels_full;
          continue;
        }
        const Vec3d ray = c.p_G - T_G_C.translation();
        if (std::abs(ray.dot(match.normal)) < 2.0 * kMinWarpViewCosine * ray.norm()) continue;
        VisualPoint p;
        p.n_G = match.normal.normalized();
        // The scan point itself, not its projection on the plane: on a rough wall the voxel plane
        // lies centimetres off the surface, and the patch would shift by parallax in later views.
        p.p_G = c.p_G;
        p.source = c.source;
        p.id = ++next_id_;
        p.observations.push_back(make_observation(pyramid, levels, scored[j].uv, T_G_C,
                                                  inv_exposure, frame, pose_covariance));
        p.converged = config_.max_observations <= 1;
        slot->points.push_back(std::move(p));
        ++added;
        ++stats_.points_created;
        ++(c.source == PointSource::kRadar ? stats_.radar_points_created
                                           : stats_.lidar_points_created);
        tries = 3;  // this cell is done
      }
      i = j;
    }
    return added;
  }

 private:
  static const VisualMapConfig& validated(const VisualMapConfig& c) {
    c.validate();
    return c;
  }

  VisualMapConfig config_;
  PinholeCamera camera_;
  int cols_ = 1, rows_ = 1;
  std::uint64_t next_id_ = 0;
  VisualMapStats stats_;
};

/// Every visual point of the map's voxels `keys` (for tests and export).
inline std::size_t count_visual_points(const VoxelMap& map, const std::vector<VoxelKey>& keys) {
  std::size_t n = 0;
  for (const VoxelKey& k : keys) {
    if (const VisualPointSlot* s = map.visual_slot(k)) n += s->points.size();
  }
  return n;
}

}  // namespace fire_livwo
