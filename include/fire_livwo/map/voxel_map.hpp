#pragma once
/// @file The adaptive octree voxel map (VoxelMap, Yuan et al. 2022; FAST-LIVO2 `voxel_map.cpp`;
/// paper §V-A: one map for LiDAR and radar points, root voxel 0.5 m).
///
/// Root voxels live in a hash map keyed by their integer coordinates (voxel_key.hpp). Each holds an
/// octree that splits a node while its points are not planar (down to max_layer); planar leaves
/// carry a plane Π = (n, q, Σ_{n,q}) refitted every refit_every_points new points and frozen at
/// max_points_per_node. Points keep their sensor-only covariance for the fit; the scan-pose term
/// is summed per node and carried once per plane (Plane::pose_covariance). find_plane()
/// associates a point with the most likely plane of its root voxel, or — when none passes the
/// gate — of the neighbouring voxels across the faces it is close to. update_local_map() keeps
/// memory bounded by dropping voxels far from the robot.
///
/// Thread safety: const member functions (find_plane, export, stats) may run concurrently with
/// each other; nothing may run concurrently with a non-const one.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <fire_livwo/map/detail/octree_node.hpp>
#include <fire_livwo/map/detail/voxel_table.hpp>
#include <fire_livwo/map/map_point.hpp>
#include <fire_livwo/map/plane.hpp>
#include <fire_livwo/map/plane_match.hpp>
#include <fire_livwo/map/point_noise.hpp>
#include <fire_livwo/map/visual_point_slot.hpp>
#include <fire_livwo/map/voxel_key.hpp>
#include <fire_livwo/map/voxel_map_config.hpp>

namespace fire_livwo {

/// Outcome of an insertion: how many points went in and why the others did not.
struct InsertResult {
  std::size_t inserted = 0;              ///< stored in a node
  std::size_t dropped_non_finite = 0;    ///< NaN/Inf position or covariance (or sensor point)
  std::size_t dropped_zero_range = 0;    ///< closer than min_range_m to the sensor (insert_scan)
  std::size_t dropped_out_of_range = 0;  ///< a coordinate beyond max_abs_coordinate_m
  std::size_t skipped_frozen = 0;        ///< valid, but its node is frozen (mature plane)

  /// Points rejected as bad input (non-finite, zero range, out of range).
  std::size_t dropped() const {
    return dropped_non_finite + dropped_zero_range + dropped_out_of_range;
  }
  /// Adds the counts of `o`.
  InsertResult& operator+=(const InsertResult& o) {
    inserted += o.inserted;
    dropped_non_finite += o.dropped_non_finite;
    dropped_zero_range += o.dropped_zero_range;
    dropped_out_of_range += o.dropped_out_of_range;
    skipped_frozen += o.skipped_frozen;
    return *this;
  }
};

/// Outcome of VoxelMap::update_local_map.
struct SlideResult {
  bool moved = false;              ///< the local-map centre moved (voxels were checked)
  std::size_t voxels_removed = 0;  ///< root voxels dropped
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< local-map centre after the call (m)
};

/// Size figures of the map (for memory monitoring and tests).
struct VoxelMapStats {
  std::size_t root_voxels = 0;         ///< root voxels alive
  std::size_t nodes = 0;               ///< octree nodes alive (roots included)
  std::size_t node_pool_capacity = 0;  ///< node slots allocated (alive + free), the memory peak
  std::size_t planes = 0;              ///< planar leaves
  std::size_t points = 0;              ///< stored points
  std::size_t voxels_created = 0;      ///< root voxels ever created
  std::size_t voxels_removed = 0;      ///< root voxels ever dropped by the sliding window
};

/// A plane as exported by VoxelMap::export_planes: the fit and where it lives.
struct ExportedPlane {
  Plane plane;                                            ///< the fit (is_plane is true)
  VoxelKey voxel;                                         ///< root voxel
  int layer = 0;                                          ///< octree layer (0 = root)
  Eigen::Vector3d node_center = Eigen::Vector3d::Zero();  ///< centre of its node (m)
  double node_half_size_m = 0.0;                          ///< half edge of its node (m)
};

/// Adaptive octree voxel map with plane uncertainty; see the file comment.
class VoxelMap {
 public:
  /// Builds an empty map. Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit VoxelMap(const VoxelMapConfig& config = VoxelMapConfig{})
      : config_(config), gate_(config.gate()) {
    validate(config_);
  }

