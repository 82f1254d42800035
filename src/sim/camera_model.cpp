// Camera model (see camera_model.hpp).
#include <fire_livwo/sim/camera_model.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {
namespace {
constexpr double kMaxDepth = 80.0;           // rays beyond this see nothing lit [m]
constexpr double kReferenceExposure = 0.01;  // exposure at which `gain` is specified [s]
}  // namespace

CameraSimulator::CameraSimulator(const Scenario& scenario, const World& world,
                                 const SmokeField& smoke, const CentreLine& line)
    : model_(scenario.camera),
      K_(scenario.calibration.camera),
      T_I_C_(scenario.calibration.T_I_C),
      read_noise_(scenario.calibration.noise.camera_intensity),
      noiseless_(scenario.noiseless),
      world_(world),
      smoke_(smoke),
      line_(line),
      rng_(scenario.seed, 5) {
  rays_C_.resize(static_cast<std::size_t>(K_.width) * static_cast<std::size_t>(K_.height));
  for (int v = 0; v < K_.height; ++v) {
    for (int u = 0; u < K_.width; ++u) {
      const Eigen::Vector2d xy = K_.unproject_normalised(Eigen::Vector2d(u, v));
      rays_C_[static_cast<std::size_t>(v * K_.width + u)] =
          Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
    }
  }
  for (int v0 = 0; v0 < K_.height; v0 += 4) {
    for (int u0 = 0; u0 < K_.width; u0 += 4) {
      for (int v = v0; v < std::min(v0 + 4, K_.height); ++v) {
        for (int u = u0; u < std::min(u0 + 4, K_.width); ++u) {
          order_.push_back(static_cast<std::size_t>(v * K_.width + u));
        }
      }
    }
  }
  dirs_.resize(order_.size());
  hits_.resize(order_.size());
  found_.resize(order_.size());
}

Image CameraSimulator::render(const TrajectoryState& x, CameraTruth* truth) {
  Image img;
  img.t = x.t;
  img.exposure_s = model_.exposure_s;
  img.width = K_.width;
  img.height = K_.height;
  img.format = PixelFormat::kMono8;
  img.data.resize(rays_C_.size());
  if (truth) {
    truth->depth.assign(rays_C_.size(), static_cast<float>(kMaxDepth));
    truth->transmittance.assign(rays_C_.size(), 1.0f);
  }
  const Eigen::Matrix3d R_G_C = x.R_G_I * T_I_C_.linear();
  const Eigen::Vector3d origin = x.p_G_I + x.R_G_I * T_I_C_.translation();
  const double s0 = line_.project(origin, s_hint_);
  s_hint_ = s0;
  const Eigen::Vector3d tangent = line_.at(s0).tangent();
  const double exposure_gain = model_.gain * model_.exposure_s / kReferenceExposure;
  // Airlight: the smoke is lit by the robot's own lamps, so A scales with the exposure too.
  const double A = std::min(1.0, smoke_.airlight(s0) * exposure_gain);
  double t_sum = 0.0;
  for (std::size_t k = 0; k < order_.size(); ++k) dirs_[k] = R_G_C * rays_C_[order_[k]];
  world_.intersect_many(origin, dirs_.data(), dirs_.size(), kMaxDepth, hits_.data(), found_.data());
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::size_t i = order_[k];
    const Eigen::Vector3d& dir = dirs_[k];
    const RayHit& hit = hits_[k];
    double J = 0.0;
    double depth = kMaxDepth;
    if (found_[k]) {
      depth = hit.range;
      const double rho = world_.albedo(hit);
      const double cos_i = std::abs(hit.normal.dot(dir));
      // Lamps co-located with the camera: irradiance falls to half at light_range_m.
      const double lamp =
          1.0 / (1.0 + (depth / model_.light_range_m) * (depth / model_.light_range_m));
      J = exposure_gain * rho * (cos_i * lamp + model_.ambient);
    }
    ++rays_;
    // Eq. (13): I = J·t + A·(1 − t), t = exp(−∫β), = exp(−β·d) in homogeneous smoke.
    const double t = std::exp(-smoke_.optical_depth(s0, dir.dot(tangent), depth));
    const double I = std::clamp(J * t + A * (1.0 - t), 0.0, 1.0);
    double dn = 255.0 * I;
    if (!noiseless_) dn += rng_.normal(std::sqrt(read_noise_ * read_noise_ + 0.25 * dn));
    img.data[i] = static_cast<std::uint8_t>(std::clamp(std::lround(dn), 0L, 255L));
    t_sum += t;
    if (truth) {
      truth->depth[i] = static_cast<float>(depth);
      truth->transmittance[i] = static_cast<float>(t);
    }
  }
  if (truth) truth->mean_transmittance = t_sum / static_cast<double>(rays_C_.size());
  return img;
}

}  // namespace fire_livwo
