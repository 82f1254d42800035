// Camera model (see camera_model.hpp and docs/simulator.md, "Camera").
#include <fire_livwo/sim/camera_model.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#ifdef FIRE_LIVWO_SIM_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include <fire_livwo/sim/random.hpp>

namespace fire_livwo {
namespace {

constexpr double kMaxDepth = 80.0;           // rays beyond this see nothing lit [m]
constexpr double kReferenceExposure = 0.01;  // exposure at which `gain` is specified [s]
constexpr int kTile = 16;                    // render tile: 16 packets of 4×4 rays [px]
constexpr int kNode = 8;                     // spacing of the veil grid [px]
constexpr double kGlintExponent = 200.0;     // specular lobe: half maximum at ≈ 4.8° [-]
// Range knots of the per-node veil integral: dense near the camera, where the lamps' beams
// enter the field of view and dense smoke puts all of the backscatter [m].
constexpr std::array<double, 18> kKnots = {0.0, 0.15, 0.3, 0.45, 0.6, 0.8,  1.0,  1.3,  1.7,
                                           2.2, 3.0,  4.0, 6.0,  9.0, 14.0, 22.0, 40.0, kMaxDepth};
constexpr int kSegments = static_cast<int>(kKnots.size()) - 1;
// Optical depth over which multiple scattering builds the veil up from its single-scattering
// value to the airlight A of dense smoke [-].
constexpr double kMultipleScatterDepth = 1.0;
// Forward-scatter blur pyramid: level k is the scattered image blurred to ≈ kLevelSigma[k] px
// (5-tap binomial pyrDown steps, bilinear read-back).
constexpr int kLevels = 5;
constexpr std::array<double, kLevels> kLevelSigma = {0.0, 1.3, 2.8, 5.6, 11.3};

/// Unit-variance Gaussian-like draw from one 64-bit word: the sum of four 16-bit uniforms
/// (Irwin–Hall, variance 1/3 before scaling). Pixel noise needs the variance, not the tails,
/// and this is ≈ 10× cheaper than Box–Muller.
inline double pixel_gauss(Random& rng) {
  const std::uint64_t w = rng.next();
  const double sum =
      static_cast<double>((w & 0xFFFF) + ((w >> 16) & 0xFFFF) + ((w >> 32) & 0xFFFF) + (w >> 48)) *
      (1.0 / 65536.0);
  return (sum - 2.0) * 1.7320508075688772;
}

/// One image level (row-major floats).
struct Plane {
  int w = 0, h = 0;
  std::vector<float> v;
  [[nodiscard]] float at(int x, int y) const {
    return v[static_cast<std::size_t>(std::clamp(y, 0, h - 1) * w + std::clamp(x, 0, w - 1))];
  }
  /// Bilinear read at a full-resolution pixel centre (u, v) of a level `scale` times smaller.
  [[nodiscard]] float sample(int u, int vv, double scale) const {
    const double x = (u + 0.5) / scale - 0.5, y = (vv + 0.5) / scale - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    const auto ax = static_cast<float>(x - fx), ay = static_cast<float>(y - fy);
    const float top = at(ix, iy) + ax * (at(ix + 1, iy) - at(ix, iy));
    const float bot = at(ix, iy + 1) + ax * (at(ix + 1, iy + 1) - at(ix, iy + 1));
    return top + ay * (bot - top);
  }
};

/// Half-resolution level: separable [1 4 6 4 1]/16 then every second sample.
Plane pyr_down(const Plane& src) {
  Plane tmp{(src.w + 1) / 2, src.h, {}};
  tmp.v.resize(static_cast<std::size_t>(tmp.w * tmp.h));
  for (int y = 0; y < src.h; ++y) {
    for (int x = 0; x < tmp.w; ++x) {
      const int c = 2 * x;
      tmp.v[static_cast<std::size_t>(y * tmp.w + x)] =
          (src.at(c - 2, y) + 4.0f * src.at(c - 1, y) + 6.0f * src.at(c, y) +
           4.0f * src.at(c + 1, y) + src.at(c + 2, y)) *
          (1.0f / 16.0f);
    }
  }
  Plane dst{tmp.w, (src.h + 1) / 2, {}};
  dst.v.resize(static_cast<std::size_t>(dst.w * dst.h));
  for (int y = 0; y < dst.h; ++y) {
    const int c = 2 * y;
    for (int x = 0; x < dst.w; ++x) {
      dst.v[static_cast<std::size_t>(y * dst.w + x)] =
          (tmp.at(x, c - 2) + 4.0f * tmp.at(x, c - 1) + 6.0f * tmp.at(x, c) +
           4.0f * tmp.at(x, c + 1) + tmp.at(x, c + 2)) *
          (1.0f / 16.0f);
    }
  }
  return dst;
}

}  // namespace

struct CameraSimulator::Parallel {
#ifdef FIRE_LIVWO_SIM_HAVE_TBB
  std::unique_ptr<tbb::task_arena> arena;
  // More threads than cores only add overhead (and a TBB warning): capped at the default.
  explicit Parallel(int threads)
      : arena(threads > 0 ? std::make_unique<tbb::task_arena>(
                                std::min(threads, tbb::this_task_arena::max_concurrency()))
                          : std::make_unique<tbb::task_arena>()) {}
  template <typename F>
  void run(std::size_t n, const F& f) {
    arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
      });
    });
  }