  /// The configuration in use.
  const VoxelMapConfig& config() const { return config_; }

  /// Inserts one world-frame point with covariance. Non-finite or out-of-range points are
  /// dropped and counted, never stored. The point's node is refitted when due.
  InsertResult insert(const MapPoint& point) {
    const InsertResult r = place(point);
    settle();
    return r;
  }

  /// Inserts world-frame points with covariance as one batch: every point is placed in its leaf
  /// first, then each touched leaf is refitted (and split) once if due — VoxelMap's
  /// `buildVoxelMap` order, and one plane fit per node per batch instead of one every
  /// refit_every_points points. A leaf that reaches max_points_per_node during the batch is settled
  /// at once (frozen if planar, split otherwise), so memory stays bounded whatever the batch size.
  InsertResult insert(const MapPoint* points, std::size_t count) {
    InsertResult r;
    for (std::size_t i = 0; i < count; ++i) r += place(points[i]);
    settle();
    return r;
  }

  /// Inserts world-frame points with covariance; see insert(const MapPoint&).
  InsertResult insert(const std::vector<MapPoint>& points) {
    return insert(points.data(), points.size());
  }

  /// Inserts a sensor-frame scan: each point p_S gets the covariance of `noise` (LidarNoiseModel
  /// or RadarNoiseModel, which also sets the source tag), is moved into G with `pose` and its
  /// covariance propagated (point_noise.hpp): the sensor part is stored with the point, the pose
  /// part (pose.cov_pose) is carried once by the plane the point ends up in. Non-finite points and
  /// points closer than min_range_m are dropped and counted. One batch, as insert(const MapPoint*,
  /// std::size_t).
  template <typename NoiseModel>
  InsertResult insert_scan(const Eigen::Vector3d* points_S, std::size_t count,
                           const NoiseModel& noise, const ScanPose& pose) {
    InsertResult r;
    const detail::ScanToWorld to_G(pose);
    for (std::size_t i = 0; i < count; ++i) {
      const Eigen::Vector3d& p_S = points_S[i];
      if (!p_S.allFinite()) {
        ++r.dropped_non_finite;
        continue;
      }
      const double range = p_S.norm();
      if (!(range >= config_.min_range_m) || range == 0.0) {
        ++r.dropped_zero_range;
        continue;
      }
      r += place(to_G(p_S, noise.covariance(p_S), NoiseModel::kSource));
    }
    settle();
    return r;
  }

  /// Inserts a sensor-frame scan; see insert_scan(const Eigen::Vector3d*, ...).
  template <typename NoiseModel>
  InsertResult insert_scan(const std::vector<Eigen::Vector3d>& points_S, const NoiseModel& noise,
                           const ScanPose& pose) {
    return insert_scan(points_S.data(), points_S.size(), noise, pose);
  }

