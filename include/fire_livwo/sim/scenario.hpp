#pragma once
/// @file A simulation scenario: tunnel, clutter, smoke, slip, trajectory and the sensor rig.
/// Loaded from YAML (keys and units in docs/simulator.md) or taken from the built-in set.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <fire_livwo/sensors/calibration.hpp>

namespace fire_livwo {

/// Wall texture class of a tunnel section (drives camera texture and wall roughness).
enum class WallTexture { kRich = 0, kWeak = 1, kRepetitive = 2 };

/// One piece of the tunnel centre line, with what lines its walls.
struct TunnelSection {
  std::string name;        ///< label (e.g. "Tunnel1")
  double length_m = 10.0;  ///< horizontal length along the centre line [m]
  double turn_rad = 0.0;   ///< heading change over the section, smooth (left positive) [rad]
  double grade_end = 0.0;  ///< grade dz/ds reached at the section end (smoothly) [-]
  WallTexture texture = WallTexture::kRich;  ///< camera texture class
  double roughness_m = 0.05;                 ///< wall relief amplitude [m]
  double pillars_per_100m = 0.0;             ///< support pillars along the walls [1/100 m]
  double niches_per_100m = 0.0;              ///< wall niches (recesses ~1.5 m) [1/100 m]
  double galleries_per_100m = 0.0;           ///< side galleries (recesses ~6 m deep) [1/100 m]
  double roof_bolt_spacing_m = 0.0;  ///< roof-bolt plate spacing along the path, 0 = none [m]
  double roof_bolt_plate_thickness_m = 0.01;  ///< how far a plate protrudes from the roof [m]
  bool pipe = false;                          ///< a pipe along the left wall
  bool cable_tray = false;                    ///< a cable tray along the right wall
};

/// A smoke zone along the path: β rises smoothly from 0 to its peak and back (paper eq. (13)).
struct SmokeZone {
  double start_m = 0.0;            ///< path position where smoke begins [m]
  double end_m = 0.0;              ///< path position where smoke ends [m]
  double peak_m = 0.0;             ///< path position of the densest smoke [m]
  double beta_per_m = 0.0;         ///< peak scattering coefficient β for visible light [1/m]
  double airlight = 0.8;           ///< airlight A of eq. (13) as a fraction of full scale [0..1]
  double lidar_beta_factor = 0.6;  ///< β_lidar = factor·β (near-IR scatters less) [-]
};

/// A wheel-slip zone: the odometer over-reads the forward speed.
struct SlipZone {
  double start_m = 0.0;       ///< path position where slip begins [m]
  double end_m = 0.0;         ///< path position where slip ends [m]
  double slip_ratio = 0.2;    ///< measured = (1 + slip)·true forward speed [-]
  double lateral_mps = 0.05;  ///< 1σ of the lateral skid velocity reported under slip [m/s]
};

/// The sensor a fault hits.
enum class FaultSensor { kLidar = 1, kRadar = 2, kCamera = 3, kWheel = 4 };
/// What the sensor does during a fault.
enum class FaultKind {
  kDropout = 0,   ///< no messages at all (driver stopped, cable cut)
  kBlackout = 1,  ///< messages keep coming but empty: black images, scans without points,
                  ///< wheel twists of zero speed (a stalled encoder)
};
/// A sensor fault over a time interval of the run [start_s, end_s) (fault injection: `full`
/// must keep running through it, and frames.csv shows what it did).
struct SensorFault {
  FaultSensor sensor = FaultSensor::kCamera;
  FaultKind kind = FaultKind::kDropout;
  double start_s = 0.0;  ///< [s] from the start of the run
  double end_s = 0.0;    ///< [s]
};

/// What a LiDAR reports when a beam yields several detectable echoes (smoke bins, the surface).
enum class LidarReturnMode {
  kFirst = 0,      ///< the nearest echo above threshold (Livox driver default)
  kStrongest = 1,  ///< the echo with the largest received strength
  kDual = 2,       ///< first and strongest (one point when they coincide)
};

/// LiDAR model parameters (Livox AVIA-like non-repetitive rosette) and its link budget.
struct LidarModel {
  double rate_hz = 10.0;               ///< scan rate [Hz]
  int points_per_scan = 10000;         ///< emitted beams per scan [-]
  double fov_horizontal_rad = 1.2287;  ///< full horizontal FOV [rad] (70.4°)
  double fov_vertical_rad = 1.3474;    ///< full vertical FOV [rad] (77.2°)
  int lines = 6;                       ///< laser lines (ring values 0..lines−1) [-]
  double min_range_m = 1.0;            ///< blind zone: nothing is measured closer [m]
  double max_range_m = 200.0;          ///< maximum range [m]
  /// Probability that a detected smoke echo is reported (1: all; thins the soft-target echoes
  /// for sensitivity studies) [-]. Was `false_return_prob` (another meaning) before issue 8.
  double smoke_echo_report_prob = 1.0;
  /// Minimum received strength ρ·cos θ·ξ(r)·t²/max(r, 1 m)² of an echo: 0.1/190² from the AVIA's
  /// 190 m range at 10 % reflectivity [-].
  double detect_threshold = 0.1 / (190.0 * 190.0);
  double bearing_noise_rad = 8.7266e-4;  ///< 1σ beam direction noise [rad] (0.05°)
  LidarReturnMode return_mode = LidarReturnMode::kFirst;  ///< which echoes become points
  double pulse_width_ns = 4.0;  ///< laser pulse length τ: soft-target range bin cτ/2 [ns]
  double full_overlap_m = 3.0;  ///< near-range overlap ξ rises from 0 at min_range_m to 1 here [m]
  /// Extinction-to-backscatter (lidar) ratio S of the smoke: β_π = β_L / S [sr].
  double smoke_lidar_ratio_sr = 1.0e4;
  /// Shape k of the per-bin gamma fluctuation of a smoke echo (k = 1: exponential speckle) [-].
  double smoke_fluctuation_shape = 4.0;
  /// Added to each ideal row's point-to-plane variance (LidarScanStats::ideal_information) [m²]:
  /// the odometry's `lidar.residual_variance_floor_m2` default, so that the truth of the
  /// geometric detector weighs its rows as the odometry does and shares its threshold's scale.
  double ideal_residual_floor_m2 = 1.0e-3;
};

/// 4D radar model parameters (Oculii Eagle-like): persistent scatterers and a radar equation.
struct RadarModel {
  double rate_hz = 12.5;              ///< scan rate [Hz]
  double fov_azimuth_rad = 2.0944;    ///< full azimuth FOV [rad] (120°)
  double fov_elevation_rad = 0.6981;  ///< full elevation FOV [rad] (40°, Eagle user's manual)
  double max_range_m = 120.0;         ///< maximum reported range [m]
  /// Radar-equation constant: SNR of a 1 m² target at 1 m on boresight [dB].
  double snr_1m2_at_1m_db = 105.0;
  double snr_threshold_db = 12.0;  ///< detection threshold on the SNR (CFAR) [dB]
  double scatterers_per_m2 = 1.0;  ///< persistent scatterers per m² of rock, floor, shotcrete
  double metal_scatterers_per_m2 = 5.0;  ///< the same on metal clutter (pillars, pipe, bolts)
  double rcs_spread_db = 5.0;            ///< 1σ log-normal spread of the scatterers' RCS [dB]
  /// Radar travel over which a scatterer's power fluctuation decorrelates [m].
  double fluctuation_length_m = 0.3;
  double multipath_loss_smooth_db = 14.0;  ///< loss per specular bounce off a smooth wall [dB]
  double multipath_loss_rough_db = 12.0;   ///< loss per bounce off rough rock or the floor [dB]
  /// Extra loss of a single-bounce path: a scatterer's bistatic return is weaker than its
  /// backscatter [dB].
  double bistatic_loss_db = 15.0;
  /// Returns more than this below the strongest of their range–Doppler cell are masked [dB].
  double dynamic_range_db = 20.0;
  int false_alarms_per_scan = 5;       ///< uniformly spread false alarms [-]
  double range_step_m = 0.1;           ///< range bin step of the output [m]
  double doppler_step_mps = 0.05;      ///< Doppler bin step of the output [m/s]
  double angle_step_rad = 0.0021817;   ///< azimuth/elevation bin step [rad] (0.125°)
  double doppler_scale_error = 0.003;  ///< measured = (1 + error)·true Doppler [-]
};

/// Camera model parameters: the robot's lamps, smoke optics beyond eq. (13), auto-exposure.
struct CameraModel {
  double rate_hz = 10.0;  ///< frame rate [Hz]
  /// Exposure time of the first frame; with auto_exposure off, of every frame [s].
  double exposure_s = 0.01;
  bool auto_exposure = true;     ///< adapt the exposure frame to frame to ae_target_dn
  double ae_target_dn = 100.0;   ///< target mean grey level of the auto-exposure [DN]
  double exposure_min_s = 5e-5;  ///< lower bound of the auto-exposure [s]
  double exposure_max_s = 0.05;  ///< upper bound of the auto-exposure [s]
  double ae_rate = 0.5;          ///< fraction of the log brightness error corrected per frame
  double light_range_m = 2.0;    ///< distance at which the robot's lights fall to half [m]
  double gain = 6.0;             ///< brightness gain at exposure 10 ms [-]
  double ambient = 0.03;         ///< ambient light level [0..1]
  double lamp_power = 1.0;       ///< lamp output relative to the default [-]
  double lamp_spacing_m = 0.4;   ///< lateral distance between the two lamps (camera between) [m]
  double lamp_half_angle_rad = 0.5236;  ///< half-power half-angle of each lamp's beam [rad]
  double smoke_phase_g = 0.7;  ///< Henyey–Greenstein asymmetry of the smoke's phase function [-]
  /// Share of the scattering that stays within the small-angle forward lobe (blurs, not lost) [-].
  double forward_scatter_fraction = 0.5;
  /// Angular 1σ of the forward-scatter blur per √(optical depth) [rad].
  double forward_blur_rad = 0.02;
  double glint_strength = 3.0;  ///< peak specular reflectance of coal and metal facets [-]
};

/// Wheel odometry model parameters (a skid-steer base, Husky-class).
struct WheelModel {
  double rate_hz = 50.0;   ///< output rate [Hz]
  double scale = 1.0;      ///< scale error: measured = scale·true forward speed [-]
  bool yaw_rate = true;    ///< publish a yaw rate
  double track_m = 0.555;  ///< geometric track (wheel separation) [m]
  /// The driver's yaw rate is (v_r − v_l)/(multiplier·track); Husky's driver uses 1.5 [-].
  double driver_track_multiplier = 1.5;
  /// True effective track B_eff = multiplier·track (wheel-ground slip in turns), mean [-].
  double effective_track_multiplier = 1.7;
  double effective_track_variation_pct = 15.0;  ///< amplitude of B_eff's variation along the path
  double latency_s = 0.02;        ///< stamp − measurement time (not hardware-synchronised) [s]
  double stamp_jitter_s = 0.002;  ///< 1σ jitter of that latency [s]
  double slip_bursts_per_100m = 2.0;  ///< short random slip bursts along the path [1/100 m]
  double slip_burst_length_m = 1.0;   ///< length of one burst [m]
  double slip_burst_ratio = 0.3;      ///< slip ratio inside a burst [-]
};

/// IMU model parameters.
struct ImuModel {
  double rate_hz = 200.0;                                ///< sample rate [Hz]
  Eigen::Vector3d gyro_bias0 = Eigen::Vector3d::Zero();  ///< initial gyro bias [rad/s]
  Eigen::Vector3d acc_bias0 = Eigen::Vector3d::Zero();   ///< initial accelerometer bias [m/s²]
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();  ///< per-axis scale-factor error [-]
  Eigen::Vector3d acc_scale = Eigen::Vector3d::Zero();   ///< per-axis scale-factor error [-]
  Eigen::Vector3d misalignment_rad = Eigen::Vector3d::Zero();  ///< sensor-axes rotation [rad]
  double vibration_acc_mps2 = 0.0;    ///< 1σ accelerometer vibration at cruise speed [m/s²]
  double vibration_gyro_radps = 0.0;  ///< 1σ gyro vibration at cruise speed [rad/s]
  double vibration_hz = 25.0;         ///< centre of the vibration band [Hz]
};

/// Robot motion along the centre line.
struct TrajectoryModel {
  double speed_mps = 0.3;           ///< cruise speed [m/s]
  double accel_time_s = 4.0;        ///< duration of the smooth start and stop ramps [s]
  double still_start_s = 2.0;       ///< standing still at the start (IMU initialisation) [s]
  double still_end_s = 1.0;         ///< standing still at the end [s]
  double lateral_offset_m = 0.0;    ///< offset from the centre line, left positive [m]
  double sensor_height_m = 0.6;     ///< IMU height above the floor [m]
  double max_yaw_rate_radps = 0.2;  ///< limit checked at load time [rad/s]
  /// Teleoperation-like heading wander: amplitude of a smooth lateral weave about the offset [m].
  double wander_offset_m = 0.25;
  double wander_wavelength_m = 5.0;  ///< base wavelength of the weave [m]
  double floor_roll_rad = 0.0175;    ///< floor-following roll amplitude [rad] (1°)
  double floor_pitch_rad = 0.0087;   ///< floor-following pitch amplitude on top of the grade [rad]
  double floor_wavelength_m = 3.0;   ///< base wavelength of the floor undulation [m]
  Eigen::Vector3d start_position_m = Eigen::Vector3d::Zero();  ///< centre-line start in G [m]
  double start_heading_rad = 0.0;  ///< initial heading (yaw of the centre line) [rad]
};

/// A full scenario.
struct Scenario {
  std::string name;            ///< scenario name
  std::uint64_t seed = 1;      ///< random seed (same seed → same data)
  double width_m = 4.5;        ///< tunnel floor width [m]
  double wall_height_m = 2.2;  ///< height of the vertical side walls [m]
  double arch_height_m = 1.0;  ///< rise of the roof arch above the walls [m]
  /// How far the tunnel continues beyond the route's end before its end wall [m].
  double end_extension_m = 4.0;
  std::vector<TunnelSection> sections;  ///< centre line, in order
  std::vector<SmokeZone> smoke;         ///< smoke zones
  std::vector<SlipZone> slip;           ///< wheel-slip zones
  std::vector<SensorFault> faults;      ///< sensor faults (none by default)
  TrajectoryModel trajectory;           ///< motion
  ImuModel imu;                         ///< IMU model
  LidarModel lidar;                     ///< LiDAR model
  RadarModel radar;                     ///< radar model
  CameraModel camera;                   ///< camera model
  WheelModel wheel;                     ///< wheel odometry model
  Calibration calibration;              ///< rig calibration and noise (what a pipeline reads)
  int control_points = 20;              ///< number of total-station control points
  bool noiseless = false;               ///< disable every noise source (for tests)
  std::string yaml;                     ///< the YAML text it was parsed from (copied to datasets)

  /// Total centre-line length [m].
  [[nodiscard]] double path_length_m() const {
    double s = 0.0;
    for (const auto& sec : sections) s += sec.length_m;
    return s;
  }
};

/// Parses a scenario from YAML text. `source` names the file in error messages.
/// @throws std::invalid_argument naming the key and the value on a missing key, a wrong unit
///         (e.g. `speed` instead of `speed_mps`) or an impossible value.
Scenario parse_scenario_yaml(const std::string& yaml_text, const std::string& source = "<string>");

/// Loads a scenario from a YAML file. @throws std::invalid_argument (bad content or unreadable
/// file).
Scenario load_scenario_file(const std::string& path);

/// Names of the built-in scenarios: mine, corridor, smoke, room.
std::vector<std::string> builtin_scenario_names();

/// YAML text of a built-in scenario. @throws std::invalid_argument for an unknown name.
std::string builtin_scenario_yaml(const std::string& name);

/// A built-in scenario by name, or a YAML file when `name_or_path` is not a built-in name.
Scenario resolve_scenario(const std::string& name_or_path);

/// Checks the values of a scenario (also called by the parser).
/// @throws std::invalid_argument naming the key and the value.
void validate_scenario(const Scenario& scenario);

}  // namespace fire_livwo