#else
  explicit Parallel(int /*threads*/) {}
  template <typename F>
  void run(std::size_t n, const F& f) {
    for (std::size_t i = 0; i < n; ++i) f(i);
  }
#endif
};

/// Everything one frame needs, shared by the passes (each pass writes disjoint parts).
struct CameraSimulator::Frame {
  Eigen::Matrix3d R_G_C;
  Eigen::Vector3d origin, tangent, axis;  // camera centre, path tangent, lamp axis (in G)
  std::array<Eigen::Vector3d, 2> lamps;   // lamp positions in G
  double s0 = 0.0;
  double beam_k = 0.0;       // pattern 1/(1 + k·(1 − cos θ))²: half power at the half-angle
  double lamp_weight = 0.5;  // each lamp's share of lamp_power
  double dn_per_unit = 0.0;  // 255 × exposure gain
  bool smoky = false;        // any smoke within the camera's reach
  std::uint64_t index = 0;   // frame number (noise streams)
  std::vector<float> nodes;  // cumulative veil at the knots, per grid node (gain 1)
  std::vector<float> direct, scattered, veil, tau, depth, transmittance;  // per pixel
  std::array<Plane, kLevels> pyramid;
  std::vector<double> tile_t, tile_dn;
  std::vector<std::size_t> tile_rays;
  const CameraTruth* want = nullptr;
  std::vector<float>* linear_out = nullptr;

  /// Irradiance of lamp l at point p (beam pattern × fall-off, lamp_power included), with the
  /// unit propagation direction u from the lamp.
  double lamp(const CameraModel& m, int l, const Eigen::Vector3d& p, Eigen::Vector3d& u) const {
    const Eigen::Vector3d v = p - lamps[static_cast<std::size_t>(l)];
    const double d = v.norm();
    if (d < 1e-9) return 0.0;
    u = v / d;
    const double c = u.dot(axis);
    if (c <= 0.0) return 0.0;
    // Beam pattern 1/(1 + k(1 − cos θ))², half power at the half-angle (no exp: it runs twice
    // per pixel); fall-off to half at light_range_m (near-field regularised inverse square).
    const double q = 1.0 + beam_k * (1.0 - c);
    return lamp_weight / (q * q * (1.0 + (d / m.light_range_m) * (d / m.light_range_m)));
  }
};

