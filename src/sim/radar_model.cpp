// 4D radar model (see radar_model.hpp).
#include <fire_livwo/sim/radar_model.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

namespace fire_livwo {

Eigen::Vector3d radar_velocity(const TrajectoryState& x, const Eigen::Isometry3d& T_I_R) {
  const Eigen::Vector3d v_I = x.R_G_I.transpose() * x.v_G + x.omega_I.cross(T_I_R.translation());
  return T_I_R.linear().transpose() * v_I;
}

namespace {

constexpr double kMinRangeM = 0.3;       // nothing is reported closer [m]
constexpr double kAngleSnrRefDb = 20.0;  // angle σ doubles in variance at this SNR [dB]
constexpr double kFluctuationCapDb = 11.0;
constexpr double kLineStepM = 0.5;       // spacing of the mirror planes along the line [m]
constexpr double kCellRangeM = 0.3;      // range resolution cell of the masking [m]
constexpr double kCellDopplerMps = 0.1;  // Doppler resolution cell of the masking [m/s]  //
                                         // 10·log₁₀ 12.6: P(F > cap) = e^−12.6 ≈ 3e-6

/// The angular law of a surface: backscatter coefficient at normal incidence σ⁰ [dB m²/m²]
/// and exponent n of |cos θ|^n (2: diffuse rough rock; large: specular smooth surface).
struct SurfaceLaw {
  double sigma0_db;
  double exponent;
  bool metal;
};

SurfaceLaw surface_law(Material m, WallTexture t) {
  switch (m) {
    case Material::kPillar:
    case Material::kPipe:
    case Material::kCableTray:
    case Material::kRoofBolt:
      return {5.0, 1.0, true};  // edges, bolts, brackets: strong, broad
    case Material::kFloor:
      return {-15.0, 2.0, false};  // gravel floor: rough
    case Material::kEndWall:
    case Material::kWall:
      break;
  }
  switch (t) {
    case WallTexture::kRich:
      return {-10.0, 2.0, false};  // coal / rock: rough, diffuse
    case WallTexture::kWeak:
      return {-10.0, 6.0, false};  // plain wall: fairly smooth
    case WallTexture::kRepetitive:
      return {-10.0, 12.0, false};  // shotcrete: smooth, specular (little at grazing incidence)
  }
  return {-10.0, 2.0, false};
}

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// A standard normal pair from a hash (Box–Muller), for lattice point k of stream `key`.
Eigen::Vector2d hashed_normal_pair(std::uint64_t key, std::int64_t k) {
  const std::uint64_t h1 = mix64(key ^ mix64(static_cast<std::uint64_t>(k)));
  const std::uint64_t h2 = mix64(h1 + 0x632BE59BD9B4E019ULL);
  const double u1 = (static_cast<double>(h1 >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;
  const double rho = std::sqrt(-2.0 * std::log(u1));
  return {rho * std::cos(2.0 * M_PI * u2), rho * std::sin(2.0 * M_PI * u2)};
}

/// Unit-mean exponential power fluctuation (Swerling I amplitude statistics), continuous in the
/// radar's path position s: a complex Gaussian amplitude interpolated between lattice points
/// `length` apart with weights cos, sin (variance preserved), so consecutive frames see nearly the
/// same value and frames a few `length` apart independent ones.
double fluctuation(std::uint64_t key, double s, double length) {
  const double x = s / length;
  const double fx = std::floor(x);
  const auto k = static_cast<std::int64_t>(fx);
  const double w = 0.5 * M_PI * (x - fx);
  const Eigen::Vector2d a =
      std::cos(w) * hashed_normal_pair(key, k) + std::sin(w) * hashed_normal_pair(key, k + 1);
  return 0.5 * a.squaredNorm();
}

/// Two-way antenna pattern gain of a direction in R (element pattern cos az·cos el each way).
double pattern_gain(const Eigen::Vector3d& u_R) {
  const double c_el = std::sqrt(std::max(0.0, 1.0 - u_R.z() * u_R.z()));
  const double c_az = c_el > 1e-9 ? std::max(0.0, u_R.x()) / c_el : 0.0;
  return c_az * c_az * c_el * c_el;
}

/// Quantises v to the nearest multiple of step (no-op for step 0).
double quantise(double v, double step) { return step > 0.0 ? std::round(v / step) * step : v; }

}  // namespace

RadarSimulator::RadarSimulator(const Scenario& scenario, const World& world)
    : model_(scenario.radar),
      T_I_R_(scenario.calibration.T_I_R),
      noise_(scenario.calibration.noise),
      noiseless_(scenario.noiseless),
      world_(world),
      line_(scenario),
      half_width_m_(0.5 * scenario.width_m),
      seed_(scenario.seed),
      rng_(scenario.seed, 3) {
  // Scatterers drawn once per triangle: Poisson-like count density·area, uniform position,
  // log-normal RCS about σ⁰/density (so an area's scatterers sum to σ⁰·area on average).
  Random draw(scenario.seed, 103);
  const TriangleMesh& mesh = world.mesh();
  const double ln10 = std::log(10.0);
  const double spread = model_.rcs_spread_db * ln10 / 10.0;  // σ of ln RCS
  const double mean_fix = std::exp(-0.5 * spread * spread);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double area = 0.5 * cr.norm();
    if (area <= 0.0) continue;
    const SurfaceLaw law = surface_law(mesh.materials[t], mesh.textures[t]);
    const double density = law.metal ? model_.metal_scatterers_per_m2 : model_.scatterers_per_m2;
    if (density <= 0.0) continue;
    const int n = static_cast<int>(std::floor(density * area + draw.uniform()));
    for (int k = 0; k < n; ++k) {
      double u = draw.uniform(), v = draw.uniform();
      if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
      RadarScatterer sc;
      sc.p_G = a + u * (b - a) + v * (c - a);
      sc.n_G = cr / (2.0 * area);
      sc.s = (1.0 - u - v) * mesh.vertex_s[tri[0]] + u * mesh.vertex_s[tri[1]] +
             v * mesh.vertex_s[tri[2]];
      sc.rcs_m2 = std::pow(10.0, law.sigma0_db / 10.0) / density * mean_fix *
                  std::exp(spread * draw.normal());
      sc.exponent = law.exponent;
      sc.material = mesh.materials[t];
      scatterers_.push_back(sc);
    }
  }
  std::sort(scatterers_.begin(), scatterers_.end(),
            [](const RadarScatterer& p, const RadarScatterer& q) { return p.s < q.s; });
  scatterer_s_.reserve(scatterers_.size());
  for (std::size_t i = 0; i < scatterers_.size(); ++i) {
    scatterers_[i].id = static_cast<std::uint32_t>(i);
    scatterer_s_.push_back(scatterers_[i].s);
  }
}

double RadarSimulator::mean_snr_db(const RadarScatterer& sc, double r, double cos_i,
                                   double pattern) const {
  const double sigma = sc.rcs_m2 * std::pow(std::abs(cos_i), sc.exponent) * pattern;
  return model_.snr_1m2_at_1m_db + 10.0 * std::log10(std::max(sigma, 1e-30)) -
         40.0 * std::log10(std::max(r, kMinRangeM));
}

bool RadarSimulator::visible(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const Eigen::Vector3d d = to - from;
  const double r = d.norm();
  RayHit hit;
  return !world_.intersect(from, d / r, r, hit) || hit.range >= r - 0.05;
}

void RadarSimulator::emit(const Apparent& a, RadarScan& out) {
  double range = a.p_R.norm();
  const Eigen::Vector3d u = a.p_R / range;
  double az = std::atan2(u.y(), u.x());
  double el = std::asin(std::clamp(u.z(), -1.0, 1.0));
  double doppler = a.doppler;
  double power = a.snr_db;
  if (!noiseless_) {
    // Angle σ: the beam widens off boresight (1/cos) and the estimate degrades at low SNR.
    const double snr_factor = std::sqrt(1.0 + std::pow(10.0, (kAngleSnrRefDb - a.snr_db) / 10.0));
    doppler = (1.0 + model_.doppler_scale_error) * doppler + rng_.normal(noise_.radar_doppler_mps);
    range += rng_.normal(noise_.radar_range_m);
    az += rng_.normal(noise_.radar_azimuth_rad * snr_factor / std::max(std::cos(az), 0.2));
    el += rng_.normal(noise_.radar_elevation_rad * snr_factor / std::max(std::cos(el), 0.2));
    power += rng_.normal(1.0);
    // The sensor reports bin indices times bin steps (Eagle detection format).
    range = quantise(range, model_.range_step_m);
    az = quantise(az, model_.angle_step_rad);
    el = quantise(el, model_.angle_step_rad);
    doppler = quantise(doppler, model_.doppler_step_mps);
  }
  RadarPoint p;
  p.p_R = (range *
           Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)))
              .cast<float>();
  p.doppler = static_cast<float>(doppler);
  p.power = static_cast<float>(power);
  p.label = static_cast<std::uint8_t>(a.label);
  out.points.push_back(p);
}

