#pragma once
/// @file Configuration of the camera channel (paper §V-A-1, §V-A-3, eq. (11); FAST-LIVO2's
/// sparse direct visual update) and of its visual map. Units in the key names; docs/vision.md
/// lists every key with its default.

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/detect/visual_degeneracy.hpp>
#include <fire_livwo/vision/colour_map.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/visual_map.hpp>

#include <cmath>

namespace fire_livwo {

/// Everything the camera channel needs besides the rig (intrinsics and extrinsics).
struct CameraChannelConfig {
  /// Pyramid levels, coarse to fine (FAST-LIVO2: 3; ≤ 4, the visual map stores that many).
  int levels = 3;
  /// Gauss–Newton iterations on each coarse level (levels − 1 … 1) before the filter's update on
  /// level 0 (FAST-LIVO2 iterates each level to convergence; 3 suffice from the LiDAR posterior).
  int coarse_iterations = 3;
  /// Photometric noise σ of a patch pixel [grey levels] (FAST-LIVO2: σ² = 100).
  double sigma_grey = 10.0;
  /// Nuisances of a patch, marginalised (vision/patch_information.hpp); 0 leaves one out, all 0
  /// (the default) treats the 64 pixels as independent (FAST-LIVO2). The gain matters under the
  /// robot's own lamps: a wall point brightens as the robot approaches it, and read as motion
  /// that biased the camera's forward position by −5.7 mm a frame at the truth (rms 19 mm; with
  /// σ_γ 0.2 −0.4 mm, rms 5.6 mm; test_camera_truth on textured_corridor). Off by default: on
  /// the `mine` they did not help (docs/vision.md); config/camera_clear_corridor.yaml
  /// turns them on.
  /// σ of a position error common to the patch's pixels [level-0 px] (the map point's depth and
  /// plane, the affine warp, blur): a patch informs at most as an image point with this σ.
  double patch_position_sigma_px = 0.0;
  /// σ of a relative gain of the current patch [-] (robot-mounted lamps light a point ∝ 1/d²;
  /// smoke attenuates the texture): brightness changes are not read as motion.
  double patch_gain_sigma = 0.0;
  /// σ of an offset of the current patch [grey levels] (the smoke's veil, stray light).
  double patch_offset_sigma_grey = 0.0;
  /// Fewer valid patches than this: no visual update.
  int min_patches = 10;
  /// Map points used per image at most (the grid already bounds them; FAST-LIVO2: ≈ 400).
  int max_patches = 400;
  /// The visual update moves the state; true also lets its information shrink the covariance.
  /// Off by default: against a map taken as exact or as an error independent of the prior
  /// (map_error_inherited false) the patches re-observe the same map points frame after frame,
  /// and a covariance sharpened by them left the next frames' LiDAR update too little say
  /// (docs/vision.md). With map_error_inherited P cannot fall below the views' own covariance,
  /// and on a clear, geometrically weak corridor that made LIV beat LIO; in the `mine`'s smoke
  /// it did not (docs/vision.md, "The lamps and the inherited map error"). false: the
  /// covariance stays the stage's prior, the LiDAR and velocity posterior.
  bool update_covariance = false;
  /// The visual map's pose error enters the camera's information: the map points were placed at
  /// earlier posteriors, so the photometric rows measure the pose relative to a map about as
  /// uncertain as the pose (P_m ≈ the stage prior's pose block). The rows then inform as a pose
  /// measurement with covariance H⁻¹ + P_m (H their information), never more than the map
  /// allows — the LiDAR channel's inherited map error likewise (lidar_channel.hpp). Off, the rows
  /// are exact against the map.
  bool map_error = true;
  /// With map_error: the map's error is the pose covariance each view the patches were warped
  /// from was taken with (VisualObservation::pose_covariance), moved to the current body; its
  /// position is inherited by the pose (the rows measure what grew since those views: P stays at
  /// least that view's and grows like an odometry's drift; fusion/map_error_model.hpp), its
  /// rotation independent — the LiDAR channel's model. Meant with update_covariance. false (the
  /// default): P_m is the stage prior's pose block, independent (Woodbury: H⁻¹ + P_m).
  bool map_error_inherited = false;
  /// The rows inform the tilt (roll and pitch) too (the default). false: their rotation columns
  /// keep only the world-yaw direction u = R_G_Iᵀ e_z (J_θ ← J_θ u uᵀ): the camera measures the
  /// attitude against views taken at the filter's own earlier attitude, and gravity observes the
  /// tilt absolutely. With update_covariance and the inherited map error, the camera's tilt
  /// information, counted every frame, pinned the tilt 4–6 mrad off within a second of the start
  /// (σ 1 mrad) on textured_corridor, and the gravity leak g·δφ then drove the velocity.
  bool inform_tilt = true;
  /// Innovation gate on the visual correction: its squared Mahalanobis distance against the
  /// prior pose covariance above this rejects the whole visual update (22.5: χ²₆ at 99.9 %).
  double gate_chi2 = 22.5;
  /// Prior σ of the inverse exposure τ at initialisation (τ₀ = 1).
  double inv_exposure_prior_sigma = 0.1;
  /// Random walk of τ [1/√s] (AugmentedProcessModel): gain and illumination drift.
  double inv_exposure_random_walk = 0.05;
  /// Use the recorded exposure time (Image::exposure_s) as a prior on τ: τ ≈ e_first / e_image.
  bool use_recorded_exposure = true;
  /// σ of that prior, relative to τ [-] (auto-exposure timing and sensor gain).
  double recorded_exposure_sigma = 0.05;
  /// Added to every image stamp to put it on the IMU clock [s].
  double time_offset_s = 0.0;
  /// Patch rejection (clipping, texture, occlusion, outliers; vision/patch_screen.hpp).
  PatchScreenOptions screen;
  /// The visual map.
  VisualMapConfig map;
  /// The coloured point-cloud map built from the scans at the posterior and the images
  /// (vision/colour_map.hpp); `run` writes it as DIR/map_coloured.pcd.
  ColourMapConfig colour_map;
  /// The dark-channel detector run on every image (O_V, D_V; paper §V-C-1), with a local
  /// airlight over a quarter of the image: the robot carries its lamps, and against one global
  /// airlight the lamp-lit veil of `smoke` (β = 1/m) read O_V ≥ 0.43 (never D_V); locally it
  /// reads 0.19 there and 0.60–0.73 in the clear tunnel (docs/detect.md).
  VisualDegeneracyConfig detector = lamp_lit_detector();