  /// Nearest-plane query. Among the planes of the root voxel of `p_G` that pass the gate
  /// (plane_match.hpp) picks the most likely one; if there is none, does the same over the
  /// neighbouring root voxels across the faces that `p_G` is within neighbor_margin_m of (and the
  /// edge/corner voxels between those faces). Returns false (and leaves `match` untouched) when no
  /// plane passes or the input is not finite. No heap allocation.
  bool find_plane(const Eigen::Vector3d& p_G, const Eigen::Matrix3d& cov_p_G,
                  PlaneMatch& match) const {
    if (!p_G.allFinite() || !cov_p_G.allFinite() ||
        p_G.cwiseAbs().maxCoeff() > config_.max_abs_coordinate_m) {
      return false;
    }
    const double vs = config_.voxel_size_m;
    const VoxelKey key = voxel_key_of(p_G, vs);
    Best best;
    search_voxel(key, p_G, cov_p_G, best);
    bool from_neighbor = false;
    if (best.plane == nullptr && config_.neighbor_margin_m > 0.0) {
      // Position inside the voxel in metres, compared with a margin in metres (VoxelMap and
      // FAST-LIVO2 compare voxel-unit coordinates with metre-unit centres here).
      const Eigen::Vector3d local = p_G - voxel_min_corner(key, vs);
      const double m = config_.neighbor_margin_m;
      std::int64_t step[3];
      for (int a = 0; a < 3; ++a) step[a] = local[a] < m ? -1 : (local[a] > vs - m ? 1 : 0);
      for (int mask = 1; mask < 8; ++mask) {
        VoxelKey nk = key;
        bool usable = true;
        for (int a = 0; a < 3 && usable; ++a) {
          if ((mask >> a) & 1) {
            usable = step[a] != 0;
            (a == 0 ? nk.x : a == 1 ? nk.y : nk.z) += step[a];
          }
        }
        if (usable) search_voxel(nk, p_G, cov_p_G, best);
      }
      from_neighbor = best.plane != nullptr;
    }
    if (best.plane == nullptr) return false;
    fill(best, from_neighbor, match);
    return true;
  }

  /// Wide nearest-plane query: the most likely gated plane over every root voxel that intersects
  /// the cube of half-edge `radius_m` (m) around `p_G` — for associations under a large pose
  /// uncertainty (e.g. the first iterations of a registration from a rough guess), where the
  /// right plane may lie several voxels away. No preference for the home voxel; from_neighbor
  /// says whether the plane lies outside it. radius_m ≤ 0 searches the home voxel only. Cost:
  /// (2·radius_m/voxel_size_m + 1)³ voxel look-ups at most, so keep the radius to a few voxels.
  /// Returns false (match untouched) when no plane passes or the input is not finite.
  bool find_plane_within(const Eigen::Vector3d& p_G, const Eigen::Matrix3d& cov_p_G,
                         double radius_m, PlaneMatch& match) const {
    if (!p_G.allFinite() || !cov_p_G.allFinite() || !std::isfinite(radius_m) ||
        p_G.cwiseAbs().maxCoeff() + std::max(radius_m, 0.0) > config_.max_abs_coordinate_m) {
      return false;
    }
    const double vs = config_.voxel_size_m;
    const VoxelKey home = voxel_key_of(p_G, vs);
    const double r = std::max(radius_m, 0.0);
    const VoxelKey lo = voxel_key_of(p_G - Eigen::Vector3d::Constant(r), vs);
    const VoxelKey hi = voxel_key_of(p_G + Eigen::Vector3d::Constant(r), vs);
    Best best;
    for (std::int64_t x = lo.x; x <= hi.x; ++x) {
      for (std::int64_t y = lo.y; y <= hi.y; ++y) {
        for (std::int64_t z = lo.z; z <= hi.z; ++z)
          search_voxel(VoxelKey{x, y, z}, p_G, cov_p_G, best);
      }
    }
    if (best.plane == nullptr) return false;
    fill(best, best.voxel != home, match);
    return true;
  }

  /// Nearest-plane query for a MapPoint, gated with its total covariance (sensor + pose term);
  /// see find_plane(const Eigen::Vector3d&, ...).
  bool find_plane(const MapPoint& point, PlaneMatch& match) const {
    return find_plane(point.p_G, point.total_covariance(), match);
  }

