#pragma once
/// @file Camera model: pinhole with distortion, rendered by ray casting the textured walls under
/// the robot's own lights, with the atmospheric scattering model of paper eq. (13):
/// I = J·t + A·(1 − t), t = exp(−β·d); then exposure, read/shot noise and 8-bit quantisation.

#include <vector>

#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/sim/random.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smoke_field.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// Optional per-pixel ground truth of a rendered frame.
struct CameraTruth {
  std::vector<float> depth;          ///< ray length to the surface [m] (max range: no hit)
  std::vector<float> transmittance;  ///< t = exp(−τ) along the ray, eq. (13)
  double mean_transmittance = 1.0;   ///< mean of t over the image (cf. paper eq. (15))
};

/// Renders camera frames.
class CameraSimulator {
 public:
  /// Uses the scenario's camera model, intrinsics, T_I_C and seed.
  CameraSimulator(const Scenario& scenario, const World& world, const SmokeField& smoke,
                  const CentreLine& line);
  /// The mono8 frame at the true state x (stamp x.t); fills `truth` when given.
  Image render(const TrajectoryState& x, CameraTruth* truth = nullptr);
  /// Rays cast so far (for the benchmark).
  [[nodiscard]] std::size_t rays_cast() const { return rays_; }

 private:
  CameraModel model_;
  CameraIntrinsics K_;
  Eigen::Isometry3d T_I_C_;
  double read_noise_;
  bool noiseless_;
  const World& world_;
  const SmokeField& smoke_;
  const CentreLine& line_;
  std::vector<Eigen::Vector3d> rays_C_;  // unit ray per pixel (undistorted), camera frame
  std::vector<std::size_t> order_;       // pixels in 4×4 tiles: one 16-ray packet per tile
  std::vector<Eigen::Vector3d> dirs_;    // per frame, in order_: ray directions in G
  std::vector<RayHit> hits_;             // per frame, in order_
  std::vector<std::uint8_t> found_;      // per frame, in order_
  Random rng_;
  std::size_t rays_ = 0;
  double s_hint_ = 0.0;
};

}  // namespace fire_livwo
