// The odometry configuration file (see odometry_config_io.hpp). Every key is declared once, in
// visit_config(): its section, type, bounds, unit and meaning. The reader, the writer and the
// key listing (docs/configuration.md, config/odometry.yaml) are visitors of that one list, so
// they cannot disagree about which keys exist.
#include <fire_livwo/io/odometry_config_io.hpp>

#include <climits>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "strict_yaml.hpp"
#include "text_util.hpp"

namespace fire_livwo {
namespace {

using io_detail::format_double;
using io_detail::yaml_text;
using io_detail::YamlMap;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The values a number may take (finite always).
struct Bounds {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;  ///< lo itself refused
  bool hi_open = false;  ///< hi itself refused

  bool contains(double v) const {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string text() const {
    if (std::isinf(lo) && std::isinf(hi)) return "must be a finite number";
    if (std::isinf(hi))
      return std::string("must be ") + (lo_open ? "> " : ">= ") + format_double(lo);
    return std::string("must be in ") + (lo_open ? "(" : "[") + format_double(lo) + ", " +
           format_double(hi) + (hi_open ? ")" : "]");
  }
};
Bounds finite() { return {}; }
Bounds at_least(double lo) { return {lo, kInf}; }
Bounds above(double lo) { return {lo, kInf, true}; }
Bounds closed(double lo, double hi) { return {lo, hi}; }
Bounds left_open(double lo, double hi) { return {lo, hi, true, false}; }
Bounds right_open(double lo, double hi) { return {lo, hi, false, true}; }
Bounds open(double lo, double hi) { return {lo, hi, true, true}; }

/// The values an integer may take.
struct IntBounds {
  int lo = INT_MIN;
  int hi = INT_MAX;
  std::string text() const {
    if (hi == INT_MAX) return "must be an integer >= " + std::to_string(lo);
    return "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
};
IntBounds int_at_least(int lo) { return {lo, INT_MAX}; }
IntBounds int_in(int lo, int hi) { return {lo, hi}; }

/// Unit, meaning and (optionally) what else fills a key.
struct Doc {
  const char* unit;
  const char* meaning;
  const char* filled_by = nullptr;
};

// What fills the keys odometry_config_for() (fire_livwo run) takes from the sensor description.
constexpr const char* kRadarFrontEnd =
    "the radar front end (--radar-config, or a preset's sensors.radar with an odometry "
    "sub-section)";

template <class V>
void visit_degeneracy(V& v, DegeneracyAwareConfig& d);
template <class V>
void visit_camera(V& v, CameraChannelConfig& c);

/// Every key of the file, in file order. `v` is a visitor (Reader, Writer, Lister).
template <class V>
void visit_config(V& v, OdometryFileConfig& f) {
  OdometryConfig& c = f.odometry;
  v.section("odometry", "The odometry configuration (docs/configuration.md).", [&] {
    v.number("imu_max_gap_s", c.imu_max_gap_s, above(0.0),
             {"s", "An IMU interval longer than this is reported as a gap."});
    v.flag("use_initial_tilt", c.use_initial_tilt,
           {"",
            "With a start pose: take its roll and pitch and start the accelerometer bias at "
            "the static residual; false: roll and pitch from gravity, bias 0."});
    v.number("max_initial_acc_bias_m_s2", c.max_initial_acc_bias_m_s2, above(0.0),
             {"m/s²", "use_initial_tilt falls back to gravity when that residual exceeds this."});

    v.section("imu_noise", "IMU noise densities (continuous time).", [&] {
      ImuNoise& n = c.imu_noise;
      v.number("gyro_noise_density", n.gyro_noise_density, above(0.0),
               {"rad/s/√Hz", "Gyroscope white noise σ_g.",
                "calibration imu.gyro_noise_density_radps_rthz (or a preset's sensors.imu.noise)"});
      v.number("acc_noise_density", n.acc_noise_density, above(0.0),
               {"m/s²/√Hz", "Accelerometer white noise σ_a.",
                "calibration imu.acc_noise_density_mps2_rthz (or a preset's sensors.imu.noise)"});
      v.number("gyro_bias_random_walk", n.gyro_bias_random_walk, above(0.0),
               {"rad/s²/√Hz", "Gyroscope bias random walk σ_bg.",
                "calibration imu.gyro_bias_random_walk_radps2_rthz (or a preset's "
                "sensors.imu.noise)"});
      v.number("acc_bias_random_walk", n.acc_bias_random_walk, above(0.0),
               {"m/s³/√Hz", "Accelerometer bias random walk σ_ba.",
                "calibration imu.acc_bias_random_walk_mps3_rthz (or a preset's "
                "sensors.imu.noise)"});
    });

    v.section("initializer", "Static IMU initialisation (gravity, gyro bias).", [&] {
      ImuInitializerOptions& n = c.initializer;
      v.integer("window_samples", n.window_samples, int_at_least(2),
                {"samples", "IMU samples averaged while standing still."});
      v.number("max_gyro_std_rad_s", n.max_gyro_std_rad_s, above(0.0),
               {"rad/s", "Per-axis gyro std above which the window counts as moving."});
      v.number("max_acc_std_m_s2", n.max_acc_std_m_s2, above(0.0),
               {"m/s²", "Per-axis accelerometer std above which the window counts as moving."});
      v.number("gravity_m_s2", n.gravity_m_s2, above(0.0),
               {"m/s²", "Nominal gravity (g_G and the accelerometer unit check).",
                "calibration gravity_mps2"});
      v.flag("accept_g_units", n.accept_g_units,
             {"", "Accept accelerometers that report in g (|ā| ≈ 1 is scaled by gravity)."});
    });

    v.section("lidar", "The LiDAR channel: point filters, association, robust weights.", [&] {
      LidarChannelConfig& l = c.lidar;
      v.number("min_range_m", l.min_range_m, at_least(0.0),
               {"m", "Points closer than this to the LiDAR are dropped."});
      v.number("max_range_m", l.max_range_m, above(0.0),
               {"m", "Points farther than this are dropped (must exceed min_range_m)."});
      v.number("min_intensity", l.min_intensity, at_least(0.0),
               {"", "Points with a lower intensity are dropped; 0 keeps all."});
      v.section("echo_filter",
                "Smoke / dust echoes dropped by their discontinuity along each laser's track "
                "(fusion/lidar_echo_filter.hpp; needs ring = laser index, acquisition order).",
                [&] {
                  LidarEchoFilterConfig& e = l.echo_filter;
                  v.flag("enabled", e.enabled, {"", "false keeps every point."});
                  v.number("max_range_m", e.max_range_m, at_least(0.0),
                           {"m", "Points farther than this are kept untested."});
                  v.integer("window", e.window, int_at_least(1),
                            {"points", "Strict pass: track neighbours on each side."});
                  v.integer("min_support", e.min_support, int_at_least(1),
                            {"pairs",
                             "Strict pass: straddling neighbour pairs whose segment passes "
                             "within δ of the point."});
                  v.integer("rescue_window", e.rescue_window, int_at_least(1),
                            {"points",
                             "Rescue pass: strict-pass survivors on each side of a rejected "
                             "point."});
                  v.integer("rescue_min_support", e.rescue_min_support, int_at_least(1),
                            {"pairs",
                             "Rescue pass: survivor pairs whose line passes within δ of the "
                             "point."});
                  v.number("tolerance_sigma", e.tolerance_sigma, above(0.0),
                           {"σ",
                            "δ in units of the point's noise √(σ_r² + (r·σ_b)²) (noise.*), at "
                            "least 5 mm."});
                  v.number("max_track_step_deg", e.max_track_step_deg, closed(0.0, 180.0),
                           {"deg",
                            "A scan whose median angle between consecutive points of a ring "
                            "exceeds this is not in track order (or too coarse): left "
                            "unfiltered."});
                });
      v.number("downsample_voxel_m", l.downsample_voxel_m, above(0.0),
               {"m", "Edge of the downsampling grid cell."});
      v.integer("max_update_points", l.max_update_points, int_at_least(1),
                {"points", "Cap on the points in the update (evenly spread)."});
      v.integer("min_scan_points", l.min_scan_points, int_at_least(1),
                {"points", "Fewer valid points: the scan is too sparse (no update)."});
      v.integer("min_matched_points", l.min_matched_points, int_at_least(1),
                {"points", "Fewer plane matches at the predicted state: no update."});
      v.number("min_match_ratio", l.min_match_ratio, closed(0.0, 1.0),
               {"",
                "Fewer matched / offered points at the predicted state: no update (the map "
                "does not explain the scan); 0 disables."});
      v.number("residual_variance_floor_m2", l.residual_variance_floor_m2, at_least(0.0),
               {"m²", "Added to every point-to-plane σ² (VoxelMap's 0.001 + σ²)."});
      v.number("lost_search_max_m", l.lost_search_max_m, at_least(0.0),
               {"m",
                "While lost, planes are searched as far as 3σ of the pose moves a point, at "
                "most this far; 0: the home voxel only."});
      v.flag("map_error_common", l.map_error_common,
             {"",
              "The map's pose uncertainty is one error common to the scan's matches (bounds "
              "the update); false: independent noise per point."});
      v.flag("map_error_rotation", l.map_error_rotation,
             {"",
              "With map_error_common: the common error includes the map's rotation; false: "
              "an offset only."});
      v.flag("map_error_correlated", l.map_error_correlated,
             {"",
              "With map_error_common: the map's position (and heading, see "
              "map_error_inherit_heading) error is part of the pose error; false: "
              "independent of the prior (Woodbury bound)."});
      v.flag("map_error_inherit_heading", l.map_error_inherit_heading,
             {"",
              "With map_error_correlated: the heading is inherited with the position; "
              "false: the scan informs the heading."});
      v.flag("map_error_plane_fit", l.map_error_plane_fit,
             {"",
              "With map_error_common: the matched planes' fitting errors are common too; "
              "false: only in the per-point σ²."});
      v.section("noise", "Noise of the LiDAR points.", [&] {
        v.number("range_sigma_m", l.noise.range_sigma_m, at_least(0.0),
                 {"m", "1σ range noise.", "calibration lidar.range_noise_m"});
        v.number("bearing_sigma_deg", l.noise.bearing_sigma_deg, at_least(0.0),
                 {"deg", "1σ beam-direction noise, each of the two axes.",
                  "calibration lidar.bearing_noise_rad (converted to deg)"});
      });
      v.section("robust", "IRLS weights and the per-frame consistency check.", [&] {
        RobustConfig& r = l.robust;
        v.number("cauchy_scale", r.cauchy_scale, at_least(0.0),
                 {"σ",
                  "Cauchy kernel scale on the whitened residual r/σ; 0: plain least "
                  "squares."});
        v.flag("estimate_noise_scale", r.estimate_noise_scale,
               {"",
                "Estimate the noise scale s = max(1, Σwr²/Σw) every iteration and divide "
                "the information by it; false keeps s = 1."});
        v.number("max_noise_scale", r.max_noise_scale, at_least(1.0),
                 {"",
                  "A frame whose final noise scale exceeds this is inconsistent: update "
                  "rejected, nothing inserted into the map."});
      });
      visit_degeneracy(v, l.degeneracy);
    });

    v.section("wheel", "The wheel channel (eq. 12): forward speed and non-holonomic rows.", [&] {
      WheelChannelConfig& w = c.wheel;
      v.number("sigma_forward_mps", w.sigma_forward_mps, above(0.0),
               {"m/s", "σ of the forward speed (encoder quantisation and noise) ...",
                "calibration wheel.speed_noise_mps"});
      v.number("sigma_forward_relative", w.sigma_forward_relative, at_least(0.0),
               {"", "... plus this fraction of the speed (track slip), in quadrature."});
      v.number("sigma_lateral_mps", w.sigma_lateral_mps, above(0.0),
               {"m/s", "σ of the zero lateral velocity (NHC)."});
      v.number("sigma_vertical_mps", w.sigma_vertical_mps, above(0.0),
               {"m/s", "σ of the zero vertical velocity (NHC)."});
      v.number("lateral_sigma_per_yaw_rate", w.lateral_sigma_per_yaw_rate, at_least(0.0),
               {"m/s per rad/s",
                "Skid steering: the lateral σ grows by this times |yaw rate|, "
                "in quadrature."});
      v.number("time_offset_s", w.time_offset_s, finite(),
               {"s", "Added to every twist stamp to put it on the IMU clock."});
      v.number("max_interpolation_gap_s", w.max_interpolation_gap_s, above(0.0),
               {"s", "Twists farther apart than this are not interpolated to the frame end ..."});
      v.number("max_age_s", w.max_age_s, at_least(0.0),
               {"s", "... the newest twist is then used at its own stamp if at most this old."});
      v.number("gate_chi2", w.gate_chi2, above(0.0),
               {"",
                "Innovation gate: squared Mahalanobis distance (3 DoF) above this drops the "
                "twist (16.27 = χ²₃ at 99.9 %)."});
      v.flag("inform_heading", w.inform_heading,
             {"", "Let the NHC inform the heading (world yaw)."});
      v.flag("use_yaw_rate", w.use_yaw_rate,
             {"", "Use the encoders' yaw rate against the gyro bias."});
      v.number("sigma_yaw_rate_radps", w.sigma_yaw_rate_radps, above(0.0),
               {"rad/s", "σ of the encoder yaw rate when used.",
                "calibration wheel.yaw_rate_noise_radps"});
      v.flag("estimate_calibration", w.estimate_calibration,
             {"",
              "Estimate the lever arm p_I_W and the scale s_W online (when the state "
              "carries them); false keeps the calibration's."});
      v.number("lever_arm_prior_sigma_m", w.lever_arm_prior_sigma_m, above(0.0),
               {"m", "Prior σ of p_I_W around the calibration."});
      v.number("scale_prior_sigma", w.scale_prior_sigma, above(0.0),
               {"", "Prior σ of s_W around the calibration."});
      v.number("lever_arm_random_walk_m", w.lever_arm_random_walk_m, at_least(0.0),
               {"m/√s", "Random walk of p_I_W."});
      v.number("scale_random_walk", w.scale_random_walk, at_least(0.0),
               {"1/√s", "Random walk of s_W."});
    });

    v.section("radar", "The radar channels: Doppler (eqs. 7–8) and point-to-plane (eq. 6).", [&] {
      RadarChannelConfig& r = c.radar;
      v.flag("use_power", r.use_power,
             {"",
              "The scans carry a power / SNR value to filter on (false: min_power_db is "
              "ignored).",
              kRadarFrontEnd});
      v.number("time_offset_s", r.time_offset_s, finite(),
               {"s", "Added to every radar stamp to put it on the IMU clock.", kRadarFrontEnd});
      v.number("doppler_sigma_mps", r.doppler_sigma_mps, above(0.0),
               {"m/s", "Floor of the per-point Doppler σ (the sensor's Doppler resolution).",
                "calibration radar.doppler_noise_mps, or the radar front end when there is one"});
      v.flag("doppler_sigma_from_residuals", r.doppler_sigma_from_residuals,
             {"", "Use σ = max(doppler_sigma_mps, the scan's inlier residual σ̂)."});
      v.number("doppler_point_gate", r.doppler_point_gate, above(0.0),
               {"σ", "A point's innovation gate: |h − d| ≤ this · √(σ_d² + σ_h²)."});
      v.number("scan_gate_chi2", r.scan_gate_chi2, above(0.0),
               {"",
                "The scan's gate: ego-velocity squared Mahalanobis distance (3 DoF) above "
                "this drops the scan."});
      v.integer("gate_reset_scans", r.gate_reset_scans, int_at_least(0),
                {"scans",
                 "After this many scans in a row dropped by the scan gate the next is "
                 "taken (0: never)."});
      v.integer("max_doppler_points", r.max_doppler_points, int_at_least(0),
                {"points",
                 "Inlier points per scan in the update at most (evenly spaced; 0: "
                 "all)."});
      v.number("residual_variance_floor_m2", r.residual_variance_floor_m2, at_least(0.0),
               {"m²", "Added to every radar point-to-plane σ²."});
      v.number("cauchy_scale", r.cauchy_scale, at_least(0.0),
               {"σ", "Cauchy IRLS scale on whitened residuals (0: none)."});
      v.integer("min_matched_points", r.min_matched_points, int_at_least(1),
                {"points",
                 "Fewer matched radar points: the point channel adds nothing this "
                 "frame."});
      v.flag("static_points_only", r.static_points_only,
             {"", "Only the ego velocity's static inliers enter the map and the residuals."});
      v.flag("insert_into_map", r.insert_into_map,
             {"", "Insert the frame's static radar points into the shared map."});
      v.flag("insert_beside_lidar", r.insert_beside_lidar,
             {"",
              "Insert them also on frames whose LiDAR scan was used (false: only while "
              "the LiDAR is blind, so radar points stay out of the planes the LiDAR "
              "builds)."});
      v.section("filter", "Radar scan filter (range, field of view, power).", [&] {
        RadarFilterConfig& s = r.filter;
        v.number("min_range_m", s.min_range_m, at_least(0.0),
                 {"m", "Closer points are dropped.", kRadarFrontEnd});
        v.number("max_range_m", s.max_range_m, above(0.0),
                 {"m", "Farther points are dropped (must exceed min_range_m).", kRadarFrontEnd});
        v.number("max_azimuth_deg", s.max_azimuth_deg, left_open(0.0, 180.0),
                 {"deg", "Points with |azimuth| above this are dropped.", kRadarFrontEnd});
        v.number("max_elevation_deg", s.max_elevation_deg, left_open(0.0, 90.0),
                 {"deg", "Points with |elevation| above this are dropped.", kRadarFrontEnd});
        v.number("min_power_db", s.min_power_db, finite(),
                 {"dB", "Weaker returns are dropped (with use_power).", kRadarFrontEnd});
      });
      v.section("ego_velocity", "RANSAC + least-squares ego velocity (the static inliers).", [&] {
        EgoVelocityConfig& e = r.ego_velocity;
        v.number("inlier_threshold_mps", e.inlier_threshold_mps, above(0.0),
                 {"m/s", "|dᵢ + uᵢ·v| of an inlier.", kRadarFrontEnd});
        v.number(
            "ransac_success_probability", e.ransac_success_probability, open(0.0, 1.0),
            {"", "Chance that one sample is outlier-free (sets the iterations).", kRadarFrontEnd});
        v.number("ransac_outlier_ratio", e.ransac_outlier_ratio, right_open(0.0, 1.0),
                 {"", "Assumed outlier share (sets the iterations).", kRadarFrontEnd});
        v.integer("max_ransac_iterations", e.max_ransac_iterations, int_at_least(1),
                  {"iterations", "Cap on the RANSAC iterations.", kRadarFrontEnd});
        v.integer("min_points", e.min_points, int_at_least(3),
                  {"points", "Fewer points: not estimated.", kRadarFrontEnd});
        v.integer("min_inliers", e.min_inliers, int_at_least(3),
                  {"points", "Smaller consensus: rejected.", kRadarFrontEnd});
        v.number("max_condition_number", e.max_condition_number, at_least(1.0),
                 {"", "cond(HᵀH) above this: rejected (bad geometry).", kRadarFrontEnd});
        v.number("max_sigma_mps", e.max_sigma_mps, above(0.0),
                 {"m/s", "A σ of v above this: rejected.", kRadarFrontEnd});
        v.number("min_residual_sigma_mps", e.min_residual_sigma_mps, at_least(0.0),
                 {"m/s", "Floor of the residual σ̂ (few inliers).", kRadarFrontEnd});
        v.number("zero_velocity_threshold_mps", e.zero_velocity_threshold_mps, at_least(0.0),
                 {"m/s", "|d| quantile below this: zero velocity.", kRadarFrontEnd});
        v.number("zero_velocity_quantile", e.zero_velocity_quantile, left_open(0.0, 1.0),
                 {"", "Which quantile of |d| (1: all points).", kRadarFrontEnd});
        v.number("zero_velocity_sigma_mps", e.zero_velocity_sigma_mps, above(0.0),
                 {"m/s", "σ of each axis at zero velocity.", kRadarFrontEnd});
        v.seed("seed", e.seed, {"", "RANSAC sampler seed.", kRadarFrontEnd});
      });
      v.section("noise", "Noise of a radar point (spherical coordinates).", [&] {
        RadarNoiseModel& n = r.noise;
        v.number("range_sigma_m", n.range_sigma_m, at_least(0.0),
                 {"m", "1σ range noise.", "calibration radar.range_noise_m"});
        v.number("azimuth_sigma_deg", n.azimuth_sigma_deg, at_least(0.0),
                 {"deg", "1σ azimuth noise.", "calibration radar.azimuth_noise_rad (in deg)"});
        v.number("elevation_sigma_deg", n.elevation_sigma_deg, at_least(0.0),
                 {"deg", "1σ elevation noise.", "calibration radar.elevation_noise_rad (in deg)"});
      });
      visit_degeneracy(v, r.degeneracy);
    });

    v.section("ieskf", "The iterated error-state Kalman filter.", [&] {
      v.integer("max_iterations", c.ieskf.max_iterations, int_at_least(1),
                {"iterations", "Cap on linearisations per update (FAST-LIO2: 4)."});
      v.number("convergence_threshold", c.ieskf.convergence_threshold, above(0.0),
               {"rad, m",
                "Converged when every step component (|δθ| rad, |δp| m) is below "
                "this."});
    });

    v.section("map", "The VoxelMap (paper §V-A).", [&] {
      VoxelMapConfig& m = c.map;
      v.number("voxel_size_m", m.voxel_size_m, above(0.0),
               {"m", "Edge of a root voxel; layer l has nodes of voxel_size_m / 2^l."});
      v.integer("max_layer", m.max_layer, int_in(0, 8),
                {"", "Deepest octree layer (0: root only)."});
      v.integer("min_points_to_fit", m.min_points_to_fit, int_at_least(3),
                {"points", "A root node is fitted when it holds more points than this."});
      v.number("fit_points_growth_per_layer", m.fit_points_growth_per_layer, closed(1.0, 16.0),
               {"", "Growth of the fit threshold per octree layer."});
      v.integer("refit_every_points", m.refit_every_points, int_at_least(1),
                {"points", "A fitted node is refitted after this many new points."});
      v.integer("max_points_per_node", m.max_points_per_node, int_at_least(4),
                {"points",
                 "A node freezes at this many points (must exceed "
                 "min_points_to_fit)."});
      v.number("planarity_max_min_eigenvalue_m2", m.planarity_max_min_eigenvalue_m2, above(0.0),
               {"m²", "Planarity: λ0 (variance along the normal) below this."});
      v.number("planarity_noise_k", m.planarity_noise_k, at_least(0.0),
               {"",
                "Planarity: λ0 below this times the points' mean sensor variance along the "
                "normal; 0 disables."});
      v.number("planarity_min_mid_to_noise_ratio", m.planarity_min_mid_to_noise_ratio,
               at_least(0.0),
               {"",
                "Planarity: λ1 above this times the mean point variance along its axis; 0 "
                "disables."});
      v.number("gate_sigma_k", m.gate_sigma_k, above(0.0),
               {"σ", "Match gate: point-to-plane distance below this times σ."});
      v.number("gate_radius_k", m.gate_radius_k, above(0.0),
               {"", "Match gate: in-plane distance at most this times √λ_max."});
      v.number("neighbor_margin_m", m.neighbor_margin_m, at_least(0.0),
               {"m",
                "A point this close to a face of its root voxel also searches the voxel "
                "across (at most voxel_size_m / 2)."});
      v.number("local_map_half_size_m", m.local_map_half_size_m, above(0.0),
               {"m",
                "Root voxels farther than this (per axis) from the local-map centre are "
                "dropped."});
      v.number("slide_threshold_m", m.slide_threshold_m, at_least(0.0),
               {"m", "The local-map centre moves to the robot when this far from it."});
      v.number("min_range_m", m.min_range_m, at_least(0.0),
               {"m",
                "Points closer than this to their sensor are dropped (zero-range "
                "returns)."});
      v.number("max_abs_coordinate_m", m.max_abs_coordinate_m, above(0.0),
               {"m", "Points with any |coordinate| beyond this are dropped."});
      v.flag("carry_pose_covariance", m.carry_pose_covariance,
             {"",
              "Carry the scan-pose covariance of a plane's points (added to the distance "
              "variance)."});
    });

    v.section("initial", "Prior 1σ of the state at initialisation.", [&] {
      LioInitialSigmas& s = c.initial;
      v.number("attitude_rad", s.attitude_rad, above(0.0),
               {"rad", "Attitude (roll/pitch from gravity, yaw given)."});
      v.number("position_m", s.position_m, above(0.0), {"m", "Start position."});
      v.number("velocity_mps", s.velocity_mps, above(0.0), {"m/s", "Velocity (at rest)."});
      v.number("gyro_bias_rad_s", s.gyro_bias_rad_s, above(0.0),
               {"rad/s", "Gyroscope bias after the static window."});
      v.number("acc_bias_m_s2", s.acc_bias_m_s2, above(0.0),
               {"m/s²", "Accelerometer bias (not observable at rest)."});
      v.number("gravity_m_s2", s.gravity_m_s2, above(0.0), {"m/s²", "Gravity vector in G."});
    });

    v.section("detector", "Geometric degeneracy detector: O_G and D_G (eqs. 21–23).", [&] {
      GeometricDegeneracyConfig& d = c.detector;
      v.number("s_p_threshold", d.s_p_threshold, at_least(1.0),
               {"", "s_p^th: translation score threshold (eigenvalue ratio; paper: 40)."});
      v.number("s_r_threshold", d.s_r_threshold, at_least(1.0),
               {"", "s_r^th: rotation score threshold (eigenvalue ratio; paper: 40)."});
      v.number("epsilon", d.epsilon, above(0.0), {"block eigenvalue", "ε of eq. (21)."});
    });

    v.section("policy", "Fusion mode and switching (§V-C-3).", [&] {
      ModePolicyConfig& p = c.policy;
      v.mode("mode", p.mode,
             {"",
              "lio, base (liv), livr, livw, livrw, rio, all or full (adaptive); fire_livwo "
              "run takes it when neither --mode, --modes nor --all-modes is given.",
              "fire_livwo run's --mode"});
      v.number("o_v_threshold", p.o_v_threshold, open(0.0, 1.0),
               {"", "D_V = 1 when O_V is below this (paper: 0.4)."});
      v.number("hysteresis", p.hysteresis, right_open(0.0, 1.0),
               {"", "A flag set at a threshold clears only past threshold·(1 ∓ this)."});
      v.integer("enter_frames", p.enter_frames, int_at_least(1),
                {"frames", "Consecutive frames beyond the threshold to set a flag."});
      v.integer("leave_frames", p.leave_frames, int_at_least(1),
                {"frames", "Consecutive frames back past the hysteresis band to clear it."});
      v.number(
          "camera_weight_degraded", p.camera_weight_degraded, closed(0.0, 1.0),
          {"", "Camera weight while D_V = 1 (LIVR, LIVRW; 0: no visual update in the smoke)."});
      v.flag("switch_on_visual", p.switch_on_visual,
             {"",
              "full: D_V = 1 switches to LIVR / LIVRW (false: D_V is computed and "
              "reported, the mode follows D_G only and the camera stays on in the smoke)."});
      v.flag("radar_always", p.radar_always,
             {"",
              "full: radar points and Doppler on in every mode (false: only in LIVR / LIVRW, "
              "while D_V = 1, as the paper)."});
    });

    v.section("tracking", "Tracking health: tracking / degraded / lost, recovery.", [&] {
      TrackingConfig& t = c.tracking;
      v.integer("lost_after_frames", t.lost_after_frames, int_at_least(1),
                {"frames", "Frames without a usable update before lost."});
      v.integer("recover_after_frames", t.recover_after_frames, int_at_least(1),
                {"frames", "Usable updates in a row that end lost."});
      v.number("max_acc_bias_m_s2", t.max_acc_bias_m_s2, above(0.0),
               {"m/s²", "|b_a| beyond this is a divergence."});
      v.number("max_gyro_bias_rad_s", t.max_gyro_bias_rad_s, above(0.0),
               {"rad/s", "|b_g| beyond this is a divergence."});
      v.number("lost_inflate_attitude_rad", t.lost_inflate_attitude_rad, at_least(0.0),
               {"rad", "On entering lost the attitude covariance grows by this (1σ)."});
      v.number("lost_inflate_position_m", t.lost_inflate_position_m, at_least(0.0),
               {"m", "On entering lost the position covariance grows by this (1σ)."});
      v.flag("velocity_only_usable", t.velocity_only_usable,
             {"",
              "A frame updated by a velocity stage only (Doppler, wheel) counts as usable "
              "(rio); false: LiDAR odometries."});
    });

    visit_camera(v, f.camera);
  });
}

/// The degeneracy-aware update of a geometric channel (lidar.degeneracy, radar.degeneracy).
template <class V>
void visit_degeneracy(V& v, DegeneracyAwareConfig& d) {
  v.section("degeneracy", "Degeneracy-aware update: directions without information dropped.", [&] {
    v.flag("enabled", d.enabled, {"", "false: the channel's information enters unchanged."});
    v.number("characteristic_range_m", d.characteristic_range_m, at_least(0.0),
             {"m",
              "L: a rotation of 1 rad counts as L metres when eigenvalues are compared; 0: "
              "the RMS range of the matched points."});
    v.flag("debias_normal_noise", d.debias_normal_noise,
           {"",
            "Decide on the information minus what the planes' normal noise alone would "
            "put there."});
    v.number("max_eigenvalue_ratio", d.max_eigenvalue_ratio, at_least(1.0),
             {"", "s_th: directions below λ_max / s_th of their block are dropped."});
    v.number("min_eigenvalue", d.min_eigenvalue, at_least(0.0),
             {"1/m²",
              "λ_abs: translation directions with less information are dropped "
              "(rotation: λ_abs·L², 1/rad²)."});
    v.number("release_ratio", d.release_ratio, at_least(1.0),
             {"",
              "A dropped direction returns when its information exceeds this times the keep "
              "threshold ..."});
    v.integer("release_frames", d.release_frames, int_at_least(0),
              {"frames", "... for this many frames in a row."});
  });
}

/// The camera channel and its visual map (odometry.camera).
template <class V>
void visit_camera(V& v, CameraChannelConfig& c) {
  v.section("camera", "The camera channel (sparse direct update, eq. 11) of base / full.", [&] {
    v.integer("levels", c.levels, int_in(1, 4), {"", "Pyramid levels, coarse to fine."});
    v.integer("coarse_iterations", c.coarse_iterations, int_in(0, 20),
              {"iterations", "Gauss–Newton iterations on each coarse level before the update."});
    v.number("sigma_grey", c.sigma_grey, above(0.0),
             {"grey levels", "Photometric noise σ of a patch pixel."});
    v.number("patch_position_sigma_px", c.patch_position_sigma_px, at_least(0.0),
             {"px",
              "σ of a position error common to a patch's pixels (level 0), marginalised: a "
              "patch informs at most as an image point with this σ; 0 leaves it out."});
    v.number("patch_gain_sigma", c.patch_gain_sigma, at_least(0.0),
             {"",
              "σ of a relative gain of the current patch (lamps, smoke), marginalised: "
              "brightness changes are not read as motion; 0 leaves it out."});
    v.number("patch_offset_sigma_grey", c.patch_offset_sigma_grey, at_least(0.0),
             {"grey levels",
              "σ of an offset of the current patch (the smoke's veil, stray "
              "light), marginalised; 0 leaves it out."});
    v.integer("min_patches", c.min_patches, int_at_least(1),
              {"patches", "Fewer valid patches: no visual update."});
    v.integer("max_patches", c.max_patches, int_at_least(1),
              {"patches", "Map points used per image at most (must be >= min_patches)."});
    v.flag("update_covariance", c.update_covariance,
           {"",
            "The visual update shrinks the covariance too (false: it moves the pose and τ, the "
            "covariance stays the LiDAR and velocity posterior; docs/vision.md)."});
    v.flag("map_error", c.map_error,
           {"",
            "The visual map's pose error (about the stage prior's) enters the camera's "
            "information: it informs as a pose measurement with covariance H⁻¹ + P_m (false: "
            "exact against the map)."});
    v.flag("map_error_inherited", c.map_error_inherited,
           {"",
            "With map_error: the map's error is the pose covariance of the views the patches "
            "were warped from; its position is inherited by the pose (P stays at least the "
            "views', grows like an odometry's drift), its rotation independent. false: the "
            "stage prior's pose block, independent."});
    v.flag("inform_tilt", c.inform_tilt,
           {"",
            "The rows inform roll and pitch too (false: of the rotation only the world yaw; "
            "gravity observes the tilt, the camera only against views at the filter's own "
            "attitude)."});
    v.number("gate_chi2", c.gate_chi2, above(0.0),
             {"",
              "Squared Mahalanobis distance of the visual correction above this rejects the "
              "update (22.5: χ²₆ at 99.9 %)."});
    v.number("inv_exposure_prior_sigma", c.inv_exposure_prior_sigma, above(0.0),
             {"", "Prior σ of the inverse exposure τ at initialisation (τ₀ = 1)."});
    v.number("inv_exposure_random_walk", c.inv_exposure_random_walk, at_least(0.0),
             {"1/√s", "Random walk of τ."});
    v.flag("use_recorded_exposure", c.use_recorded_exposure,
           {"", "Use the recorded exposure time as a prior on τ."});
    v.number("recorded_exposure_sigma", c.recorded_exposure_sigma, above(0.0),
             {"", "σ of that prior, relative to τ."});
    v.number("time_offset_s", c.time_offset_s, finite(),
             {"s", "Added to every image stamp to put it on the IMU clock."});
    v.section("screen", "Patch rejection: clipping, texture, occlusion, outliers.", [&] {
      PatchScreenOptions& s = c.screen;
      v.number("saturation_level", s.saturation_level, finite(),
               {"grey levels", "A pixel at or above this is clipped white."});
      v.number("black_level", s.black_level, finite(),
               {"grey levels", "A pixel at or below this is clipped black."});
      v.number("max_clipped_fraction", s.max_clipped_fraction, closed(0.0, 1.0),
               {"", "More clipped pixels than this fraction: rejected."});
      v.number("min_stddev", s.min_stddev, at_least(0.0),
               {"grey levels", "Flatter patches are rejected (low texture)."});
      v.number("occlusion_margin_m", s.occlusion_margin_m, at_least(0.0),
               {"m", "A scan point nearer by more than this occludes."});
      v.integer("occlusion_radius_px", s.occlusion_radius_px, int_at_least(0),
                {"px", "Window half size of the occlusion test (level 0)."});
      v.number("max_mean_sq_residual", s.max_mean_sq_residual, above(0.0),
               {"", "Outlier above this mean whitened r² per pixel."});
    });
    v.section("map", "The visual map.", [&] {
      VisualMapConfig& m = c.map;
      v.integer("grid_cell_px", m.grid_cell_px, int_in(8, 1024),
                {"px", "Side of a selection-grid cell (one map point per cell)."});
      v.integer("max_observations", m.max_observations, int_in(1, 64),
                {"", "Observations a point keeps (sliding window)."});
      v.number("new_observation_distance_m", m.new_observation_distance_m, above(0.0),
               {"m", "A new observation is stored when the camera moved this far ..."});
      v.number("new_observation_angle_deg", m.new_observation_angle_deg, above(0.0),
               {"deg", "... or the viewing direction turned by this much."});
      v.number("min_corner_score", m.min_corner_score, at_least(0.0),
               {"grey levels²", "Smallest Shi–Tomasi score of a new point."});
      v.integer("max_points_per_voxel", m.max_points_per_voxel, int_at_least(1),
                {"points", "Visual points one root voxel holds at most."});
      v.integer("max_new_points_per_image", m.max_new_points_per_image, int_at_least(0),
                {"points", "New points added per image at most (0: one per empty cell)."});
      v.number("max_depth_m", m.max_depth_m, above(0.0),
               {"m", "Candidates farther than this from the camera are not added."});
      v.integer("scan_stride", m.scan_stride, int_at_least(1),
                {"", "Every k-th scan point is a candidate and an occluder."});
    });
    v.section("colour_map", "The coloured point-cloud map (DIR/map_coloured.pcd in run).", [&] {
      ColourMapConfig& m = c.colour_map;
      v.flag("enabled", m.enabled, {"", "Build the coloured map from the scans and images."});
      v.number("cell_m", m.cell_m, above(0.0), {"m", "Cell edge: one coloured point per cell."});
      v.number("max_depth_m", m.max_depth_m, above(0.0),
               {"m", "Points farther than this from the camera get no colour."});
      v.integer("image_stride", m.image_stride, int_at_least(1),
                {"", "Colour from every k-th image the camera channel accepts."});
      v.integer("max_cells", m.max_cells, int_at_least(1),
                {"cells",
                 "Cells at most (≈ 100 bytes each); samples for new cells beyond are "
                 "dropped and counted."});
    });
    v.section("detector", "Dark-channel visual degeneracy detector: O_V, D_V (§V-C-1).", [&] {
      VisualDegeneracyConfig& d = c.detector;
      v.integer("patch_size", d.patch_size, int_at_least(1),
                {"px", "Side of the dark-channel patch Ω (odd)."});
      v.number("omega", d.omega, left_open(0.0, 1.0), {"", "ω of t̃ = 1 − ω·dark(I/A)."});
      v.number("airlight_fraction", d.airlight_fraction, left_open(0.0, 1.0),
               {"", "Share of the brightest dark-channel pixels the airlight is chosen from."});
      v.integer("sample_stride", d.sample_stride, int_at_least(1),
                {"px", "Stride of the sample grid in rows and columns."});
      v.number("threshold", d.threshold, closed(0.0, 1.0),
               {"", "O_V^th of eq. (17): the detector's D_V = 1 when O_V ≤ this."});
      v.number("min_airlight", d.min_airlight, open(0.0, 1.0),
               {"fraction of full scale",
                "Below this in every channel the frame is black (no "
                "reading)."});
      v.number("min_contrast", d.min_contrast, right_open(0.0, 1.0),
               {"fraction of full scale", "A flatter frame gives no reading."});
      v.number("airlight_window_fraction", d.airlight_window_fraction, closed(0.0, 1.0),
               {"fraction of the shorter image side",
                "Window of a local airlight; 0: one "
                "global airlight (the paper)."});
      v.number("local_airlight_floor", d.local_airlight_floor, left_open(0.0, 1.0),
               {"fraction of the global airlight", "The local airlight is at least this."});
      v.number("max_saturated_fraction", d.max_saturated_fraction, left_open(0.0, 1.0),
               {"",
                "Above this share of clipped pixels the frame is over-exposed (no "
                "reading)."});
    });
  });
}

// ---------------------------------------------------------------------------------------------
// Reader

/// Reads the keys present onto the config; records the full paths of the keys it set.
class Reader {
 public:
  Reader(YamlMap root, std::vector<std::string>* keys_set) : keys_set_(keys_set) {
    stack_.push_back(std::move(root));
  }

