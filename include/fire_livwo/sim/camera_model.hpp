#pragma once
/// @file Camera model: pinhole with distortion, rendered by ray casting the textured walls under
/// the robot's own lamps. Smoke goes beyond the atmospheric scattering model of paper eq. (13)
/// (I = J·t + A·(1 − t), one global airlight A), which a dark-channel detector assumes: here the
/// veil is the lamps' light single-scattered back along each ray, the lamp light reaching a
/// surface is attenuated both ways, forward scattering blurs the scene more the deeper the smoke,
/// and an auto-exposure loop keeps the grey level in range. Then shot and read noise and 8-bit
/// quantisation. Rendered in tiles over TBB, deterministic whatever the thread count.

#include <cstdint>
#include <memory>
#include <vector>

#include <fire_livwo/sensors/image.hpp>
#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/smoke_field.hpp>
#include <fire_livwo/sim/trajectory.hpp>
#include <fire_livwo/sim/world.hpp>

namespace fire_livwo {

/// Optional per-pixel ground truth of a rendered frame.
struct CameraTruth {
  std::vector<float> depth;          ///< ray length to the surface [m] (max range: no hit)
  std::vector<float> transmittance;  ///< t = exp(−τ) along the ray (the t of eq. (13))
  std::vector<float> veil;           ///< lamp-lit backscatter before noise [DN]
  std::vector<float> linear;         ///< the image before noise and quantisation [DN]
  double mean_transmittance = 1.0;   ///< mean of t over the image (cf. paper eq. (15))
};

/// Renders camera frames.
class CameraSimulator {
 public:
  /// Uses the scenario's camera model, intrinsics, T_I_C and seed.
  CameraSimulator(const Scenario& scenario, const World& world, const SmokeField& smoke,
                  const CentreLine& line);
  ~CameraSimulator();
  CameraSimulator(const CameraSimulator&) = delete;
  CameraSimulator& operator=(const CameraSimulator&) = delete;

  /// The mono8 frame at the true state x (stamp x.t), at the exposure the auto-exposure loop
  /// chose from the previous frames (recorded in Image::exposure_s); fills `truth` when given.
  Image render(const TrajectoryState& x, CameraTruth* truth = nullptr);
  /// Threads used to render (0: TBB's default, i.e. the cores this process may run on). The
  /// output does not depend on it.
  void set_threads(int threads);
  /// Mean transmittance of the last rendered frame (1 before the first).
  [[nodiscard]] double last_mean_transmittance() const { return last_mean_t_; }
  /// Exposure the next frame will use [s].
  [[nodiscard]] double next_exposure_s() const { return exposure_s_; }
  /// Rays cast so far (for the benchmark).
  [[nodiscard]] std::size_t rays_cast() const { return rays_; }

 private:
  struct Frame;
  struct Parallel;
  void veil_tables(Frame& f) const;
  void shade_tile(Frame& f, std::size_t tile) const;
  void forward_blur(Frame& f) const;
  void expose_tile(Frame& f, std::size_t tile, Image& img) const;

  CameraModel model_;
  CameraIntrinsics K_;
  Eigen::Isometry3d T_I_C_;
  double read_noise_;
  bool noiseless_;
  std::uint64_t seed_;
  const World& world_;
  const SmokeField& smoke_;
  const CentreLine& line_;
  std::vector<Eigen::Vector3d> rays_C_;  // unit ray per pixel (undistorted), camera frame
  std::vector<Eigen::Vector3d> node_C_;  // unit rays of the veil grid nodes (every 8 px)
  int nodes_u_ = 0, nodes_v_ = 0;        // veil grid size
  int tiles_u_ = 0, tiles_v_ = 0;        // 16×16 px render tiles
  std::unique_ptr<Parallel> parallel_;
  double exposure_s_;
  double last_mean_t_ = 1.0;
  std::size_t rays_ = 0;
  double s_hint_ = 0.0;
};

}  // namespace fire_livwo
