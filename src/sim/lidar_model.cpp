// LiDAR model (see lidar_model.hpp).
#include <fire_livwo/sim/lidar_model.hpp>

#include <fire_livwo/detect/geometric_hessian.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace fire_livwo {
namespace {
// Rosette of the non-repetitive pattern: radial oscillation and precession frequencies [Hz].
// Incommensurate, so the pattern never repeats and coverage grows with integration time.
constexpr double kRadialHz = 183.71;
constexpr double kPrecessHz = 12.347;
}  // namespace

LidarSimulator::LidarSimulator(const Scenario& scenario, const World& world,
                               const SmokeField& smoke, const CentreLine& line)
    : model_(scenario.lidar),
      T_I_L_(scenario.calibration.T_I_L),
      range_sigma_(scenario.calibration.noise.lidar_range_m),
      bearing_sigma_(scenario.lidar.bearing_noise_rad),
      budget_(scenario.lidar),
      noiseless_(scenario.noiseless),
      world_(world),
      smoke_(smoke),
      line_(line),
      rng_(scenario.seed, 2) {}

Eigen::Vector3d LidarSimulator::beam_direction(double t_abs, int line) const {
  const double phase_line = 2.0 * M_PI * line / model_.lines;
  const double rho = std::sin(2.0 * M_PI * kRadialHz * t_abs + 0.5 * phase_line);
  const double alpha = 2.0 * M_PI * kPrecessHz * t_abs + phase_line;
  const double az = 0.5 * model_.fov_horizontal_rad * rho * std::cos(alpha);
  const double el = 0.5 * model_.fov_vertical_rad * rho * std::sin(alpha);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

LidarScan LidarSimulator::scan(double t0, const PoseFunction& pose, LidarScanStats* stats) {
  LidarScan out;
  out.t = t0;
  out.points.reserve(static_cast<std::size_t>(model_.points_per_scan));
  LidarScanStats st;
  const double period = 1.0 / model_.rate_hz;
  const int n = model_.points_per_scan;
  const Eigen::Matrix3d R_I_L = T_I_L_.linear();
  const Eigen::Vector3d t_I_L = T_I_L_.translation();
  // Smoke is a function of the path position; the scan spans centimetres of travel.
  const TrajectoryState x0 = pose(t0);
  const double s0 = line_.project(x0.p_G_I + x0.R_G_I * t_I_L, s_hint_);
  s_hint_ = s0;
  const Eigen::Vector3d tangent = line_.at(s0).tangent();
  // Each point is taken from the pose at its own time (real motion distortion). Poses are
  // evaluated at kKnots instants across the scan and interpolated (slerp / linear): at robot
  // speeds the interpolation error is below 1e-6 m.
  constexpr int kKnots = 20;
  std::array<Eigen::Quaterniond, kKnots + 1> q;
  std::array<Eigen::Vector3d, kKnots + 1> pk;
  for (int k = 0; k <= kKnots; ++k) {
    const TrajectoryState xk = k == 0 ? x0 : pose(t0 + period * k / kKnots);
    q[static_cast<std::size_t>(k)] = Eigen::Quaterniond(xk.R_G_I);
    pk[static_cast<std::size_t>(k)] = xk.p_G_I;
  }
  const bool first_only = model_.return_mode == LidarReturnMode::kFirst;
  GeometricHessianAccumulator ideal;  // LidarScanStats::ideal_information
  for (int i = 0; i < n; ++i) {
    const double dt = period * i / n;
    const int ring = i % model_.lines;
    const Eigen::Vector3d d_L = beam_direction(t0 + dt, ring);
    const double f = dt / period * kKnots;
    const auto j = static_cast<std::size_t>(std::min(kKnots - 1, static_cast<int>(f)));
    const double a = f - static_cast<double>(j);
    const Eigen::Matrix3d R = q[j].slerp(a, q[j + 1]).toRotationMatrix();
    const Eigen::Vector3d p_G = (1.0 - a) * pk[j] + a * pk[j + 1];
    const Eigen::Vector3d origin = p_G + R * t_I_L;
    const Eigen::Vector3d dir = R * (R_I_L * d_L);
    ++st.beams;
    RayHit hit;
    const bool has_hit = world_.intersect(origin, dir, model_.max_range_m, hit);
    const double surface_range = has_hit ? hit.range : model_.max_range_m;
    const double ds_per_m = dir.dot(tangent);
    // The surface echo, behind the two-way optical depth along the beam.
    std::optional<LidarEcho> wall;
    if (has_hit) {
      const double cos_inc = hit.normal.dot(dir);
      const double rho_cos = world_.albedo(hit) * std::abs(cos_inc);
      const double t = std::exp(-smoke_.optical_depth(s0, ds_per_m, hit.range, true));
      wall = budget_.surface(rho_cos, t, hit.range);
      // The ideal row: detectable in clear air (in clear air that is `wall` itself).
      const bool clear_detectable =
          t == 1.0 ? wall.has_value() : budget_.surface(rho_cos, 1.0, hit.range).has_value();
      if (clear_detectable && hit.range >= model_.min_range_m) {
        const double cos2 = cos_inc * cos_inc, r_b = hit.range * bearing_sigma_;
        const double var = range_sigma_ * range_sigma_ * cos2 + r_b * r_b * (1.0 - cos2) +
                           model_.ideal_residual_floor_m2;
        ideal.add_point(hit.point, hit.normal, std::sqrt(std::max(var, 1e-6)), R, p_G);
      }
    }
    // Smoke as a soft target in range bins before the surface.
    SmokeEchoes smoke = budget_.smoke(smoke_, s0, ds_per_m, surface_range, first_only, rng_);
    if (model_.smoke_echo_report_prob < 1.0) {
      if (smoke.first && rng_.uniform() >= model_.smoke_echo_report_prob) smoke = SmokeEchoes{};
    }
    // Return selection: first, strongest, or both (one point when they coincide).
    std::array<const LidarEcho*, 2> picked{nullptr, nullptr};
    const LidarEcho* first = smoke.first ? &*smoke.first : (wall ? &*wall : nullptr);
    const LidarEcho* strongest = wall ? &*wall : nullptr;
    if (smoke.strongest && (!strongest || smoke.strongest->strength > strongest->strength)) {
      strongest = &*smoke.strongest;
    }
    switch (model_.return_mode) {
      case LidarReturnMode::kFirst:
        picked[0] = first;
        break;
      case LidarReturnMode::kStrongest:
        picked[0] = strongest;
        break;
      case LidarReturnMode::kDual:
        picked[0] = first;
        if (strongest != first) picked[1] = strongest;
        break;
    }
    if (!picked[0]) {
      ++st.lost;
      continue;
    }
    // Bearing noise: the beam leaves a little off its nominal direction (one draw per beam).
    Eigen::Vector3d d_meas = d_L;
    if (!noiseless_ && bearing_sigma_ > 0.0) {
      const Eigen::Vector3d e1 = d_L.unitOrthogonal();
      const Eigen::Vector3d e2 = d_L.cross(e1);
      d_meas =
          (d_L + rng_.normal(bearing_sigma_) * e1 + rng_.normal(bearing_sigma_) * e2).normalized();
    }
    for (const LidarEcho* e : picked) {
      if (!e) continue;
      double range = e->range_m;
      if (!noiseless_) range += rng_.normal(range_sigma_);
      if (range < model_.min_range_m) continue;  // the sensor measures nothing closer
      if (e->label == PointLabel::kSmoke) {
        ++st.smoke_returns;
      } else {
        ++st.wall_returns;
      }
      LidarPoint p;
      p.p_L = (range * d_meas).cast<float>();
      // Reflectivity byte as the AVIA reports it: the received strength range-compensated on
      // the hard-target equation, 0–255.
      p.intensity = static_cast<float>(std::clamp(std::round(255.0 * e->reflectivity), 0.0, 255.0));
      p.time_offset = static_cast<float>(dt);
      p.ring = static_cast<std::uint16_t>(ring);
      p.label = static_cast<std::uint8_t>(e->label);
      out.points.push_back(p);
    }
  }
  st.ideal_information = ideal.hessian();
  if (stats) *stats = st;
  return out;
}

}  // namespace fire_livwo