  template <class F>
  void section(const char* key, const char*, F&& body) {
    stack_.push_back(top().child_or_empty(key));
    body();
    stack_.back().finish();
    stack_.pop_back();
  }
  void number(const char* key, double& v, Bounds b, const Doc&) {
    const YAML::Node n = take(key);
    if (!n) return;
    double x = 0.0;
    if (!n.IsScalar() || !io_detail::parse_double(n.Scalar(), x) || !std::isfinite(x)) {
      fail(key, n, "must be a finite number");
    }
    if (!b.contains(x)) fail(key, n, b.text());
    v = x;
  }
  void integer(const char* key, int& v, IntBounds b, const Doc&) {
    const YAML::Node n = take(key);
    if (!n) return;
    long long x = 0;
    if (!n.IsScalar() || !io_detail::parse_int(n.Scalar(), x)) fail(key, n, "must be an integer");
    if (x < b.lo || x > b.hi) fail(key, n, b.text());
    v = static_cast<int>(x);
  }
  void flag(const char* key, bool& v, const Doc&) {
    const YAML::Node n = take(key);
    if (!n) return;
    bool x = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) {
      fail(key, n, "must be true or false");
    }
    v = x;
  }
  void seed(const char* key, std::uint64_t& v, const Doc&) {
    const YAML::Node n = take(key);
    if (!n) return;
    std::uint64_t x = 0;
    if (!n.IsScalar() || n.Scalar().find_first_not_of("0123456789") != std::string::npos ||
        !YAML::convert<std::uint64_t>::decode(n, x)) {
      fail(key, n, "must be a non-negative integer");
    }
    v = x;
  }
  void mode(const char* key, FusionMode& v, const Doc&) {
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsScalar()) fail(key, n, "must be a mode name");
    try {
      v = parse_fusion_mode(n.Scalar());
    } catch (const std::invalid_argument&) {
      fail(key, n, "must be one of lio, base (liv), livr, livw, livrw, rio, all, full");
    }
  }

