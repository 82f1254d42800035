// The camera channel's visual update per frame (fusion/camera_channel.hpp): on a 640×512 image of
// a textured corridor, ≈ 400 visual map points selected on a 28 px grid, 3 pyramid levels —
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
  fl::Frame frame(const fl::Pose& T, double t, double gain) const {
    fl::Frame f;
    f.scan.t = t, f.t_end = t;
    const fl::Pose inv = T.inverse();
    for (std::size_t i = 0; i < points.size(); i += 4) {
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

struct Bench {
  Scene scene;
  fl::CameraChannel<fl::LivState> channel{scene.config, scene.rig};
  fl::Frame f2;
  fl::LivState x_hat;
  Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof> P;
  Bench() {
    channel.set_weight(1.0);
    const fl::Pose T1{Eigen::Matrix3d::Identity(), Vec3d(0.0, 0.1, 1.2)};
    const fl::Frame f1 = scene.frame(T1, 1.0, 1.0);
    const fl::LivState x1 = state_at(T1);
    const fl::PoseTrack tr = track_at(x1, 1.0);
    fl::ChannelContext<fl::LivState> ctx;
    ctx.frame = &f1, ctx.track = &tr, ctx.x = &x1, ctx.map = &scene.map;
    fl::ChannelReport rep;
    channel.prepare(ctx, rep);
    channel.insert(scene.map, x1, Eigen::Matrix<double, 6, 6>::Zero());
    const fl::Pose T2{Eigen::AngleAxisd(0.03, Vec3d::UnitZ()).toRotationMatrix(),
                      Vec3d(0.25, 0.05, 1.22)};
    f2 = scene.frame(T2, 2.0, 0.9);
    x_hat = state_at(T2);
    x_hat.get<fl::nav::p_G_I>() += Vec3d(0.01, -0.01, 0.005);
    fl::ComponentSigmas<fl::LivState> s(0.1);
    s.set<fl::nav::R_G_I>(0.01), s.set<fl::nav::p_G_I>(0.03), s.set<fl::nav::inv_exposure>(0.3);
    P = s.covariance();
  }
  // One frame's visual update; returns the level-0 patches used.
  int update() {
    const fl::PoseTrack tr = track_at(x_hat, 2.0);
    fl::ChannelContext<fl::LivState> ctx;
    ctx.frame = &f2, ctx.track = &tr, ctx.x = &x_hat, ctx.map = &scene.map, ctx.P = &P;
    fl::ChannelReport rep;
    channel.prepare(ctx, rep);
    fl::IteratedEskf<fl::LivState> filter(x_hat, P);
    channel.begin_update(filter.state(), filter.covariance());
    filter.update(fl::IeskfOptions{4, 1e-3}, channel);
    channel.finish(filter.state(), rep);
    return rep.matched;
  }
};

Bench& bench() {
  static Bench b;
  return b;
}

void BM_CameraVisualUpdate(benchmark::State& state) {
  Bench& b = bench();
  int patches = 0;
  for (auto _ : state) benchmark::DoNotOptimize(patches = b.update());
  state.counters["patches"] = patches;
  state.counters["selected"] =
      static_cast<double>(b.channel.stats().patches_used) /
      static_cast<double>(std::max<std::size_t>(1, b.channel.stats().updates));
}
BENCHMARK(BM_CameraVisualUpdate)->Unit(benchmark::kMillisecond);

void BM_CameraInsert(benchmark::State& state) {
  Bench& b = bench();
  b.update();
  for (auto _ : state) {
    state.PauseTiming();
    fl::VoxelMap map = b.scene.map;  // insert adds points: start from the same map every time
    state.ResumeTiming();
    benchmark::DoNotOptimize(b.channel.insert(map, b.x_hat, Eigen::Matrix<double, 6, 6>::Zero()));
  }
}
BENCHMARK(BM_CameraInsert)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