RadarScan RadarSimulator::scan(const TrajectoryState& x, RadarScanStats* stats) {
  RadarScan out;
  out.t = x.t;
  RadarScanStats st;
  const Eigen::Matrix3d R_G_R = x.R_G_I * T_I_R_.linear();
  const Eigen::Matrix3d R_R_G = R_G_R.transpose();
  const Eigen::Vector3d o = x.p_G_I + x.R_G_I * T_I_R_.translation();
  const Eigen::Vector3d v_R = radar_velocity(x, T_I_R_);
  const double ha = 0.5 * model_.fov_azimuth_rad;
  const double he = 0.5 * model_.fov_elevation_rad;
  const double thr = model_.snr_threshold_db;
  const double s_o = x.s;
  const double L = model_.fluctuation_length_m;
  auto in_fov = [&](const Eigen::Vector3d& u_R) {
    if (u_R.x() <= 0.0) return false;
    return std::abs(std::atan2(u_R.y(), u_R.x())) <= ha &&
           std::abs(std::asin(std::clamp(u_R.z(), -1.0, 1.0))) <= he;
  };
  // Mirror planes (inward normal, a point) at path position s: left wall, right wall, floor.
  // The centre line over the range window, every kLineStepM (CentreLine::at integrates: one call
  // per scatterer and mirror would dominate the cost).
  const double line_s0 = s_o - 5.0;
  line_table_.clear();
  for (double s = line_s0; s <= s_o + model_.max_range_m + 5.0; s += kLineStepM) {
    line_table_.push_back(line_.at(s));
  }
  auto mirror = [&](int m, double s, Eigen::Vector3d& w0, Eigen::Vector3d& n) {
    const auto k = std::clamp<long>(std::lround((s - line_s0) / kLineStepM), 0L,
                                    static_cast<long>(line_table_.size()) - 1);
    const CentreLinePoint& c = line_table_[static_cast<std::size_t>(k)];
    const Eigen::Vector3d left = c.left();
    if (m == 0) {
      n = -left, w0 = c.c + half_width_m_ * left;
    } else if (m == 1) {
      n = left, w0 = c.c - half_width_m_ * left;
    } else {
      n = (c.tangent() + c.grade * Eigen::Vector3d::UnitZ()).cross(left).normalized(), w0 = c.c;
    }
  };
  const auto lo = std::lower_bound(scatterer_s_.begin(), scatterer_s_.end(), s_o - 3.0);
  const auto hi = std::upper_bound(lo, scatterer_s_.end(), s_o + model_.max_range_m + 3.0);
  const auto i0 = static_cast<std::size_t>(lo - scatterer_s_.begin());
  const auto i1 = static_cast<std::size_t>(hi - scatterer_s_.begin());
  for (std::size_t i = i0; i < i1; ++i) {
    const RadarScatterer& sc = scatterers_[i];
    const Eigen::Vector3d d = sc.p_G - o;
    const double r = d.norm();
    if (r > model_.max_range_m || r < kMinRangeM) continue;
    const Eigen::Vector3d u = d / r;
    const Eigen::Vector3d u_R = R_R_G * u;
    const std::uint64_t key = mix64(seed_ ^ (0xA24BAED4963EE407ULL * (sc.id + 1ULL)));
    int vis = -1;  // line of sight radar → scatterer, cast once when first needed
    auto direct_visible = [&] {
      if (vis < 0) vis = visible(o, sc.p_G) ? 1 : 0;
      return vis == 1;
    };
    // --- the direct echo ---
    if (in_fov(u_R)) {
      ++st.candidates;
      const double snr0 = mean_snr_db(sc, r, sc.n_G.dot(u), pattern_gain(u_R));
      if (snr0 + kFluctuationCapDb >= thr) {
        const double snr = snr0 + 10.0 * std::log10(std::max(fluctuation(key, s_o, L), 1e-30));
        if (snr >= thr && direct_visible()) {
          found_.push_back({r * u_R, -u_R.dot(v_R), snr, PointLabel::kSurface, false});
        }
      }
    }
    // --- multipath via a mirror (image method): the double bounce o→H→P→H→o appears at the
    // mirror image P' (range |P'−o|, Doppler of a static point there); the single bounces
    // o→P→H→o and o→H→P→o appear at range (r + r')/2 along u' and along u, with the mean of the
    // two legs' range rates (a Doppler consistently wrong for their apparent position).
    const double loss_min =
        std::min(model_.multipath_loss_smooth_db, model_.multipath_loss_rough_db);
    for (int m = 0; m < (noiseless_ ? 0 : 3); ++m) {
      Eigen::Vector3d w0, n;
      mirror(m, 0.5 * (s_o + sc.s), w0, n);
      double dist_o = (o - w0).dot(n), dist_p = (sc.p_G - w0).dot(n);
      if (dist_o <= 0.05 || dist_p <= 0.05) continue;  // on or behind this mirror
      // Refine the plane at the specular point's path position.
      mirror(m, s_o + (sc.s - s_o) * dist_o / (dist_o + dist_p), w0, n);
      dist_o = (o - w0).dot(n), dist_p = (sc.p_G - w0).dot(n);
      if (dist_o <= 0.05 || dist_p <= 0.05) continue;
      const Eigen::Vector3d img = sc.p_G - 2.0 * dist_p * n;
      const Eigen::Vector3d dm = img - o;
      const double rm = dm.norm();
      if (rm > model_.max_range_m) continue;
      const Eigen::Vector3d um = dm / rm;
      const Eigen::Vector3d um_R = R_R_G * um;
      const bool fov_m = in_fov(um_R), fov_d = in_fov(u_R);
      if (!fov_m) continue;  // every multipath path enters or leaves along u'
      const double t_h = rm * dist_o / (dist_o + dist_p);
      const Eigen::Vector3d H = o + t_h * um;
      const Eigen::Vector3d hp = (sc.p_G - H).normalized();
      const double cos_m = sc.n_G.dot(hp), cos_d = sc.n_G.dot(u);
      const double g_m = pattern_gain(um_R), g_d = fov_d ? pattern_gain(u_R) : 0.0;
      // Mean SNRs before the bounce losses.
      const double snr_double = mean_snr_db(sc, rm, cos_m, g_m);
      // Bistatic: |cos θ|^(n/2)·|cos θ'|^(n/2), one-way pattern gain each way.
      const double sigma_single = sc.rcs_m2 * std::pow(std::abs(cos_m), 0.5 * sc.exponent) *
                                  std::pow(std::abs(cos_d), 0.5 * sc.exponent) *
                                  std::sqrt(g_m * g_d);
      const double snr_single =
          model_.snr_1m2_at_1m_db + 10.0 * std::log10(std::max(sigma_single, 1e-30)) -
          20.0 * std::log10(std::max(r, kMinRangeM)) - 20.0 * std::log10(std::max(rm, kMinRangeM));
      if (std::max(snr_double - 2.0 * loss_min, snr_single - loss_min - model_.bistatic_loss_db) +
              kFluctuationCapDb <
          thr) {
        continue;
      }
      // The specular point must be on the mirror surface (not in a recess, not clutter), and
      // the leg H→P clear.
      RayHit hit;
      if (!world_.intersect(o, um, t_h + 0.5, hit) || std::abs(hit.range - t_h) > 0.3 ||
          !(hit.material == Material::kWall || hit.material == Material::kFloor)) {
        continue;
      }
      if (!visible(hit.point + 1e-3 * hit.normal, sc.p_G)) continue;
      const double loss = hit.texture == WallTexture::kRich || hit.material == Material::kFloor
                              ? model_.multipath_loss_rough_db
                              : model_.multipath_loss_smooth_db;
      const std::uint64_t gkey = mix64(key + 0x9E37ULL * static_cast<std::uint64_t>(m + 1));
      const double f_double = fluctuation(gkey, s_o, L);
      const double snr_m = snr_double - 2.0 * loss + 10.0 * std::log10(std::max(f_double, 1e-30));
      if (snr_m >= thr) {
        found_.push_back({rm * um_R, -um_R.dot(v_R), snr_m, PointLabel::kGhost, true});
      }
      if (!fov_d || !direct_visible()) continue;
      const double r_app = 0.5 * (r + rm);
      const double d_single = -0.5 * (u_R + um_R).dot(v_R);
      for (int k = 0; k < 2; ++k) {
        const double f = fluctuation(mix64(gkey + 17ULL + static_cast<std::uint64_t>(k)), s_o, L);
        const double snr_s =
            snr_single - loss - model_.bistatic_loss_db + 10.0 * std::log10(std::max(f, 1e-30));
        if (snr_s < thr) continue;
        found_.push_back(
            {r_app * (k == 0 ? um_R : u_R), d_single, snr_s, PointLabel::kGhost, false});
      }
    }
  }
  // Dynamic range: the angle spectrum of a range–Doppler cell has sidelobes `dynamic_range_db`
  // below its strongest return, so weaker returns of that cell and its neighbours are masked
  // (what lets strong scatterers, not every visible one, through in a cluttered tunnel).
  cell_max_.clear();
  auto cell_key = [](const Apparent& a, int dr, int dd) {
    const auto rk = static_cast<std::int64_t>(std::floor(a.p_R.norm() / kCellRangeM)) + dr;
    const auto dk = static_cast<std::int64_t>(std::floor(a.doppler / kCellDopplerMps)) + dd;
    return (rk << 24) ^ (dk & 0xFFFFFF);
  };
  for (const Apparent& a : found_) {
    auto [it, fresh] = cell_max_.try_emplace(cell_key(a, 0, 0), a.snr_db);
    if (!fresh) it->second = std::max(it->second, a.snr_db);
  }
  for (const Apparent& a : found_) {
    double strongest = a.snr_db;
    for (int dr = -1; dr <= 1; ++dr) {
      for (int dd = -1; dd <= 1; ++dd) {
        const auto it = cell_max_.find(cell_key(a, dr, dd));
        if (it != cell_max_.end()) strongest = std::max(strongest, it->second);
      }
    }
    if (a.snr_db < strongest - model_.dynamic_range_db) continue;
    emit(a, out);
    if (a.label == PointLabel::kSurface) {
      ++st.detections;
    } else {
      ++st.ghosts;
      st.mirror_ghosts += a.mirror ? 1 : 0;
    }
  }
  found_.clear();
  if (!noiseless_) {
    for (int i = 0; i < model_.false_alarms_per_scan; ++i) {
      const double az = rng_.uniform(-ha, ha);
      const double el = rng_.uniform(-he, he);
      const double r = rng_.uniform(1.0, 0.7 * model_.max_range_m);
      const Eigen::Vector3d u_R(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                std::sin(el));
      emit({r * u_R, rng_.uniform(-2.0, 2.0), thr + rng_.uniform(0.0, 3.0), PointLabel::kFalseAlarm,
            false},
           out);
      ++st.false_alarms;
    }
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace fire_livwo