CameraSimulator::CameraSimulator(const Scenario& scenario, const World& world,
                                 const SmokeField& smoke, const CentreLine& line)
    : model_(scenario.camera),
      K_(scenario.calibration.camera),
      T_I_C_(scenario.calibration.T_I_C),
      read_noise_(scenario.calibration.noise.camera_intensity),
      noiseless_(scenario.noiseless),
      seed_(scenario.seed),
      world_(world),
      smoke_(smoke),
      line_(line),
      parallel_(std::make_unique<Parallel>(0)),
      exposure_s_(scenario.camera.exposure_s) {
  if (model_.auto_exposure) {
    exposure_s_ = std::clamp(exposure_s_, model_.exposure_min_s, model_.exposure_max_s);
  }
  auto unproject = [this](double u, double v) {
    const Eigen::Vector2d xy = K_.unproject_normalised(Eigen::Vector2d(u, v));
    return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  };
  rays_C_.resize(static_cast<std::size_t>(K_.width) * static_cast<std::size_t>(K_.height));
  for (int v = 0; v < K_.height; ++v) {
    for (int u = 0; u < K_.width; ++u)
      rays_C_[static_cast<std::size_t>(v * K_.width + u)] = unproject(u, v);
  }
  nodes_u_ = (K_.width - 1 + kNode - 1) / kNode + 1;
  nodes_v_ = (K_.height - 1 + kNode - 1) / kNode + 1;
  for (int j = 0; j < nodes_v_; ++j) {
    for (int i = 0; i < nodes_u_; ++i) node_C_.push_back(unproject(i * kNode, j * kNode));
  }
  tiles_u_ = (K_.width + kTile - 1) / kTile;
  tiles_v_ = (K_.height + kTile - 1) / kTile;
}

CameraSimulator::~CameraSimulator() = default;

void CameraSimulator::set_threads(int threads) {
  parallel_ = std::make_unique<Parallel>(std::max(0, threads));
}

// Single-scattering backscatter of the lamps, integrated along each grid node's ray:
//   veil(d) = A·∫₀^d 2β(r)·b(r)·e^{−2τ(r)} dr,  b = Σ_lamps E(r)·p(θ)/p(π),
// E the lamp irradiance at the scattering point (beam pattern, fall-off), p the Henyey–Greenstein
// phase function at the scattering angle, A the zone's `airlight` (the veil of infinitely dense
// smoke lit on axis by a lamp at the camera) and e^{−2τ} the way out and back (the lamps sit next
// to the camera). With b constant over a segment [r_k, r_k+1], ∫2β·e^{−2τ} = e^{−2τ_k} −
// e^{−2τ_k+1} exactly, whatever β(s) does inside the segment.
void CameraSimulator::veil_tables(Frame& f) const {
  const std::size_t n = node_C_.size();
  f.nodes.assign(n * kKnots.size(), 0.0f);
  if (!f.smoky) return;
  const double g = model_.smoke_phase_g;
  const double p_back = std::pow(1.0 + g, 3.0);  // (1+g)³ = (1+g²+2g)^{3/2}: p(π) up to (1−g²)
  // Single-scattering veil of a semi-infinite smoke lit on axis, relative to a white Lambertian
  // surface under the same light: π·p(π)/2 with the HG p(π) = (1−g²)/(4π(1+g)³).
  const double single = (1.0 - g) / (8.0 * (1.0 + g) * (1.0 + g));
  parallel_->run(static_cast<std::size_t>(nodes_v_), [&](std::size_t row) {
    for (int i = 0; i < nodes_u_; ++i) {
      const std::size_t node =
          row * static_cast<std::size_t>(nodes_u_) + static_cast<std::size_t>(i);
      const Eigen::Vector3d dir = f.R_G_C * node_C_[node];
      const double ds = dir.dot(f.tangent);
      float* C = &f.nodes[node * kKnots.size()];
      double e_prev = 1.0, tau_prev = 0.0, acc = 0.0;
      for (int k = 0; k < kSegments; ++k) {
        const double r0 = kKnots[static_cast<std::size_t>(k)];
        const double r1 = kKnots[static_cast<std::size_t>(k) + 1];
        const double tau1 = smoke_.optical_depth(f.s0, ds, r1);
        const double e1 = std::exp(-2.0 * tau1);
        const double rm = 0.5 * (r0 + r1);
        const Eigen::Vector3d p = f.origin + rm * dir;
        double b = 0.0;
        for (int l = 0; l < 2; ++l) {
          Eigen::Vector3d u;
          const double E = f.lamp(model_, l, p, u);
          if (E <= 0.0) continue;
          const double c = -u.dot(dir);  // cos of the scattering angle: u → −dir
          const double q = 1.0 + g * g - 2.0 * g * c;
          b += E * p_back / (q * std::sqrt(q));
        }
        // Multiple scattering builds up with the optical depth travelled: from the single-
        // scattering share κ (thin haze) to the full airlight (dense smoke).
        const double A = smoke_.airlight(f.s0 + ds * rm);
        if (A > 0.0) {
          const double kappa = std::min(1.0, single / A);
          const double m =
              kappa +
              (1.0 - kappa) * (1.0 - std::exp(-0.5 * (tau_prev + tau1) / kMultipleScatterDepth));
          const double norm = kappa + (1.0 - kappa) / (1.0 + 2.0 * kMultipleScatterDepth);
          acc += A / norm * m * b * (e_prev - e1);
        }
        C[k + 1] = static_cast<float>(acc);
        e_prev = e1, tau_prev = tau1;
      }
    }
  });
}

