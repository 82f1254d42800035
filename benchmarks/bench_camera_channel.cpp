// The camera channel's visual update per frame (fusion/camera_channel.hpp): on a 640×512 image of
// a textured corridor, the visual map points selected on a 28 px grid (≈ 50 seeded by one image,
// ≈ 200 by sixteen, ≈ 240 by 32 with a denser scan), 3 pyramid levels —
// prepare (pyramid, O_V, scan into the body), begin_update (selection, warps, reference patches,
// coarse-to-fine pre-alignment), the filter's iterated update on level 0 and finish; and, apart,
// insert() (observations, new points from the scan's plane candidates).
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/fusion/camera_channel.hpp>
#include <fire_livwo/fusion/liv_odometry.hpp>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace fl = fire_livwo;
using fl::Vec2d;
using fl::Vec3d;

namespace {

double texture(double a, double b) {
  constexpr double k = 6.283185307179586;
  return 128.0 + 38.0 * std::sin(k * a / 0.26 + 0.3) * std::cos(k * b / 0.22) +
         28.0 * std::sin(k * (a + 2.0 * b) / 0.58) + 22.0 * std::cos(k * (3.0 * a - b) / 0.46);
}

// Corridor x ∈ [−1, 9], |y| ≤ 2, z ∈ [0, 2.6]: grey level of the first surface a ray meets.
bool trace(const Vec3d& o, const Vec3d& d, double* g) {
  double best = 1e9;
  const auto hit = [&](int axis, double value, int a, int b) {
    if (std::abs(d(axis)) < 1e-12) return;
    const double t = (value - o(axis)) / d(axis);
    if (!(t > 0.0) || t >= best) return;
    const Vec3d X = o + t * d;
    best = t;
    *g = texture(X(a), X(b));
  };
  hit(2, 0.0, 0, 1), hit(2, 2.6, 0, 1), hit(1, 2.0, 0, 2), hit(1, -2.0, 0, 2), hit(0, 9.0, 1, 2);
  return best < 1e9;
}

std::vector<Vec3d> corridor_points(double step) {
  std::vector<Vec3d> out;
  for (double a = -1.0; a <= 9.0; a += step) {
    for (double b = -2.0; b <= 2.0; b += step)
      out.emplace_back(a, b, 0.0), out.emplace_back(a, b, 2.6);
    for (double z = 0.0; z <= 2.6; z += step)
      out.emplace_back(a, 2.0, z), out.emplace_back(a, -2.0, z);
  }
  for (double b = -2.0; b <= 2.0; b += step) {
    for (double z = 0.0; z <= 2.6; z += step) out.emplace_back(9.0, b, z);
  }
  return out;
}

struct Scene {
  fl::PinholeCamera camera;
  fl::CameraRig rig;
  fl::CameraChannelConfig config;
  fl::VoxelMap map;
  std::vector<Vec3d> points;

