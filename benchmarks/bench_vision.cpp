// Photometric factor (paper eq. (11)): one 8×8 patch linearised analytically vs through Ceres
// Jets (the same templated residual the tests check, the baseline), and one frame's visual
// linearisation, ≈ 400 map points × 3 pyramid levels (FAST-LIVO2's sizes), accumulated into the
// 7×7 information of (δθ, δp, δτ); plus the per-frame preparation (pyramid of a 640×512 mono8
// image, plane warps and reference patches).
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch_warp.hpp>
#include <fire_livwo/vision/photometric_factor.hpp>

#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace fl = fire_livwo;

namespace {

using ExpoState = fl::ExtendState<fl::NavState, fl::nav::inv_exposure>;
constexpr int kLevels = 3;

fl::CameraIntrinsics intrinsics() {
  fl::CameraIntrinsics K;
  K.width = 640;
  K.height = 512;
  K.fx = 600.0;
  K.fy = 598.0;
  K.cx = 321.5;
  K.cy = 254.2;
  K.k1 = -0.08;
  K.k2 = 0.015;
  K.p1 = 0.001;
  K.p2 = -0.0007;
  return K;
}

// A 640×512 mono8 frame with texture at several scales (smooth, 8-bit).
fl::Image frame() {
  fl::Image img;
  img.width = 640;
  img.height = 512;
  img.format = fl::PixelFormat::kMono8;
  img.data.resize(img.step() * 512);
  for (int r = 0; r < 512; ++r) {
    for (int c = 0; c < 640; ++c) {
      const double v = 128.0 +
                       45.0 * std::sin(c / 7.0 + 0.5 * std::sin(r / 23.0)) * std::cos(r / 9.0) +
                       30.0 * std::sin((c + 2 * r) / 31.0);
      img.data[static_cast<std::size_t>(r) * 640 + static_cast<std::size_t>(c)] =
          static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }
  }
  return img;
}

struct Setup {
  fl::PinholeCamera camera{intrinsics()};
  Eigen::Isometry3d T_I_C = Eigen::Isometry3d::Identity();
  fl::ImagePyramid pyramid;
  ExpoState x;
  std::vector<fl::Vec3d> points;  // 400 map points on a 20×20 image grid, 2–6 m deep

  Setup() {
    T_I_C.linear() = Eigen::AngleAxisd(0.3, fl::Vec3d(0.2, -1.0, 0.1).normalized()).matrix();
    T_I_C.translation() = fl::Vec3d(0.05, -0.02, 0.1);
    pyramid = fl::build_image_pyramid(frame(), {kLevels, 640, 512}).pyramid;
    x.get<fl::nav::R_G_I>() =
        Eigen::AngleAxisd(0.4, fl::Vec3d(0.1, 0.3, 1.0).normalized()).matrix();
    x.get<fl::nav::p_G_I>() = fl::Vec3d(1.0, -2.0, 0.5);
    x.get<fl::nav::inv_exposure>()(0) = 1.05;
    Eigen::Isometry3d T_G_I = Eigen::Isometry3d::Identity();
    T_G_I.linear() = x.get<fl::nav::R_G_I>();
    T_G_I.translation() = x.get<fl::nav::p_G_I>();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> depth(2.0, 6.0), jitter(-5.0, 5.0);
    for (int i = 0; i < 20; ++i) {
      for (int j = 0; j < 20; ++j) {
        const fl::Vec2d uv(40.0 + 28.0 * j + jitter(rng), 40.0 + 22.0 * i + jitter(rng));
        points.push_back(T_G_I * T_I_C * fl::Vec3d(depth(rng) * camera.ray(uv)));
      }
    }
  }

  // The factor of point i on `level`; reference = the current patch dimmed and shifted.
  fl::PhotometricFactor factor(std::size_t i, int level) const {
    fl::PhotometricPatch m;
    m.p_G = points[i];
    m.level = level;
    const fl::PhotometricFactor probe(pyramid.level(level), camera, T_I_C, m);
    fl::PatchVector cur;
    if (probe.current_patch(x, &cur) == fl::PatchRejection::kNone) {
      m.reference = 0.97 * cur.array() + 2.0;
    }
    return fl::PhotometricFactor(pyramid.level(level), camera, T_I_C, m);
  }
};

const Setup& setup() {
  static const Setup s;
  return s;
}

// The Jet linearisation: seed the 7 touched tangent coordinates, evaluate the templated
// residual, read value and derivatives (what testing/jacobian_check.hpp does).
bool linearize_jet(const fl::PhotometricFactor& f, const ExpoState& x,
                   fl::FactorResidual<fl::PhotometricFactor>& r,
                   fl::FactorJacobian<fl::PhotometricFactor>& J) {
  using Jet = ceres::Jet<double, 7>;
  using JetState = ExpoState::Rebind<Jet>;
  Eigen::Matrix<Jet, ExpoState::kDof, 1> d;
  for (int i = 0; i < ExpoState::kDof; ++i) d(i) = Jet(0.0);
  for (int j = 0; j < 3; ++j) {
    d(ExpoState::offset<fl::nav::R_G_I>() + j) = Jet(0.0, j);
    d(ExpoState::offset<fl::nav::p_G_I>() + j) = Jet(0.0, 3 + j);
  }
  d(ExpoState::offset<fl::nav::inv_exposure>()) = Jet(0.0, 6);
  const JetState xj = x.cast<Jet>().plus(d);
  Eigen::Matrix<Jet, fl::kPatchArea, 1> rj;
  if (!f.residual(xj, rj)) return false;
  for (int k = 0; k < fl::kPatchArea; ++k) {
    r(k) = rj(k).a;
    J.row(k) = rj(k).v.transpose();
  }
  return true;
}

void BM_PhotometricLinearizeAnalytic(benchmark::State& state) {
  const fl::PhotometricFactor f = setup().factor(190, static_cast<int>(state.range(0)));
  fl::FactorResidual<fl::PhotometricFactor> r;
  fl::FactorJacobian<fl::PhotometricFactor> J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.linearize(setup().x, r, &J));
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_PhotometricLinearizeAnalytic)->Arg(0)->Arg(2);