  /// Sliding local map. When the robot at `p_G_robot` is farther than slide_threshold_m from the
  /// local-map centre (or on the first call), the centre moves to the robot and every root voxel
  /// whose centre is more than local_map_half_size_m from it along any axis is dropped and its
  /// memory returned to the node pool. A non-finite position changes nothing.
  SlideResult update_local_map(const Eigen::Vector3d& p_G_robot) {
    SlideResult r;
    if (!p_G_robot.allFinite()) {
      r.center = center_;
      return r;
    }
    if (has_center_ && (p_G_robot - center_).norm() <= config_.slide_threshold_m) {
      r.center = center_;
      return r;
    }
    center_ = p_G_robot;
    has_center_ = true;
    r.moved = true;
    r.center = center_;
    const double h = config_.local_map_half_size_m;
    r.voxels_removed = roots_.erase_if([&](const VoxelKey& key, const RootVoxel& root) {
      const Eigen::Vector3d c = voxel_center(key, config_.voxel_size_m);
      if ((c - center_).cwiseAbs().maxCoeff() <= h) return false;
      free_subtree(root.node);
      return true;
    });
    voxels_removed_ += r.voxels_removed;
    return r;
  }

  /// Removes everything (the configuration and the counters of created/removed voxels stay).
  void clear() {
    roots_.clear();
    nodes_.clear();
    queued_.clear();
    free_head_ = detail::kNoNode;
    has_center_ = false;
  }

  /// Makes room for about `points` points (node pool and voxel table), so that building a map of
  /// known size does not reallocate. Optional.
  void reserve(std::size_t points) {
    const std::size_t per_node = static_cast<std::size_t>(config_.min_points_to_fit_at(0)) + 1;
    nodes_.reserve(nodes_.size() + points / per_node + 16);
    roots_.reserve(roots_.size() + points / per_node + 16);
  }

  /// Number of root voxels alive.
  std::size_t num_voxels() const { return roots_.size(); }

  /// True if the root voxel `key` exists.
  bool contains(const VoxelKey& key) const { return roots_.find(key) != nullptr; }

  /// The visual-map slot of root voxel `key`, or nullptr if the voxel does not exist.
  VisualPointSlot* visual_slot(const VoxelKey& key) {
    RootVoxel* root = roots_.find(key);
    return root == nullptr ? nullptr : &root->visual;
  }
  /// The visual-map slot of root voxel `key`, or nullptr if the voxel does not exist.
  const VisualPointSlot* visual_slot(const VoxelKey& key) const {
    const RootVoxel* root = roots_.find(key);
    return root == nullptr ? nullptr : &root->visual;
  }

  /// Size figures (walks the whole map: O(nodes)).
  VoxelMapStats stats() const {
    VoxelMapStats s;
    s.root_voxels = roots_.size();
    s.node_pool_capacity = nodes_.size();
    s.voxels_created = voxels_created_;
    s.voxels_removed = voxels_removed_;
    for_each_leaf([&](const detail::OctreeNode& n, const VoxelKey&) {
      s.points += n.points.size();
      if (n.fitted && n.plane.is_plane) ++s.planes;
    });
    std::size_t free_nodes = 0;
    for (detail::NodeIndex i = free_head_; i != detail::kNoNode;
         i = nodes_[static_cast<std::size_t>(i)].next_free) {
      ++free_nodes;
    }
    s.nodes = nodes_.size() - free_nodes;
    return s;
  }

  /// All stored points (position and source).
  std::vector<ExportedPoint> export_points() const {
    std::vector<ExportedPoint> out;
    for_each_leaf([&](const detail::OctreeNode& n, const VoxelKey&) {
      for (const auto& p : n.points) out.push_back(ExportedPoint{p.p_G, p.source});
    });
    return out;
  }

  /// All planes that find_plane() can return, with their voxel, layer and node.
  std::vector<ExportedPlane> export_planes() const {
    std::vector<ExportedPlane> out;
    for_each_leaf([&](const detail::OctreeNode& n, const VoxelKey& key) {
      if (n.fitted && n.plane.is_plane) {
        out.push_back(ExportedPlane{n.plane, key, n.layer, n.center, n.half_size_m});
      }
    });
    return out;
  }

