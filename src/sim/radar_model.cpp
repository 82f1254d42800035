// 4D radar model (see radar_model.hpp).
#include <fire_livwo/sim/radar_model.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {

Eigen::Vector3d radar_velocity(const TrajectoryState& x, const Eigen::Isometry3d& T_I_R) {
  const Eigen::Vector3d v_I = x.R_G_I.transpose() * x.v_G + x.omega_I.cross(T_I_R.translation());
  return T_I_R.linear().transpose() * v_I;
}

RadarSimulator::RadarSimulator(const Scenario& scenario, const World& world)
    : model_(scenario.radar),
      T_I_R_(scenario.calibration.T_I_R),
      noise_(scenario.calibration.noise),
      noiseless_(scenario.noiseless),
      world_(world),
      rng_(scenario.seed, 3) {}

namespace {

/// Relative radar cross-section of a material (metal clutter reflects strongly).
double rcs_factor(Material m) {
  switch (m) {
    case Material::kPillar:
    case Material::kPipe:
    case Material::kCableTray:
    case Material::kRoofBolt:
      return 4.0;
    case Material::kFloor:
      return 0.3;
    default:
      return 1.0;
  }
}

/// Signal-to-noise ratio of an echo [dB] (radar equation: ∝ σ·cos θ / r⁴).
double snr_db(double rcs, double cos_i, double r) {
  return 70.0 + 10.0 * std::log10(rcs * std::max(cos_i, 0.05)) -
         40.0 * std::log10(std::max(r, 0.5));
}

}  // namespace

RadarScan RadarSimulator::scan(const TrajectoryState& x, RadarScanStats* stats) {
  RadarScan out;
  out.t = x.t;
  RadarScanStats st;
  const Eigen::Matrix3d R_G_R = x.R_G_I * T_I_R_.linear();
  const Eigen::Vector3d origin = x.p_G_I + x.R_G_I * T_I_R_.translation();
  const Eigen::Vector3d v_R = radar_velocity(x, T_I_R_);
  const double ha = 0.5 * model_.fov_azimuth_rad;
  const double he = 0.5 * model_.fov_elevation_rad;
  auto emit = [&](const Eigen::Vector3d& p_true_R, double power, std::uint8_t label) {
    // Doppler of a static point: range rate = −u·v_R (positive receding), then noise.
    const double r = p_true_R.norm();
    const Eigen::Vector3d u = p_true_R / r;
    double doppler = -u.dot(v_R);
    double range = r;
    double az = std::atan2(u.y(), u.x());
    double el = std::asin(std::clamp(u.z(), -1.0, 1.0));
    if (!noiseless_) {
      doppler += rng_.normal(noise_.radar_doppler_mps);
      range += rng_.normal(noise_.radar_range_m);
      az += rng_.normal(noise_.radar_azimuth_rad);
      el += rng_.normal(noise_.radar_elevation_rad);
      power += rng_.normal(1.0);
    }
    RadarPoint p;
    p.p_R = (range * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                     std::sin(el)))
                .cast<float>();
    p.doppler = static_cast<float>(doppler);
    p.power = static_cast<float>(power);
    p.label = label;
    out.points.push_back(p);
  };
  for (int i = 0; i < model_.rays_per_scan; ++i) {
    const double az = rng_.uniform(-ha, ha);
    const double el = rng_.uniform(-he, he);
    const double pick = rng_.uniform();
    const double ghost_pick = rng_.uniform();
    const Eigen::Vector3d d_R(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    const Eigen::Vector3d dir = R_G_R * d_R;
    RayHit hit;
    if (!world_.intersect(origin, dir, model_.max_range_m, hit)) continue;
    const double cos_i = std::abs(hit.normal.dot(dir));
    const double rcs = rcs_factor(hit.material);
    const double snr = snr_db(rcs, cos_i, hit.range);
    const double p_det = std::min(1.0, model_.detect_prob * rcs * (0.3 + 0.7 * cos_i));
    if (snr < 5.0 || pick >= p_det) continue;
    emit(hit.range * d_R, snr, 0);
    ++st.detections;
    // Multipath: a specular bounce off the surface reaching a second surface appears as a static
    // mirror image behind the first one, at range r₁ + r₂ along the original direction.
    if (!noiseless_ && ghost_pick < model_.multipath_prob) {
      const Eigen::Vector3d d2 = dir - 2.0 * dir.dot(hit.normal) * hit.normal;
      RayHit hit2;
      const double remaining = model_.max_range_m - hit.range;
      if (remaining > 0.5 && world_.intersect(hit.point + 1e-3 * hit.normal, d2, remaining, hit2)) {
        const double apparent = hit.range + hit2.range;
        emit(apparent * d_R, snr_db(rcs_factor(hit2.material), 1.0, apparent) - 6.0, 2);
        ++st.ghosts;
      }
    }
  }
  if (!noiseless_) {
    for (int i = 0; i < model_.false_alarms_per_scan; ++i) {
      const double az = rng_.uniform(-ha, ha);
      const double el = rng_.uniform(-he, he);
      const double r = rng_.uniform(1.0, 0.7 * model_.max_range_m);
      RadarPoint p;
      p.p_R = (r * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                   std::sin(el)))
                  .cast<float>();
      p.doppler = static_cast<float>(rng_.uniform(-2.0, 2.0));
      p.power = static_cast<float>(rng_.uniform(3.0, 8.0));
      p.label = 3;  // false alarm
      out.points.push_back(p);
      ++st.false_alarms;
    }
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace fire_livwo
