#pragma once
/// @file The measurement-channel contract of Odometry<State, Channels...> (DESIGN.md, "the
/// odometry over measurement channels"). A channel owns one sensor's stages:
///
///   struct MyChannel {
///     static constexpr ChannelKind kKind = ChannelKind::kRadar;  // which weight it takes
///     static constexpr UpdateStage kStage = UpdateStage::kGeometric;  // when it updates;
///                                                 // geometric: its information enters O_G
///     const char* name() const;
///     // At the predicted state, before the update: undistort with ctx.track, associate, build
///     // the pose information block the detector reads. Fills report; false: no data this frame.
///     bool prepare(const ChannelContext<State>& ctx, ChannelReport& report);
///     void set_weight(double w);                  // from the ModePolicy; 0 switches it off
///     double weight() const;                      // (off: no rows, no map insertion)
///     // The measurement model of IteratedEskf::update() (re-association per iteration).
///     void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc);
///     // After the update: counts, the final noise scale, whether it constrained the state.
///     void finish(const State& x, ChannelReport& report);
///     bool contributed() const;    // it added rows to the last update
///     bool inconsistent() const;   // its residuals reject the whole update (χ² check)
///     // Pose information at the predicted state over (δθ, δp) (raw, before any projection).
///     const Eigen::Matrix<double, 6, 6>& prior_information() const;
///     // Insert this frame's data into the shared map at the posterior (only after a usable
///     // update, and only while its weight is > 0); channels without map data return 0.
///     std::size_t insert(VoxelMap& map, const State& x, const Matrix6& P_pose);
///   };
///
/// The odometry updates in stages (UpdateStage), each on the previous one's posterior: the
/// geometric channels first (the pose against the map), then the velocity channels (wheel,
/// Doppler), then the appearance channels (camera) — odometry.hpp says why.
///
/// Optional, for channels that own augmented state components (ExtendState<NavState, ...>):
///     void initialise(State& x, ComponentSigmas<State>& sigma0) const;  // values, prior σ
///     void process_noise(ComponentSigmas<State>& random_walk) const;    // [unit/√s]
///
/// Optional, for channels of a later stage that need its prior (the previous stage's posterior
/// and its covariance) before the update, e.g. to select and pre-align against it (camera):
///     void begin_update(const State& x, const Covariance& P);
///
/// Optional, for later-stage channels whose information must move the state but not shrink the
/// covariance (camera: its rows re-observe the same map points): when every channel that
/// contributed to a stage returns true, P stays that stage's prior.
///     bool keeps_covariance() const;
///
/// Optional, for geometric channels matched against the same map (odometry.hpp, "one map, one
/// map error"). The channel that models the map's pose error (LiDAR: inherited, map-relative):
///     bool models_map_error() const;   // this frame, its map-error model is in force
///     void accumulate(const State& x, int iteration, InformationAccumulator<State>& acc,
///                     const PoseInformation* shared);  // shared: added before that model
/// and a channel that hands it its pose information instead of adding it itself (radar points):
///     bool pose_information(const State& x, int iteration, PoseInformation& sum);  // adds to sum
///     bool inserts_beside_map_model() const;  // insert() also on frames the first was in use
///
/// No virtual calls: the channels sit in a std::tuple and the odometry folds over them.

#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/fusion/lio_frame.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include <Eigen/Core>
#include <limits>
#include <string>

