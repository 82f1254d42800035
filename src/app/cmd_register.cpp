/// @file `fire_livwo register SOURCE.pcd TARGET.pcd`: aligns a source scan to a target scan with
/// the VoxelMap and the point-to-plane factor (registration/voxel_map_registration.hpp) and
/// prints the 4×4 transform that maps source points into the target frame, with its fitness.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fire_livwo/map/pcd_io.hpp>
#include <fire_livwo/registration/pose_text.hpp>
#include <fire_livwo/registration/voxel_map_registration.hpp>

#include "command_registry.hpp"

namespace fire_livwo::app {
namespace {

struct RegisterOptions {
  std::string source;   // PCD moved onto the target
  std::string target;   // PCD the map is built from
  std::string initial;  // guess of T_target_source as text (pose_text.hpp)
  std::string out;      // optional file receiving the 4×4
  RegistrationConfig config;
};

std::vector<Eigen::Vector3d> load_points(const std::string& path) {
  std::vector<Eigen::Vector3d> out;
  for (const ExportedPoint& p : read_points_pcd(path)) out.push_back(p.p_G);  // names `path`
  if (out.empty()) throw CommandError("point cloud " + path + " holds no point", 2);
  return out;
}

std::string matrix_text(const Eigen::Isometry3d& T) {
  std::string s;
  char line[160];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(line, sizeof(line), "%12.8f %12.8f %12.8f %12.8f\n", T(r, 0), T(r, 1), T(r, 2),
                  T(r, 3));
    s += line;
  }
  return s;
}

void run_register(const RegisterOptions& o) {
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  if (!o.initial.empty()) {
    try {
      initial = parse_pose_text(o.initial);
    } catch (const std::invalid_argument& e) {
      throw CommandError(std::string("--initial: ") + e.what(), 2);
    }
  }
  VoxelMapRegistration reg = [&] {
    try {
      return VoxelMapRegistration(o.config);
    } catch (const std::invalid_argument& e) {
      throw CommandError(e.what(), 2);
    }
  }();
  const std::vector<Eigen::Vector3d> source = load_points(o.source);
  const std::vector<Eigen::Vector3d> target = load_points(o.target);

  const auto t0 = std::chrono::steady_clock::now();
  const InsertResult inserted = reg.set_target(target);
  if (!reg.has_target()) {
    throw CommandError("target " + o.target + " gives no plane (" +
                       std::to_string(inserted.inserted) + " usable points)");
  }
  const RegistrationResult r = reg.align(source, initial);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) {
    throw CommandError("registration of " + o.source + " onto " + o.target +
                       " failed: " + to_string(r.status));
  }
  std::printf("T_target_source (maps %s into the frame of %s):\n%s", o.source.c_str(),
              o.target.c_str(), matrix_text(r.T_target_source).c_str());
  std::printf("status          %s after %d iterations\n", to_string(r.status), r.iterations);
  std::printf(
      "fitness         inlier ratio %.3f (%zu of %zu source points), RMS point-to-plane "
      "%.4f m\n",
      r.inlier_ratio, r.inliers, r.source_points, r.rms_distance_m);
  if (r.dropped_non_finite > 0) {
    std::printf("dropped         %zu source points (NaN/Inf or zero range)\n",
                r.dropped_non_finite);
  }
  std::printf("time            %.1f ms (map %.2f m voxels from %zu target points, align)\n", ms,
              o.config.voxel_size_m, inserted.inserted);
  if (!o.out.empty()) {
    std::ofstream f(o.out);
    f << matrix_text(r.T_target_source);
    if (!f) throw CommandError("cannot write --out " + o.out);
  }
}

void add_register(CLI::App& sub) {
  auto o = std::make_shared<RegisterOptions>();
  sub.add_option("SOURCE", o->source, "PCD file of the scan to move (sensor frame)")->required();
  sub.add_option("TARGET", o->target, "PCD file of the scan to align to (sensor frame)")
      ->required();
  sub.add_option("--initial", o->initial,
                 "guess of T_target_source: \"x y z roll pitch yaw\" (m, deg; R = Rz Ry Rx) or 16 "
                 "numbers (row-major 4x4)");
  sub.add_option("--voxel", o->config.voxel_size_m, "root voxel of the target map [m]")
      ->check(CLI::PositiveNumber);
  sub.add_option("--levels", o->config.pyramid_levels,
                 "coarse-to-fine levels (voxel, 2 voxel, ...)")
      ->check(CLI::Range(1, 6));
  sub.add_option("--source-voxel", o->config.source_voxel_m,
                 "voxel grid applied to the source, 0 = none [m]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--target-voxel", o->config.target_voxel_m,
                 "voxel grid applied to the target before the map, 0 = none [m]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--max-iterations", o->config.max_iterations_per_level,
                 "Gauss-Newton iterations per level")
      ->check(CLI::PositiveNumber);
  sub.add_option("--initial-sigma", o->config.initial_sigma_m,
                 "uncertainty of the guess (translation, 1 sigma) [m]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--initial-sigma-deg", o->config.initial_sigma_deg,
                 "uncertainty of the guess (rotation, 1 sigma) [deg]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--range-sigma", o->config.noise.range_sigma_m, "LiDAR range noise [m]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--bearing-sigma-deg", o->config.noise.bearing_sigma_deg,
                 "LiDAR beam-direction noise [deg]")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--out", o->out, "also write the 4x4 transform to this file");
  sub.callback([o] { run_register(*o); });
}

const CommandRegistrar kRegistrar{"register", "align a source PCD scan to a target PCD scan",
                                  &add_register};

}  // namespace
}  // namespace fire_livwo::app