void CameraSimulator::shade_tile(Frame& f, std::size_t tile) const {
  const int W = K_.width, H = K_.height;
  const int u0 = static_cast<int>(tile % static_cast<std::size_t>(tiles_u_)) * kTile;
  const int v0 = static_cast<int>(tile / static_cast<std::size_t>(tiles_u_)) * kTile;
  std::array<std::size_t, kTile * kTile> idx{};
  std::array<Eigen::Vector3d, kTile * kTile> dirs;
  dirs.fill(Eigen::Vector3d::Zero());
  std::array<RayHit, kTile * kTile> hits;
  std::array<std::uint8_t, kTile * kTile> found{};
  std::size_t n = 0;
  for (int pv = v0; pv < std::min(v0 + kTile, H); pv += 4) {  // 4×4 packets: coherent rays
    for (int pu = u0; pu < std::min(u0 + kTile, W); pu += 4) {
      for (int v = pv; v < std::min(pv + 4, H); ++v) {
        for (int u = pu; u < std::min(pu + 4, W); ++u) {
          idx[n] = static_cast<std::size_t>(v * W + u);
          dirs[n] = f.R_G_C * rays_C_[idx[n]];
          ++n;
        }
      }
    }
  }
  world_.intersect_many(f.origin, dirs.data(), n, kMaxDepth, hits.data(), found.data());
  const double F = model_.forward_scatter_fraction;
  double t_sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = idx[k];
    const Eigen::Vector3d& dir = dirs[k];
    const RayHit& hit = hits[k];
    double J_lamp = 0.0, J_amb = 0.0, depth = kMaxDepth;
    if (found[k]) {
      depth = hit.range;
      const double rho = world_.visible_albedo(hit);
      Eigen::Vector3d facet;
      const double shiny = model_.glint_strength > 0.0 ? world_.glint_facet(hit, &facet) : 0.0;
      double E_surf = 0.0, glint = 0.0;
      for (int l = 0; l < 2; ++l) {
        Eigen::Vector3d u;
        const double E = f.lamp(model_, l, hit.point, u);
        if (E <= 0.0) continue;
        E_surf += E * std::max(0.0, -hit.normal.dot(u));
        if (shiny > 0.0) {  // Blinn–Phong lobe of the facet between lamp and camera
          const double c = facet.dot((-u - dir).normalized());
          if (c > 0.0) glint += E * shiny * std::exp(kGlintExponent * std::log(c));
        }
      }
      J_lamp = rho * E_surf + model_.glint_strength * glint;
      J_amb = rho * model_.ambient;
    }
    // t = exp(−∫β ds) along the ray: the t of eq. (13), kept as the ground truth.
    const double tau = f.smoky ? smoke_.optical_depth(f.s0, dir.dot(f.tangent), depth) : 0.0;
    const double t = tau > 0.0 ? std::exp(-tau) : 1.0;
    // Lamp light crosses the smoke twice (t²), ambient light once (t). Of the light scattered
    // out, the share F stays in the small-angle forward lobe: it arrives blurred, not lost.
    double direct = J_lamp * t * t + J_amb * t, scattered = 0.0;
    if (tau > 0.0 && F > 0.0) {
      const double tf = std::exp(-(1.0 - F) * tau);
      scattered = J_lamp * (tf * tf - t * t) + J_amb * (tf - t);
    }
    f.direct[i] = static_cast<float>(direct);
    f.scattered[i] = static_cast<float>(scattered);
    f.tau[i] = static_cast<float>(tau);
    f.depth[i] = static_cast<float>(depth);
    f.transmittance[i] = static_cast<float>(t);
    t_sum += t;
    // Veil: bilinear over the grid nodes around the pixel, each read at the pixel's own depth.
    double veil = 0.0;
    if (f.smoky) {
      const int u = static_cast<int>(i % static_cast<std::size_t>(W));
      const int v = static_cast<int>(i / static_cast<std::size_t>(W));
      const int iu = std::min(u / kNode, nodes_u_ - 2), iv = std::min(v / kNode, nodes_v_ - 2);
      const double wu = (u - iu * kNode) / static_cast<double>(kNode);
      const double wv = (v - iv * kNode) / static_cast<double>(kNode);
      const auto seg = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(
          std::upper_bound(kKnots.begin(), kKnots.end(), depth) - kKnots.begin() - 1, 0,
          kSegments - 1));
      const double a = (depth - kKnots[seg]) / (kKnots[seg + 1] - kKnots[seg]);
      auto at = [&](int ni, int nj) {
        const float* C =
            &f.nodes[(static_cast<std::size_t>(nj) * static_cast<std::size_t>(nodes_u_) +
                      static_cast<std::size_t>(ni)) *
                     kKnots.size()];
        return C[seg] + a * (C[seg + 1] - C[seg]);
      };
      veil = (1.0 - wv) * ((1.0 - wu) * at(iu, iv) + wu * at(iu + 1, iv)) +
             wv * ((1.0 - wu) * at(iu, iv + 1) + wu * at(iu + 1, iv + 1));
    }
    f.veil[i] = static_cast<float>(veil);
  }
  f.tile_t[tile] = t_sum;
  f.tile_rays[tile] = n;
}