 private:
  YamlMap& top() { return stack_.back(); }
  /// The key's node when present and not null (then recorded as set), else a null node.
  YAML::Node take(const char* key) {
    YAML::Node n = top().optional(key);
    if (!n.IsDefined() || n.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    if (keys_set_ != nullptr) keys_set_->push_back(top().key_path(key));
    return n;
  }
  [[noreturn]] void fail(const char* key, const YAML::Node& n, const std::string& why) {
    top().fail(top().key_path(key), yaml_text(n), why);
  }

  std::vector<YamlMap> stack_;
  std::vector<std::string>* keys_set_;
};

// ---------------------------------------------------------------------------------------------
// Writer and key listing

std::string text_of(double v) {
  std::string s = format_double(v);
  // "1e-05" reads back as a string in YAML 1.1 resolvers; keep a '.' in the mantissa.
  if (s.find_first_of(".e") == std::string::npos) return s + ".0";
  if (s.find('.') == std::string::npos) s.insert(s.find('e'), ".0");
  return s;
}

/// Lists every key with its full path, unit, value and meaning.
class Lister {
 public:
  template <class F>
  void section(const char* key, const char*, F&& body) {
    path_.push_back(key);
    body();
    path_.pop_back();
  }
  void number(const char* key, double& v, Bounds, const Doc& d) { add(key, text_of(v), d); }
  void integer(const char* key, int& v, IntBounds, const Doc& d) { add(key, std::to_string(v), d); }
  void flag(const char* key, bool& v, const Doc& d) { add(key, v ? "true" : "false", d); }
  void seed(const char* key, std::uint64_t& v, const Doc& d) { add(key, std::to_string(v), d); }
  void mode(const char* key, FusionMode& v, const Doc& d) { add(key, to_string(v), d); }