  Scene() : camera(intrinsics()) {
    rig.intrinsics = camera.intrinsics();
    rig.T_I_C.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    rig.T_I_C.p = Vec3d(0.1, 0.0, 0.05);
    config.map.grid_cell_px = 28;  // 23 × 19 cells: ≈ 400 points in view
    config.map.min_corner_score = 1.0;
    points = corridor_points(0.05);
    std::vector<fl::MapPoint> mp;
    for (const Vec3d& p : points) {
      fl::MapPoint m;
      m.p_G = p;
      m.cov_G = Eigen::Matrix3d::Identity() * 1e-4;
      mp.push_back(m);
    }
    map.insert(mp);
  }
  static fl::CameraIntrinsics intrinsics() {
    fl::CameraIntrinsics K;
    K.width = 640, K.height = 512, K.fx = 400.0, K.fy = 400.0, K.cx = 320.5, K.cy = 255.5;
    K.k1 = -0.03;
    return K;
  }
  // The scan keeps every `stride`-th corridor point (0.05 m grid) within 10 m in front.
  fl::Frame frame(const fl::Pose& T, double t, double gain, std::size_t stride = 4) const {
    fl::Frame f;
    f.scan.t = t, f.t_end = t;
    const fl::Pose inv = T.inverse();
    for (std::size_t i = 0; i < points.size(); i += stride) {
      const Vec3d p = inv * points[i];
      if (p.x() < 0.3 || p.norm() > 10.0) continue;
      fl::LidarPoint lp;
      lp.p_L = p.cast<float>();
      f.scan.points.push_back(lp);
    }
    fl::Image img;
    img.t = t, img.exposure_s = 0.01 / gain, img.width = 640, img.height = 512;
    img.data.assign(640 * 512, 0);
    Eigen::Isometry3d T_G_C = Eigen::Isometry3d::Identity();
    T_G_C.linear() = T.R * rig.T_I_C.R;
    T_G_C.translation() = T.R * rig.T_I_C.p + T.p;
    for (int r = 0; r < 512; ++r) {
      for (int c = 0; c < 640; ++c) {
        double g = 0.0;
        if (trace(T_G_C.translation(), T_G_C.linear() * camera.ray(Vec2d(c, r)), &g)) {
          img.data[static_cast<std::size_t>(r * 640 + c)] =
              static_cast<std::uint8_t>(std::clamp(std::lround(gain * g), 0L, 255L));
        }
      }
    }
    f.images.push_back(std::move(img));
    return f;
  }
};

fl::LivState state_at(const fl::Pose& T) {
  fl::LivState x;
  x.get<fl::nav::R_G_I>() = T.R;
  x.get<fl::nav::p_G_I>() = T.p;
  x.get<fl::nav::inv_exposure>()(0) = 1.0;
  return x;
}
fl::PoseTrack track_at(const fl::LivState& x, double t) {
  fl::PoseTrack tr;
  fl::TrackKnot k;
  k.t = t, k.R_G_I = x.get<fl::nav::R_G_I>(), k.p_G_I = x.get<fl::nav::p_G_I>();
  tr.push_back(k);
  return tr;
}

// One frame of the channel against `scene.map`: prepare, selection, the filter's iterated update
// from `x` (prior P), finish; with `insert`, the frame's observations and new points after it.
int channel_frame(fl::CameraChannel<fl::LivState>& channel, fl::VoxelMap& map, const fl::Frame& f,
                  const fl::LivState& x,
                  const Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof>& P,
                  bool insert) {
  const fl::PoseTrack tr = track_at(x, f.t_end);
  fl::ChannelContext<fl::LivState> ctx;
  ctx.frame = &f, ctx.track = &tr, ctx.x = &x, ctx.map = &map;
  ctx.P = &P;
  fl::ChannelReport rep;
  channel.prepare(ctx, rep);
  fl::IteratedEskf<fl::LivState> filter(x, P);
  channel.begin_update(filter.state(), filter.covariance());
  filter.update(fl::IeskfOptions{4, 1e-3}, channel);
  channel.finish(filter.state(), rep);
  if (insert) channel.insert(map, filter.state(), Eigen::Matrix<double, 6, 6>::Zero());
  return rep.matched;
}

// The visual map seeded by `seeds` images (the first at T1, the others spread over 0.8 m of the
// corridor and ±0.06 rad of yaw around the update's pose T2, each adding points to the grid cells
// the earlier ones left empty), then the frame at T2 from a prior 1–1.5 cm and 0 rad off.
struct Bench {
  Scene scene;
  fl::CameraChannel<fl::LivState> channel{scene.config, scene.rig};
  fl::Frame f2;
  fl::LivState x_hat;
  Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof> P;
  Bench(int seeds, std::size_t stride) {
    channel.set_weight(1.0);
    fl::ComponentSigmas<fl::LivState> s(0.1);
    s.set<fl::nav::R_G_I>(0.01), s.set<fl::nav::p_G_I>(0.03), s.set<fl::nav::inv_exposure>(0.3);
    P = s.covariance();
    for (int i = 0; i < seeds; ++i) {
      const double u = seeds > 1 ? static_cast<double>(i) / (seeds - 1) : 0.0;
      const fl::Pose T =
          i == 0
              ? fl::Pose{Eigen::Matrix3d::Identity(), Vec3d(0.0, 0.1, 1.2)}
              : fl::Pose{
                    Eigen::AngleAxisd(0.03 + 0.12 * (u - 0.5), Vec3d::UnitZ()).toRotationMatrix(),
                    Vec3d(-0.15 + 0.8 * u, 0.05 + 0.3 * (u - 0.5), 1.2 + 0.1 * (u - 0.5))};
      const fl::Frame f = scene.frame(T, 1.0 + 0.1 * i, 1.0, stride);
      channel_frame(channel, scene.map, f, state_at(T), P, true);
    }
    const fl::Pose T2{Eigen::AngleAxisd(0.03, Vec3d::UnitZ()).toRotationMatrix(),
                      Vec3d(0.25, 0.05, 1.22)};
    f2 = scene.frame(T2, 10.0, 0.9, stride);
    x_hat = state_at(T2);
    x_hat.get<fl::nav::p_G_I>() += Vec3d(0.01, -0.01, 0.005);
  }
  // One frame's visual update; returns the level-0 patches used.
  int update() { return channel_frame(channel, scene.map, f2, x_hat, P, false); }
};

// One scene per (seeds, stride), built on first use.
Bench& bench(int seeds, int stride) {
  static std::map<std::pair<int, int>, std::unique_ptr<Bench>> benches;
  std::unique_ptr<Bench>& b = benches[{seeds, stride}];
  if (!b) b = std::make_unique<Bench>(seeds, static_cast<std::size_t>(stride));
  return *b;
}

// Arguments: seeding images, scan stride. (1, 4): one image's ≈ 50 points, the figure recorded
// since 2026-12-16; (16, 4): ≈ 200; (32, 2): ≈ 240, as many as this corridor's grid takes (the
// issue's figure is ≈ 400; the mine's frames use ≈ 70).
void scene_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"seeds", "stride"})->Args({1, 4})->Args({16, 4})->Args({32, 2});
  b->Unit(benchmark::kMillisecond);
}

void BM_CameraVisualUpdate(benchmark::State& state) {
  Bench& b = bench(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  int patches = 0;
  for (auto _ : state) benchmark::DoNotOptimize(patches = b.update());
  state.counters["patches"] = patches;
  state.counters["selected"] =
      static_cast<double>(b.channel.stats().patches_used) /
      static_cast<double>(std::max<std::size_t>(1, b.channel.stats().updates));
}
BENCHMARK(BM_CameraVisualUpdate)->Apply(scene_args);

void BM_CameraInsert(benchmark::State& state) {
  Bench& b = bench(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  b.update();
  for (auto _ : state) {
    state.PauseTiming();
    fl::VoxelMap map = b.scene.map;  // insert adds points: start from the same map every time
    state.ResumeTiming();
    benchmark::DoNotOptimize(b.channel.insert(map, b.x_hat, Eigen::Matrix<double, 6, 6>::Zero()));
  }
}
BENCHMARK(BM_CameraInsert)->Apply(scene_args);

}  // namespace
BENCHMARK_MAIN();