 private:
  struct RootVoxel {
    detail::NodeIndex node = detail::kNoNode;
    VisualPointSlot visual;
  };
  struct Best {
    const Plane* plane = nullptr;
    double distance_m = 0.0;
    double sigma_sq_m2 = 0.0;
    double likelihood = -1.0;
    VoxelKey voxel;
    int layer = 0;
  };

  static void fill(const Best& best, bool from_neighbor, PlaneMatch& match) {
    match.normal = best.plane->normal;
    match.center = best.plane->center;
    match.plane_covariance = best.plane->covariance;
    match.plane_pose_variance_m2 = best.plane->pose_variance_m2;
    match.plane_pose_covariance = best.plane->pose_covariance;
    match.plane_pose_rotation_covariance = best.plane->pose_rotation_covariance;
    match.plane_pose_rotation_position_covariance = best.plane->pose_rotation_position_covariance;
    match.distance_m = best.distance_m;
    match.sigma_sq_m2 = best.sigma_sq_m2;
    match.likelihood = best.likelihood;
    match.voxel = best.voxel;
    match.layer = best.layer;
    match.from_neighbor = from_neighbor;
  }

  detail::OctreeNode& node(detail::NodeIndex i) { return nodes_[static_cast<std::size_t>(i)]; }
  const detail::OctreeNode& node(detail::NodeIndex i) const {
    return nodes_[static_cast<std::size_t>(i)];
  }

  detail::NodeIndex alloc_node() {
    if (free_head_ != detail::kNoNode) {
      const detail::NodeIndex i = free_head_;
      free_head_ = node(i).next_free;
      node(i) = detail::OctreeNode{};
      return i;
    }
    nodes_.emplace_back();
    return static_cast<detail::NodeIndex>(nodes_.size() - 1);
  }

  void free_subtree(detail::NodeIndex root) {
    free_stack_.clear();
    free_stack_.push_back(root);
    while (!free_stack_.empty()) {
      const detail::NodeIndex i = free_stack_.back();
      free_stack_.pop_back();
      for (const detail::NodeIndex c : node(i).children) {
        if (c != detail::kNoNode) free_stack_.push_back(c);
      }
      node(i) = detail::OctreeNode{};  // releases the point buffer
      node(i).next_free = free_head_;
      free_head_ = i;
    }
  }

  detail::NodeIndex child_of(detail::NodeIndex parent, int octant) {
    detail::NodeIndex c = node(parent).children[static_cast<std::size_t>(octant)];
    if (c != detail::kNoNode) return c;
    c = alloc_node();  // may reallocate nodes_: no references held across this call
    const detail::OctreeNode& p = node(parent);
    detail::OctreeNode& n = node(c);
    n.center = p.child_center(octant);
    n.half_size_m = 0.5 * p.half_size_m;
    n.layer = p.layer + 1;
    node(parent).children[static_cast<std::size_t>(octant)] = c;
    return c;
  }