  std::vector<OdometryConfigKey> keys;

 private:
  void add(const char* key, std::string value, const Doc& d) {
    std::string path;
    for (const std::string& p : path_) path += p + ".";
    keys.push_back(OdometryConfigKey{path + key, d.unit, std::move(value), d.meaning,
                                     d.filled_by != nullptr ? d.filled_by : ""});
  }
  std::vector<std::string> path_;
};

/// Writes the YAML text, one key a line, a comment line above each.
class Writer {
 public:
  explicit Writer(const OdometryYamlStyle& style) : style_(style) {}

  template <class F>
  void section(const char* key, const char* meaning, F&& body) {
    comment(meaning);
    out_ << indent() << key << ":\n";
    ++depth_;
    body();
    --depth_;
  }
  void number(const char* key, double& v, Bounds, const Doc& d) { line(key, text_of(v), d); }
  void integer(const char* key, int& v, IntBounds, const Doc& d) {
    line(key, std::to_string(v), d);
  }
  void flag(const char* key, bool& v, const Doc& d) { line(key, v ? "true" : "false", d); }
  void seed(const char* key, std::uint64_t& v, const Doc& d) { line(key, std::to_string(v), d); }
  void mode(const char* key, FusionMode& v, const Doc& d) { line(key, to_string(v), d); }