// Forward-scatter blur: the scattered part of the scene light, spread by a PSF whose angular
// width grows as √τ (multiple small-angle scattering), approximated by a blur pyramid read at
// each pixel's own σ = fx·forward_blur·√τ.
void CameraSimulator::forward_blur(Frame& f) const {
  f.pyramid[0] = Plane{K_.width, K_.height, f.scattered};
  for (int k = 1; k < kLevels; ++k) {
    f.pyramid[static_cast<std::size_t>(k)] = pyr_down(f.pyramid[static_cast<std::size_t>(k) - 1]);
  }
}

void CameraSimulator::expose_tile(Frame& f, std::size_t tile, Image& img) const {
  const int W = K_.width, H = K_.height;
  const int u0 = static_cast<int>(tile % static_cast<std::size_t>(tiles_u_)) * kTile;
  const int v0 = static_cast<int>(tile / static_cast<std::size_t>(tiles_u_)) * kTile;
  // One noise stream per (seed, frame, tile): the same pixels get the same noise whatever the
  // thread count or the order in which tiles run.
  Random rng(seed_ + 0xD1B54A32D192ED03ULL * (f.index + 1), 6 + tile);
  const bool blur = f.smoky && model_.forward_scatter_fraction > 0.0;
  double dn_sum = 0.0;
  for (int v = v0; v < std::min(v0 + kTile, H); ++v) {
    for (int u = u0; u < std::min(u0 + kTile, W); ++u) {
      const auto i = static_cast<std::size_t>(v * W + u);
      double scattered = f.scattered[i];
      if (blur && scattered > 0.0) {
        const double sigma = std::min(K_.fx * model_.forward_blur_rad * std::sqrt(f.tau[i]),
                                      kLevelSigma[kLevels - 1]);
        int k = 0;
        while (k + 2 < kLevels && sigma > kLevelSigma[static_cast<std::size_t>(k) + 1]) ++k;
        const double w = std::clamp((sigma - kLevelSigma[static_cast<std::size_t>(k)]) /
                                        (kLevelSigma[static_cast<std::size_t>(k) + 1] -
                                         kLevelSigma[static_cast<std::size_t>(k)]),
                                    0.0, 1.0);
        const auto read = [&](int level) {
          return level == 0 ? f.scattered[i]
                            : f.pyramid[static_cast<std::size_t>(level)].sample(u, v, 1 << level);
        };
        scattered = (1.0 - w) * read(k) + w * read(k + 1);
      }
      const double linear = f.dn_per_unit * (f.direct[i] + scattered + f.veil[i]);
      if (f.linear_out) (*f.linear_out)[i] = static_cast<float>(linear);
      double dn = linear;
      if (!noiseless_) {
        dn += std::sqrt(read_noise_ * read_noise_ + 0.25 * std::max(0.0, dn)) * pixel_gauss(rng);
      }
      const auto q = static_cast<std::uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
      img.data[i] = q;
      dn_sum += q;
    }
  }
  f.tile_dn[tile] = dn_sum;
}