  /// Validates `point` and stores it in its leaf without refitting; the leaf is queued for
  /// settle(). Frozen or full leaves refuse it (skipped_frozen).
  InsertResult place(const MapPoint& point) {
    InsertResult r;
    if (!point.p_G.allFinite() || !point.cov_G.allFinite() || !point.cov_pose_G.allFinite() ||
        !point.cov_rot_G.allFinite() || !point.cov_rot_pos_G.allFinite()) {
      ++r.dropped_non_finite;
      return r;
    }
    if (point.p_G.cwiseAbs().maxCoeff() > config_.max_abs_coordinate_m) {
      ++r.dropped_out_of_range;
      return r;
    }
    const VoxelKey key = voxel_key_of(point.p_G, config_.voxel_size_m);
    const RootVoxel* found = roots_.find(key);
    if (found == nullptr) {
      const detail::NodeIndex idx = alloc_node();
      detail::OctreeNode& root = nodes_[static_cast<std::size_t>(idx)];
      root.center = voxel_center(key, config_.voxel_size_m);
      root.half_size_m = 0.5 * config_.voxel_size_m;
      root.layer = 0;
      found = roots_.try_emplace(key, RootVoxel{idx, VisualPointSlot{}}).first;
      ++voxels_created_;
    }
    detail::NodeIndex idx = found->node;
    while (node(idx).split) idx = child_of(idx, node(idx).octant_of(point.p_G));
    detail::OctreeNode& n = node(idx);
    if (n.frozen || static_cast<int>(n.points.size()) >= config_.max_points_per_node) {
      ++r.skipped_frozen;
      return r;
    }
    n.points.push_back(
        detail::StoredPoint{point.p_G, detail::CompactCovariance::from(point.cov_G), point.source});
    if (config_.carry_pose_covariance) {
      n.pose_cov_sum += point.cov_pose_G;
      n.rot_cov_sum += point.cov_rot_G;
      n.rot_pos_cov_sum += point.cov_rot_pos_G;
    }
    ++n.new_points;
    if (!n.queued) {
      n.queued = true;
      queued_.push_back(idx);
    }
    ++r.inserted;
    // A leaf that fills up mid-batch is settled at once: it freezes if planar, or splits so that
    // the rest of the batch goes to its children instead of being refused.
    if (static_cast<int>(n.points.size()) >= config_.max_points_per_node) settle_node(idx);
    return r;
  }

  /// Refits (and splits) the leaf `idx` if its refit is due, then freezes it if full.
  void settle_node(detail::NodeIndex idx) {
    const detail::OctreeNode& n = node(idx);
    if (n.split) return;
    const auto count = static_cast<int>(n.points.size());
    const bool due = n.fitted ? (n.new_points >= config_.refit_every_points ||
                                 count >= config_.max_points_per_node)
                              : count > config_.min_points_to_fit_at(n.layer);
    if (due) refit(idx);
    freeze_if_full(idx);
  }

  /// Refits (and splits) every leaf queued by place() whose refit is due, then freezes full ones.
  void settle() {
    for (const detail::NodeIndex idx : queued_) {
      node(idx).queued = false;
      settle_node(idx);
    }
    queued_.clear();
  }

  void freeze_if_full(detail::NodeIndex idx) {
    detail::OctreeNode& n = node(idx);
    if (!n.split && static_cast<int>(n.points.size()) >= config_.max_points_per_node) {
      n.frozen = true;
      n.points.shrink_to_fit();
    }
  }

  void refit(detail::NodeIndex idx) {
    detail::OctreeNode& n = node(idx);
    n.plane = fit_plane(n.points.data(), n.points.size(), config_.planarity());
    if (n.plane.is_plane && !n.points.empty()) {
      // The mean pose term, not divided by N: the points share their scans' pose errors.
      const double inv_n = 1.0 / static_cast<double>(n.points.size());
      n.plane.pose_covariance = n.pose_cov_sum * inv_n;
      n.plane.pose_rotation_covariance = n.rot_cov_sum * inv_n;
      n.plane.pose_rotation_position_covariance = n.rot_pos_cov_sum * inv_n;
      n.plane.pose_variance_m2 = n.plane.normal.dot(n.plane.pose_covariance * n.plane.normal);
    }
    n.fitted = true;
    n.new_points = 0;
    if (!n.plane.is_plane && n.layer < config_.max_layer) split(idx);
  }