namespace fire_livwo {

/// The sensor behind a channel; the mode policy weighs channels by kind.
enum class ChannelKind { kLidar = 0, kRadar = 1, kDoppler = 2, kWheel = 3, kCamera = 4 };
/// Number of channel kinds.
inline constexpr int kChannelKinds = 5;

/// Readable name of a channel kind ("lidar", ...).
inline const char* to_string(ChannelKind k) {
  switch (k) {
    case ChannelKind::kLidar:
      return "lidar";
    case ChannelKind::kRadar:
      return "radar";
    case ChannelKind::kDoppler:
      return "doppler";
    case ChannelKind::kWheel:
      return "wheel";
    case ChannelKind::kCamera:
      return "camera";
  }
  return "?";
}

/// When a channel updates; the odometry runs the stages in this order, each an iterated update
/// (eq. 4) on the previous stage's posterior (odometry.hpp says why).
enum class UpdateStage {
  kGeometric = 0,   ///< the pose against the map (LiDAR, radar points); enters O_G
  kVelocity = 1,    ///< velocity and calibration (wheel NHC, Doppler)
  kAppearance = 2,  ///< the camera's photometric rows, last (FAST-LIVO2 order)
};

/// A channel's information on the pose error (δθ, δp) at an iterate, weighted and projected
/// (the IESKF's H and g of that block, the cost and row counts), as handed from one geometric
/// channel to the one that models the map's error.
struct PoseInformation {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();  ///< Σ w JᵀJ
  Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();  ///< Σ w r J
  double cost = 0.0;                                                    ///< Σ w r²
  int rows = 0;                                                         ///< residual rows
};

/// What the odometry hands every channel at the predicted state.
template <class State>
struct ChannelContext {
  const LioFrame* frame = nullptr;   ///< this frame's measurements
  const PoseTrack* track = nullptr;  ///< IMU-rate poses over the frame (for undistortion)
  const State* x = nullptr;          ///< the predicted state at the frame end
  Eigen::Matrix<double, 6, 6> P_pose = Eigen::Matrix<double, 6, 6>::Zero();  ///< its pose block
  /// Its whole covariance (innovation gates of velocity / bias measurements).
  const Eigen::Matrix<double, State::kDof, State::kDof>* P = nullptr;
  const VoxelMap* map = nullptr;  ///< the shared map (read-only before the update)
  /// Lost: associate as far as the pose uncertainty can move a point (find_plane_within).
  bool widen_search = false;
};

/// What one channel did in one frame.
struct ChannelReport {
  ChannelKind kind = ChannelKind::kLidar;  ///< which sensor
  bool has_data = false;                   ///< the frame held usable data for it
  double weight = 0.0;                     ///< weight from the mode policy (0: off)
  int offered = 0;                         ///< residuals offered to the association
  int matched_first = 0;                   ///< associated at the predicted state
  int matched = 0;                         ///< associated at the last iteration
  bool suppressed = false;                 ///< too few matches / too low a ratio: added nothing
  double noise_scale = 1.0;                ///< R inflation from the residuals (≥ 1)
  int dropped_directions = 0;              ///< degeneracy-aware update: directions projected out
  /// The weakest rotation axis (body frame) and translation direction (G) of the channel's
  /// information (degeneracy_projection.hpp), each unit.
  Eigen::Matrix<double, 6, 1> weakest_direction = Eigen::Matrix<double, 6, 1>::Zero();
  double condition = 0.0;  ///< λ_max / λ_min of the translation block
  /// Eigenvalues of the (debiased) rotation and translation Schur complements the projection
  /// decided on, each descending (1/rad², then 1/m²).
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();
  double range_m = 0.0;  ///< characteristic range L of the scaling (m)
  /// Squared Mahalanobis distance of the innovation at the predicted state, for channels that
  /// gate by it (wheel: 3 DoF); NaN when not computed.
  double chi2 = std::numeric_limits<double>::quiet_NaN();
  double prepare_ms = 0.0;  ///< CPU time of prepare() [ms]
  /// The channel's own observability reading and its verdict (camera: O_V and D_V of eqs. (15),
  /// (17)); NaN / false when it has none.
  double observability = std::numeric_limits<double>::quiet_NaN();
  bool degenerate = false;
  std::string reason;  ///< why it added nothing this frame ("" when it did or has no such notion)
  /// Matched / offered at the predicted state (0 without offers).
  double match_ratio() const {
    return offered > 0 ? static_cast<double>(matched_first) / offered : 0.0;
  }
};

}  // namespace fire_livwo