  static VisualDegeneracyConfig lamp_lit_detector() {
    VisualDegeneracyConfig d;
    d.airlight_window_fraction = 0.25;
    return d;
  }

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "CameraChannelConfig";
    const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
    detail::require(levels >= 1 && levels <= 4, kOwner, "levels", levels, "must be in [1, 4]");
    detail::require(coarse_iterations >= 0 && coarse_iterations <= 20, kOwner, "coarse_iterations",
                    coarse_iterations, "must be in [0, 20]");
    detail::require(pos(sigma_grey), kOwner, "sigma_grey", sigma_grey, "must be finite and > 0");
    detail::require(std::isfinite(patch_position_sigma_px) && patch_position_sigma_px >= 0.0,
                    kOwner, "patch_position_sigma_px", patch_position_sigma_px,
                    "must be finite and >= 0 [px]");
    detail::require(std::isfinite(patch_gain_sigma) && patch_gain_sigma >= 0.0, kOwner,
                    "patch_gain_sigma", patch_gain_sigma, "must be finite and >= 0");
    detail::require(std::isfinite(patch_offset_sigma_grey) && patch_offset_sigma_grey >= 0.0,
                    kOwner, "patch_offset_sigma_grey", patch_offset_sigma_grey,
                    "must be finite and >= 0 [grey levels]");
    detail::require(min_patches >= 1, kOwner, "min_patches", min_patches, "must be >= 1");
    detail::require(max_patches >= min_patches, kOwner, "max_patches", max_patches,
                    "must be >= min_patches");
    detail::require(pos(gate_chi2), kOwner, "gate_chi2", gate_chi2, "must be finite and > 0");
    detail::require(pos(inv_exposure_prior_sigma), kOwner, "inv_exposure_prior_sigma",
                    inv_exposure_prior_sigma, "must be finite and > 0");
    detail::require(std::isfinite(inv_exposure_random_walk) && inv_exposure_random_walk >= 0.0,
                    kOwner, "inv_exposure_random_walk", inv_exposure_random_walk,
                    "must be finite and >= 0");
    detail::require(pos(recorded_exposure_sigma), kOwner, "recorded_exposure_sigma",
                    recorded_exposure_sigma, "must be finite and > 0");
    detail::require(std::isfinite(time_offset_s), kOwner, "time_offset_s", time_offset_s,
                    "must be finite");
    detail::require(pos(screen.max_mean_sq_residual), kOwner, "screen.max_mean_sq_residual",
                    screen.max_mean_sq_residual, "must be finite and > 0");
    map.validate();
    colour_map.validate();
    detector.validate();
  }
};

}  // namespace fire_livwo