  /// Turns a non-planar node into an inner node; its points move to the children, which are
  /// fitted (and split further) when they hold enough points. VoxelMap drops the points of a node
  /// whose plane turns non-planar on a refit; here they are kept.
  void split(detail::NodeIndex idx) {
    std::vector<detail::StoredPoint> pts;
    pts.swap(node(idx).points);
    node(idx).split = true;
    node(idx).plane.is_plane = false;
    // The per-point pose terms are not stored: each child inherits the parent's mean pose term
    // for the points it receives (the pose term varies little across one voxel).
    const double inv_n = pts.empty() ? 0.0 : 1.0 / static_cast<double>(pts.size());
    const Eigen::Matrix3d pose_mean = node(idx).pose_cov_sum * inv_n;
    const Eigen::Matrix3d rot_mean = node(idx).rot_cov_sum * inv_n;
    const Eigen::Matrix3d rot_pos_mean = node(idx).rot_pos_cov_sum * inv_n;
    node(idx).pose_cov_sum.setZero();
    node(idx).rot_cov_sum.setZero();
    node(idx).rot_pos_cov_sum.setZero();
    for (const auto& p : pts) {
      const detail::NodeIndex c = child_of(idx, node(idx).octant_of(p.p_G));
      node(c).points.push_back(p);
      node(c).pose_cov_sum += pose_mean;
      node(c).rot_cov_sum += rot_mean;
      node(c).rot_pos_cov_sum += rot_pos_mean;
      ++node(c).new_points;
    }
    for (std::size_t o = 0; o < 8; ++o) {
      const detail::NodeIndex c = node(idx).children[o];
      if (c == detail::kNoNode) continue;
      if (static_cast<int>(node(c).points.size()) > config_.min_points_to_fit_at(node(c).layer)) {
        refit(c);
      }
      freeze_if_full(c);
    }
  }

  void search_voxel(const VoxelKey& key, const Eigen::Vector3d& p, const Eigen::Matrix3d& cov,
                    Best& best) const {
    const RootVoxel* root = roots_.find(key);
    if (root != nullptr) search_node(root->node, key, p, cov, best);
  }

  void search_node(detail::NodeIndex idx, const VoxelKey& key, const Eigen::Vector3d& p,
                   const Eigen::Matrix3d& cov, Best& best) const {
    const detail::OctreeNode& n = node(idx);
    if (n.split) {
      for (const detail::NodeIndex c : n.children) {
        if (c != detail::kNoNode) search_node(c, key, p, cov, best);
      }
      return;
    }
    double d = 0.0, s2 = 0.0;
    if (!n.fitted || !gate_plane(n.plane, p, cov, gate_, d, s2)) return;
    const double like = match_likelihood(d, s2);
    if (like > best.likelihood) {
      best.plane = &n.plane;
      best.distance_m = d;
      best.sigma_sq_m2 = s2;
      best.likelihood = like;
      best.voxel = key;
      best.layer = n.layer;
    }
  }

  /// Calls f(leaf, root key) for every leaf (node that is not split) of every root voxel.
  template <typename F>
  void for_each_leaf(F&& f) const {
    std::vector<detail::NodeIndex> stack;
    roots_.for_each([&](const VoxelKey& key, const RootVoxel& root) {
      stack.push_back(root.node);
      while (!stack.empty()) {
        const detail::NodeIndex i = stack.back();
        stack.pop_back();
        const detail::OctreeNode& n = node(i);
        if (n.split) {
          for (const detail::NodeIndex c : n.children) {
            if (c != detail::kNoNode) stack.push_back(c);
          }
        } else {
          f(n, key);
        }
      }
    });
  }

  VoxelMapConfig config_;
  MatchGate gate_;
  detail::VoxelTable<RootVoxel> roots_;
  std::vector<detail::OctreeNode> nodes_;
  detail::NodeIndex free_head_ = detail::kNoNode;
  std::vector<detail::NodeIndex> free_stack_;
  std::vector<detail::NodeIndex> queued_;  // leaves placed into since the last settle()
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  bool has_center_ = false;
  std::size_t voxels_created_ = 0;
  std::size_t voxels_removed_ = 0;
};

}  // namespace fire_livwo