  std::string text() const { return out_.str(); }

 private:
  std::string indent() const { return std::string(2 * static_cast<std::size_t>(depth_), ' '); }
  void comment(const std::string& text) {
    if (!style_.comments) return;
    // Wrapped at 100 columns.
    const std::string lead = indent() + "# ";
    std::string line_text = lead;
    std::istringstream words(text);
    std::string w;
    bool first = true;
    while (words >> w) {
      if (!first && line_text.size() + 1 + w.size() > 100) {
        out_ << line_text << "\n";
        line_text = lead + "  ";
        first = true;
      }
      line_text += (first ? "" : " ") + w;
      first = false;
    }
    out_ << line_text << "\n";
  }
  void line(const char* key, const std::string& value, const Doc& d) {
    const bool deferred = style_.defer_filled_keys && d.filled_by != nullptr;
    std::string text = *d.unit != '\0' ? std::string("[") + d.unit + "] " + d.meaning : d.meaning;
    if (deferred) text += " ~: from " + std::string(d.filled_by) + ", else " + value + ".";
    comment(text);
    out_ << indent() << key << ": " << (deferred ? "~" : value) << "\n";
  }

  const OdometryYamlStyle& style_;
  std::ostringstream out_;
  int depth_ = 0;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("odometry configuration '" + path + "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<OdometryConfigKey> odometry_config_keys(const OdometryFileConfig& c) {
  OdometryFileConfig copy = c;
  Lister lister;
  visit_config(lister, copy);
  return lister.keys;
}

std::string odometry_config_yaml(const OdometryFileConfig& c, const OdometryYamlStyle& style) {
  OdometryFileConfig copy = c;
  Writer writer(style);
  visit_config(writer, copy);
  return writer.text();
}

void save_odometry_config(const std::string& path, const OdometryFileConfig& c,
                          const OdometryYamlStyle& style) {
  std::ofstream out(path);
  out << odometry_config_yaml(c, style);
  if (!out) throw std::runtime_error("cannot write odometry configuration '" + path + "'");
}

OdometryFileConfig parse_odometry_config(const std::string& yaml, const std::string& source,
                                         const OdometryFileConfig& base, bool other_sections,
                                         std::vector<std::string>* keys_set) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& ex) {
    throw std::runtime_error(source + ": not valid YAML: " + ex.what());
  }
  if (!node.IsDefined() || node.IsNull()) node = YAML::Node(YAML::NodeType::Map);  // empty file
  YamlMap root(node, "", source);
  if (!other_sections) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (key != "odometry") {
        root.fail(key, yaml_text(kv.second),
                  "unknown key (an odometry file holds only the section 'odometry'; a bag "
                  "preset's sections such as 'sensors' need a bag)");
      }
    }
  }
  OdometryFileConfig c = base;
  Reader reader(root, keys_set);
  visit_config(reader, c);
  try {
    c.odometry.validate();
#ifdef FIRE_LIVWO_IO_HAVE_CAMERA_CONFIG
    c.camera.validate();
#endif
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": odometry: " + e.what());
  }
  return c;
}

OdometryFileConfig load_odometry_config(const std::string& path, const OdometryFileConfig& base,
                                        bool other_sections, std::vector<std::string>* keys_set) {
  return parse_odometry_config(slurp(path), path, base, other_sections, keys_set);
}

}  // namespace fire_livwo