void BM_PhotometricLinearizeJet(benchmark::State& state) {
  const fl::PhotometricFactor f = setup().factor(190, static_cast<int>(state.range(0)));
  fl::FactorResidual<fl::PhotometricFactor> r;
  fl::FactorJacobian<fl::PhotometricFactor> J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(linearize_jet(f, setup().x, r, J));
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_PhotometricLinearizeJet)->Arg(0)->Arg(2);

void BM_PhotometricResidualOnly(benchmark::State& state) {
  const fl::PhotometricFactor f = setup().factor(190, 0);
  fl::FactorResidual<fl::PhotometricFactor> r;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.linearize(setup().x, r, nullptr));
    benchmark::DoNotOptimize(r.data());
  }
}
BENCHMARK(BM_PhotometricResidualOnly);

// One iteration on every level for all points: linearise and accumulate JᵀJ, Jᵀr (7×7).
template <bool kJet>
void frame_linearization(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<fl::PhotometricFactor> factors;
  for (int level = 0; level < kLevels; ++level) {
    for (std::size_t i = 0; i < s.points.size(); ++i) factors.push_back(s.factor(i, level));
  }
  int used = 0;
  for (auto _ : state) {
    Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    fl::FactorResidual<fl::PhotometricFactor> r;
    fl::FactorJacobian<fl::PhotometricFactor> J;
    used = 0;
    for (const auto& f : factors) {
      const bool ok = kJet ? linearize_jet(f, s.x, r, J) : f.linearize(s.x, r, &J);
      if (!ok) continue;
      H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose());
      b.noalias() += J.transpose() * r;
      ++used;
    }
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["patches"] = used;
}
void BM_FrameLinearization400x3(benchmark::State& state) { frame_linearization<false>(state); }
BENCHMARK(BM_FrameLinearization400x3)->Unit(benchmark::kMicrosecond);
void BM_FrameLinearization400x3Jet(benchmark::State& state) { frame_linearization<true>(state); }
BENCHMARK(BM_FrameLinearization400x3Jet)->Unit(benchmark::kMicrosecond);

// Per image, once: the grey pyramid of a 640×512 mono8 frame.
void BM_BuildPyramid640x512(benchmark::State& state) {
  const fl::Image img = frame();
  for (auto _ : state) {
    fl::PyramidResult p = fl::build_image_pyramid(img, {kLevels, 640, 512});
    benchmark::DoNotOptimize(p.pyramid.levels.data());
  }
}
BENCHMARK(BM_BuildPyramid640x512)->Unit(benchmark::kMicrosecond);

// The same into the previous frame's pyramid (buffers reused, what a camera channel does).
void BM_RebuildPyramid640x512(benchmark::State& state) {
  const fl::Image img = frame();
  fl::ImagePyramid p;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fl::rebuild_image_pyramid(img, {kLevels, 640, 512}, p));
    benchmark::DoNotOptimize(p.levels.data());
  }
}
BENCHMARK(BM_RebuildPyramid640x512)->Unit(benchmark::kMicrosecond);

// Per image, once: 400 plane warps and 400 × 3 warped reference patches.
void BM_ReferencePatches400x3(benchmark::State& state) {
  const Setup& s = setup();
  Eigen::Isometry3d T_G_C = Eigen::Isometry3d::Identity();
  T_G_C.linear() = s.x.get<fl::nav::R_G_I>();
  T_G_C.translation() = s.x.get<fl::nav::p_G_I>();
  T_G_C = T_G_C * s.T_I_C;
  const Eigen::Isometry3d T_G_Cr =
      T_G_C * Eigen::Translation3d(0.2, 0.05, -0.3) * Eigen::AngleAxisd(0.1, fl::Vec3d::UnitZ());
  const fl::Vec3d n_G = T_G_C.linear() * fl::Vec3d(0.1, -0.2, -1.0).normalized();
  int ok = 0;
  for (auto _ : state) {
    ok = 0;
    for (const fl::Vec3d& p : s.points) {
      const fl::PatchWarp w = fl::plane_affine_warp(s.camera, T_G_Cr, T_G_C, p, n_G);
      if (w.status != fl::PatchRejection::kNone) continue;
      for (int level = 0; level < kLevels; ++level) {
        fl::PatchVector P;
        ok += fl::warp_reference_patch(s.pyramid, w.uv_ref, w.A_ref_cur, level, &P) ==
              fl::PatchRejection::kNone;
        benchmark::DoNotOptimize(P.data());
      }
    }
  }
  state.counters["patches"] = ok;
}
BENCHMARK(BM_ReferencePatches400x3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