Image CameraSimulator::render(const TrajectoryState& x, CameraTruth* truth) {
  const std::size_t N = rays_C_.size();
  const std::size_t tiles = static_cast<std::size_t>(tiles_u_) * static_cast<std::size_t>(tiles_v_);
  Frame f;
  f.R_G_C = x.R_G_I * T_I_C_.linear();
  f.origin = x.p_G_I + x.R_G_I * T_I_C_.translation();
  f.s0 = line_.project(f.origin, s_hint_);
  s_hint_ = f.s0;
  f.tangent = line_.at(f.s0).tangent();
  f.axis = f.R_G_C.col(2);
  const Eigen::Vector3d half_spacing = 0.5 * model_.lamp_spacing_m * f.R_G_C.col(0);
  f.lamps = {f.origin - half_spacing, f.origin + half_spacing};
  f.beam_k = (std::sqrt(2.0) - 1.0) / (1.0 - std::cos(model_.lamp_half_angle_rad));
  f.lamp_weight = 0.5 * model_.lamp_power;
  const double exposure = exposure_s_;
  f.dn_per_unit = 255.0 * model_.gain * exposure / kReferenceExposure;
  // Smoke anywhere the rays can reach (±kMaxDepth along the path)?
  f.smoky = !smoke_.empty() && smoke_.optical_depth(f.s0 - kMaxDepth, 1.0, 2.0 * kMaxDepth) > 1e-9;
  f.index = static_cast<std::uint64_t>(std::max(0L, std::lround(x.t * model_.rate_hz)));
  f.direct.resize(N);
  f.scattered.resize(N);
  f.veil.resize(N);
  f.tau.resize(N);
  f.depth.resize(N);
  f.transmittance.resize(N);
  f.tile_t.assign(tiles, 0.0);
  f.tile_dn.assign(tiles, 0.0);
  f.tile_rays.assign(tiles, 0);
  if (truth) {
    truth->linear.assign(N, 0.0f);
    f.linear_out = &truth->linear;
  }

  Image img;
  img.t = x.t;
  img.exposure_s = exposure;
  img.width = K_.width;
  img.height = K_.height;
  img.format = PixelFormat::kMono8;
  img.data.resize(N);

  veil_tables(f);
  parallel_->run(tiles, [&](std::size_t tile) { shade_tile(f, tile); });
  if (f.smoky && model_.forward_scatter_fraction > 0.0) forward_blur(f);
  parallel_->run(tiles, [&](std::size_t tile) { expose_tile(f, tile, img); });

  double t_sum = 0.0, dn_sum = 0.0;
  for (std::size_t k = 0; k < tiles; ++k) {  // in tile order: the same sum for any thread count
    t_sum += f.tile_t[k];
    dn_sum += f.tile_dn[k];
    rays_ += f.tile_rays[k];
  }
  last_mean_t_ = t_sum / static_cast<double>(N);
  if (model_.auto_exposure) {
    // A real AE loop: the next exposure from this frame's mean grey level, a damped step in log
    // exposure towards the target, within the bounds.
    const double mean_dn = std::max(0.5, dn_sum / static_cast<double>(N));
    exposure_s_ = std::clamp(exposure * std::pow(model_.ae_target_dn / mean_dn, model_.ae_rate),
                             model_.exposure_min_s, model_.exposure_max_s);
  }
  if (truth) {
    truth->depth = std::move(f.depth);
    truth->transmittance = std::move(f.transmittance);
    truth->veil.resize(N);
    for (std::size_t i = 0; i < N; ++i)
      truth->veil[i] = static_cast<float>(f.dn_per_unit * f.veil[i]);
    truth->mean_transmittance = last_mean_t_;
  }
  return img;
}

}  // namespace fire_livwo
