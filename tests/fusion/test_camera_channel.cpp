// The camera channel (fusion/camera_channel.hpp) and the visual map (vision/visual_map.hpp) on a
// synthetic textured corridor ray-cast analytically: map points from a first image, then the pose
// and τ recovered from a perturbed prior with a second image; bad images give no update and say
// why; the reference-patch machinery and the grid selection.
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/fusion/camera_channel.hpp>
#include <fire_livwo/fusion/liv_odometry.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "vision/textured_plane.hpp"

namespace fl = fire_livwo;
using fl::Vec2d;
using fl::Vec3d;

namespace {

// A corridor along +x: floor, ceiling, two walls and an end wall, each with the analytic texture.
struct Corridor {
  std::vector<fl::test::TexturedPlane> planes;
  Corridor() {
    fl::test::TexturedPlane p;
    p.origin = Vec3d(0.0, 0.0, 0.0), p.e1 = Vec3d::UnitX(), p.e2 = Vec3d::UnitY();
    planes.push_back(p);  // floor
    p.origin = Vec3d(0.0, 0.0, 2.6);
    planes.push_back(p);  // ceiling
    p.origin = Vec3d(0.0, 2.0, 0.0), p.e1 = Vec3d::UnitX(), p.e2 = Vec3d::UnitZ();
    planes.push_back(p);  // left wall
    p.origin = Vec3d(0.0, -2.0, 0.0), p.e1 = Vec3d::UnitZ(), p.e2 = Vec3d::UnitX();
    planes.push_back(p);  // right wall
    p.origin = Vec3d(7.0, 0.0, 0.0), p.e1 = Vec3d::UnitY(), p.e2 = Vec3d::UnitZ();
    planes.push_back(p);  // end wall
  }
  // Nearest hit of a ray, grey level there; false when nothing is hit.
  bool trace(const Vec3d& o, const Vec3d& d, double* grey, Vec3d* X_out = nullptr) const {
    double best = 1e9;
    for (const auto& pl : planes) {
      Vec3d X;
      if (pl.intersect(o, d, &X) && (X - o).norm() < best) {
        best = (X - o).norm();
        *grey = pl.intensity(X);
        if (X_out != nullptr) *X_out = X;
      }
    }
    return best < 1e9;
  }
  // Points on the planes inside the corridor box, `step` apart.
  std::vector<Vec3d> points(double step) const {
    std::vector<Vec3d> out;
    for (double a = -1.0; a <= 7.0 + 1e-9; a += step) {
      for (double b = -2.0; b <= 2.0 + 1e-9; b += step) {
        out.emplace_back(a, b, 0.0);
        out.emplace_back(a, b, 2.6);
      }
      for (double z = 0.0; z <= 2.6 + 1e-9; z += step) {
        out.emplace_back(a, 2.0, z);
        out.emplace_back(a, -2.0, z);
      }
    }
    for (double b = -2.0; b <= 2.0 + 1e-9; b += step) {
      for (double z = 0.0; z <= 2.6 + 1e-9; z += step) out.emplace_back(7.0, b, z);
    }
    return out;
  }
};

// Camera → IMU: the camera looks along the body's x axis (z_C = x_I, x_C = −y_I, y_C = −z_I),
// 10 cm ahead of the IMU.
fl::Pose camera_extrinsic() {
  fl::Pose T;
  T.R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.p = Vec3d(0.1, 0.0, 0.05);
  return T;
}

Eigen::Isometry3d iso(const fl::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.R;
  T.translation() = p.p;
  return T;
}

fl::Image render(const Corridor& c, const fl::PinholeCamera& cam, const Eigen::Isometry3d& T_G_C,
                 double gain, double t, double exposure_s) {
  fl::Image img;
  img.t = t;
  img.exposure_s = exposure_s;
  img.width = cam.width();
  img.height = cam.height();
  img.format = fl::PixelFormat::kMono8;
  img.data.assign(static_cast<std::size_t>(img.width * img.height), 0);
  for (int r = 0; r < img.height; ++r) {
    for (int col = 0; col < img.width; ++col) {
      double g = 0.0;
      const Vec3d d = T_G_C.linear() * cam.ray(Vec2d(col, r));
      if (c.trace(T_G_C.translation(), d, &g)) {
        img.data[static_cast<std::size_t>(r * img.width + col)] =
            static_cast<std::uint8_t>(std::clamp(std::lround(gain * g), 0L, 255L));
      }
    }
  }
  return img;
}

fl::LivState state_at(const fl::Pose& T_G_I, double tau = 1.0) {
  fl::LivState x;
  x.get<fl::nav::R_G_I>() = T_G_I.R;
  x.get<fl::nav::p_G_I>() = T_G_I.p;
  x.get<fl::nav::g_G>() = Vec3d(0, 0, -9.81);
  x.get<fl::nav::inv_exposure>()(0) = tau;
  return x;
}

fl::Pose yawed(double yaw, const Vec3d& p) {
  return fl::Pose{Eigen::AngleAxisd(yaw, Vec3d::UnitZ()).toRotationMatrix(), p};
}

// The scene, the map built from its points, and one channel that has seen a first image.
struct Fixture {
  Corridor corridor;
  fl::PinholeCamera camera{fl::test::test_intrinsics()};
  fl::CameraRig rig;
  fl::CameraChannelConfig config;
  fl::VoxelMap map;
  std::vector<Vec3d> points_G;
  fl::Pose T1 = yawed(0.0, Vec3d(0.0, 0.2, 1.2));

  Fixture() {
    rig.intrinsics = camera.intrinsics();
    rig.T_I_C = camera_extrinsic();
    config.map.grid_cell_px = 24;
    config.inform_tilt = true;  // the camera alone: no gravity here to observe the tilt
    config.map_error = false;   // the map is built at the true pose: exact (the one test below on)
    points_G = corridor.points(0.08);
    std::vector<fl::MapPoint> mp;
    for (const Vec3d& p : points_G) {
      fl::MapPoint m;
      m.p_G = p;
      m.cov_G = Eigen::Matrix3d::Identity() * 1e-4;
      mp.push_back(m);
    }
    map.insert(mp);
  }

  // A frame at stamp t with the scan seen from the true pose and `images`.
  fl::Frame frame(const fl::Pose& T_true, double t, std::vector<fl::Image> images) const {
    fl::Frame f;
    f.scan.t = t;
    f.t_end = t;
    const fl::Pose inv = T_true.inverse();
    for (std::size_t i = 0; i < points_G.size(); i += 3) {
      const Vec3d p_L = inv * points_G[i];
      if (p_L.x() < 0.3 || p_L.norm() > 9.0) continue;
      fl::LidarPoint lp;
      lp.p_L = p_L.cast<float>();
      f.scan.points.push_back(lp);
    }
    f.images = std::move(images);
    return f;
  }
  static fl::PoseTrack track_at(const fl::LivState& x, double t) {
    fl::PoseTrack tr;
    fl::TrackKnot k;
    k.t = t;
    k.R_G_I = x.get<fl::nav::R_G_I>();
    k.p_G_I = x.get<fl::nav::p_G_I>();
    tr.push_back(k);
    return tr;
  }
  fl::Image image_at(const fl::Pose& T_G_I, double gain, double t, double exposure_s) const {
    return render(corridor, camera, iso(T_G_I) * iso(rig.T_I_C), gain, t, exposure_s);
  }

  // prepare() + insert() of a first image at T1: the visual map's first points.
  // `P_view`: the seeding pose's covariance (the views' error of camera.map_error_inherited).
  void seed(fl::CameraChannel<fl::LivState>& ch, double exposure_s = 0.01,
            const Eigen::Matrix<double, 6, 6>& P_view = Eigen::Matrix<double, 6, 6>::Identity() *
                                                        1e-6) {
    const fl::LivState x1 = state_at(T1);
    const fl::Frame f1 = frame(T1, 1.0, {image_at(T1, 1.0, 1.0, exposure_s)});
    const fl::PoseTrack tr = track_at(x1, 1.0);
    fl::ChannelContext<fl::LivState> ctx;
    ctx.frame = &f1, ctx.track = &tr, ctx.x = &x1, ctx.map = &map;
    fl::ChannelReport rep;
    ASSERT_TRUE(ch.prepare(ctx, rep)) << rep.reason;
    ch.insert(map, x1, P_view);
  }
};

struct Outcome {
  fl::LivState x;
  fl::UpdateResult<fl::LivState::kDof> update;
  fl::ChannelReport report;
  Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof> P;
};

// One update of the channel alone on frame `f` from the prior (x̂, P) (the odometry's second
// stage: prepare, begin_update, the iterated update, finish).
Outcome update_once(Fixture& fx, fl::CameraChannel<fl::LivState>& ch, const fl::Frame& f,
                    const fl::LivState& x_hat,
                    const Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof>& P) {
  Outcome o;
  const fl::PoseTrack tr = Fixture::track_at(x_hat, f.t_end);
  fl::ChannelContext<fl::LivState> ctx;
  ctx.frame = &f, ctx.track = &tr, ctx.x = &x_hat, ctx.map = &fx.map, ctx.P = &P;
  ch.prepare(ctx, o.report);
  fl::IteratedEskf<fl::LivState> filter(x_hat, P);
  ch.begin_update(filter.state(), filter.covariance());
  o.update = filter.update(fl::IeskfOptions{5, 1e-5}, ch);
  ch.finish(filter.state(), o.report);
  o.x = filter.state();
  o.P = filter.covariance();
  return o;
}

Eigen::Matrix<double, fl::LivState::kDof, fl::LivState::kDof> prior_covariance(double tau_sigma) {
  fl::ComponentSigmas<fl::LivState> s(0.1);
  s.set<fl::nav::R_G_I>(0.01);
  s.set<fl::nav::p_G_I>(0.03);
  s.set<fl::nav::inv_exposure>(tau_sigma);
  return s.covariance();
}

fl::LivState perturbed(const fl::Pose& T, double tau) {
  fl::LivState x = state_at(T, tau);
  x.get<fl::nav::R_G_I>() = T.R * fl::so3::Exp(Vec3d(0.004, -0.003, 0.006));
  x.get<fl::nav::p_G_I>() = T.p + Vec3d(0.02, -0.015, 0.01);
  return x;
}

}  // namespace

TEST(VisualMap, FirstImageSeedsPointsOnPlanesOnePerCell) {
  Fixture fx;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch);
  const fl::VisualMapStats& s = ch.map_stats();
  // 14×10 cells of 24 px; the margin of the coarsest patch (3.5·4 px), the corner score and the
  // cells where no scan point lands on a plane leave about half of them a point (69 measured).
  EXPECT_GE(s.points_created, 60u);
  EXPECT_LE(s.points_created, 140u);
  EXPECT_EQ(s.points_created, s.lidar_points_created);
  // Every point lies on a corridor plane, with that plane's normal, in the voxel of its position.
  std::size_t found = 0;
  for (const fl::ExportedPlane& e : fx.map.export_planes()) {
    const fl::VisualPointSlot* slot = fx.map.visual_slot(e.voxel);
    ASSERT_NE(slot, nullptr);
    for (const fl::VisualPoint& p : slot->points) {
      EXPECT_EQ(fl::voxel_key_of(p.p_G, fx.map.config().voxel_size_m), e.voxel);
      const double on_plane =
          std::min({std::abs(p.p_G.z()), std::abs(p.p_G.z() - 2.6),
                    std::abs(std::abs(p.p_G.y()) - 2.0), std::abs(p.p_G.x() - 7.0)});
      EXPECT_LT(on_plane, 1e-6);
      EXPECT_NEAR(p.n_G.norm(), 1.0, 1e-9);
      ASSERT_EQ(p.observations.size(), 1u);
      EXPECT_EQ(p.ref().levels, 3);
      ++found;
    }
  }
  // Points in voxels whose plane lives in a sub-node are counted once per exported plane at most.
  EXPECT_GT(found, 0u);
}

TEST(VisualMap, ObservationPatchMatchesTheRenderedPatchAndRejectsOutsideSamples) {
  Fixture fx;
  fl::ImagePyramid pyr;
  const fl::Image img = fx.image_at(fx.T1, 1.0, 0.0, 0.01);
  ASSERT_TRUE(fl::rebuild_image_pyramid(img, {3, 320, 240}, pyr));
  const Vec2d uv(150.3, 101.7);
  const fl::VisualObservation o =
      fl::make_observation(pyr, 3, uv, Eigen::Isometry3d::Identity(), 1.0, 1);
  for (int l = 0; l < 3; ++l) {
    fl::PatchVector from_window;
    ASSERT_EQ(fl::observation_patch(o, uv, Eigen::Matrix2d::Identity(), l, &from_window),
              fl::PatchRejection::kNone);
    const double s = std::ldexp(1.0, -l);
    for (int k = 0; k < fl::kPatchArea; ++k) {
      const Vec2d q = uv * s + fl::patch_offset(k);
      EXPECT_NEAR(from_window(k), fl::sample_bilinear(pyr.level(l), q.x(), q.y(), nullptr), 1e-4);
    }
  }
  // A warp that stretches the patch 3× along u (area 3, level kept) leaves the 20 px window.
  Eigen::Matrix2d A;
  A << 3.0, 0.0, 0.0, 1.0;
  fl::PatchVector p;
  EXPECT_EQ(fl::observation_patch(o, uv, A, 2, &p), fl::PatchRejection::kOutsideImage);
  // Near the image corner the window holds NaN outside the image: rejected, never read.
  const fl::VisualObservation corner =
      fl::make_observation(pyr, 3, Vec2d(4.0, 4.0), Eigen::Isometry3d::Identity(), 1.0, 1);
  EXPECT_EQ(fl::observation_patch(corner, Vec2d(4.0, 4.0), Eigen::Matrix2d::Identity(), 1, &p),
            fl::PatchRejection::kOutsideImage);
  EXPECT_EQ(fl::observation_patch(o, uv, Eigen::Matrix2d::Identity(), 3, &p),
            fl::PatchRejection::kBadLevel);
}

TEST(VisualMap, ReferenceIsTheObservationAgreeingWithTheOthers) {
  fl::VisualPoint p;
  p.n_G = Vec3d::UnitZ();
  p.p_G = Vec3d(0, 0, 0);
  // Three observations of a textured window, one of them a different texture.
  const auto window = [](double phase) {
    fl::VisualObservation o;
    o.levels = 1;
    o.uv = Vec2d(10.0, 10.0);
    o.origin[0] = Eigen::Vector2i(0, 0);
    o.pixels.resize(fl::kVisualWindowSize * fl::kVisualWindowSize);
    for (int r = 0; r < fl::kVisualWindowSize; ++r) {
      for (int c = 0; c < fl::kVisualWindowSize; ++c) {
        o.pixels[static_cast<std::size_t>(r * fl::kVisualWindowSize + c)] =
            static_cast<float>(100.0 + 40.0 * std::sin(0.7 * c + phase) * std::cos(0.5 * r));
      }
    }
    o.p_G_C = Vec3d(0, 0, 3);  // frontal
    return o;
  };
  p.observations = {window(2.5), window(0.0), window(0.05)};
  fl::select_reference(p);
  EXPECT_NE(p.reference, 0);
  // The same patches, the first seen frontally and the others at 80° from the normal.
  p.observations = {window(0.0), window(0.0), window(0.0)};
  p.observations[1].p_G_C = Vec3d(3, 0, 0.5);
  p.observations[2].p_G_C = Vec3d(0, 3, 0.5);
  fl::select_reference(p);
  EXPECT_EQ(p.reference, 0);
}

TEST(CameraChannel, RecoversPerturbedPoseAndExposureFromTheSecondImage) {
  Fixture fx;
  fx.config.use_recorded_exposure = false;  // τ from the patches alone
  // ... which a per-patch gain nuisance would mostly absorb (a common gain of all patches is
  // τ): this test measures eq. (11)'s τ, so without it (measured with σ_γ 0.2: τ 1.225).
  fx.config.patch_gain_sigma = 0.0;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch, 0.0);
  // Moved 35 cm and turned 4°; the image 20 % darker (τ = 1.25), the prior 2.7 cm and 0.46° off.
  const fl::Pose T2 = yawed(0.07, Vec3d(0.35, 0.05, 1.25));
  const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 0.8, 2.0, 0.0)});
  const Outcome o = update_once(fx, ch, f2, perturbed(T2, 1.0), prior_covariance(0.3));
  ASSERT_TRUE(o.update.updated) << o.report.reason;
  EXPECT_TRUE(ch.contributed());
  EXPECT_GE(o.report.matched, 40) << o.report.reason;  // 50 of 50 in view measured
  const Vec3d dp = o.x.get<fl::nav::p_G_I>() - T2.p;
  const fl::Mat3d dR = T2.R.transpose() * o.x.get<fl::nav::R_G_I>();
  const Vec3d dth = fl::so3::Log(dR);
  std::printf("pose error %.3f mm, %.4f mrad, tau %.4f, patches %d of %d selected\n",
              1e3 * dp.norm(), 1e3 * dth.norm(), o.x.get<fl::nav::inv_exposure>()(0),
              o.report.matched, o.report.offered);
  // Measured 1.8 mm, 0.28 mrad from a prior 27 mm and 8 mrad off (quantisation, the affine warp
  // over 35 cm of motion, pyrDown's blur).
  EXPECT_LT(dp.norm(), 3e-3) << dp.transpose();
  EXPECT_LT(dth.norm(), 5e-4) << dth.transpose();
  EXPECT_NEAR(o.x.get<fl::nav::inv_exposure>()(0), 1.25, 0.01);
  // Consistent: the error within 3σ of the posterior on every axis, and the σ shrank.
  constexpr int p0 = fl::LivState::offset<fl::nav::p_G_I>();
  constexpr int r0 = fl::LivState::offset<fl::nav::R_G_I>();
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(dp(a)), 3.0 * std::sqrt(o.P(p0 + a, p0 + a))) << "axis " << a;
    EXPECT_LT(std::abs(dth(a)), 3.0 * std::sqrt(o.P(r0 + a, r0 + a))) << "axis " << a;
    EXPECT_LT(std::sqrt(o.P(p0 + a, p0 + a)), 0.01);
  }
  EXPECT_TRUE(std::isfinite(o.report.observability));
  EXPECT_GT(o.report.observability, 0.0);
  EXPECT_LE(o.report.observability, 1.0);
  EXPECT_TRUE(o.report.reason.empty()) << o.report.reason;
}

TEST(CameraChannel, WithTheMapErrorItInformsNoMoreThanTheMapAllows) {
  // camera.map_error: the rows inform as a pose measurement with covariance H⁻¹ + P_m, P_m the
  // prior's pose block. The added pose information is then bounded by P_m⁻¹ (here the prior's),
  // so the posterior cannot be more certain than half the prior, and the move toward the
  // image's pose is partial; the exact channel moves nearly all the way.
  Fixture fx;
  fx.config.use_recorded_exposure = false;
  fx.config.map_error_inherited = false;  // P_m = the prior's pose block (the next test: views')
  const fl::Pose T2 = yawed(0.07, Vec3d(0.35, 0.05, 1.25));
  const auto P = prior_covariance(0.3);
  Outcome out[2];
  for (int with : {0, 1}) {
    fx.config.map_error = with == 1;
    fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
    ch.set_weight(1.0);
    fx.seed(ch, 0.0);
    const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 0.8, 2.0, 0.0)});
    out[with] = update_once(fx, ch, f2, perturbed(T2, 1.0), P);
    ASSERT_TRUE(out[with].update.updated) << out[with].report.reason;
  }
  constexpr int r0 = fl::LivState::offset<fl::nav::R_G_I>();
  const Eigen::Matrix<double, 6, 6> P_m = P.block<6, 6>(r0, r0);
  const Eigen::Matrix<double, 6, 6> H = out[1].update.information.block<6, 6>(r0, r0);
  // P_m^{1/2} H P_m^{1/2} ≤ I (P_m is diagonal here).
  const Eigen::Matrix<double, 6, 6> S = P_m.diagonal().cwiseSqrt().asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(S * H * S);
  EXPECT_LE(es.eigenvalues().maxCoeff(), 1.0 + 1e-9);
  EXPECT_GT(es.eigenvalues().maxCoeff(), 0.5);  // the image still informs strongly
  const Vec3d p_prior = perturbed(T2, 1.0).get<fl::nav::p_G_I>();
  const double off = (p_prior - T2.p).norm();
  const double exact_left = (out[0].x.get<fl::nav::p_G_I>() - T2.p).norm();
  const double with_left = (out[1].x.get<fl::nav::p_G_I>() - T2.p).norm();
  EXPECT_LT(exact_left, 0.15 * off);
  EXPECT_GT(with_left, 0.25 * off);  // bounded by the map: about half of the offset remains
  EXPECT_LT(with_left, 0.75 * off);
  constexpr int p0 = fl::LivState::offset<fl::nav::p_G_I>();
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(out[1].P(p0 + a, p0 + a), 0.5 * P(p0 + a, p0 + a) - 1e-12) << "axis " << a;
  }
}

TEST(CameraChannel, WithTheInheritedMapErrorThePositionStaysAsUncertainAsTheViews) {
  // camera.map_error_inherited (with update_covariance): the map points' views were taken with
  // a position σ of 1 cm, the prior has 3 cm. The image measures what grew since
  // (P_δ = P − P_view): the posterior moves most of the way to the image's pose, its position σ
  // falls from the prior's towards the views' but never below them; the exact channel
  // (map_error off) falls far below.
  Fixture fx;
  fx.config.use_recorded_exposure = false;
  fx.config.map_error_inherited = true;
  fx.config.update_covariance = true;
  const fl::Pose T2 = yawed(0.07, Vec3d(0.35, 0.05, 1.25));
  const auto P = prior_covariance(0.3);
  Eigen::Matrix<double, 6, 6> P_view = Eigen::Matrix<double, 6, 6>::Zero();
  P_view.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * 1e-8;
  P_view.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * 1e-4;
  Outcome out[2];
  for (int with : {0, 1}) {
    fx.config.map_error = with == 1;
    fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
    ch.set_weight(1.0);
    fx.seed(ch, 0.0, P_view);
    const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 0.8, 2.0, 0.0)});
    out[with] = update_once(fx, ch, f2, perturbed(T2, 1.0), P);
    ASSERT_TRUE(out[with].update.updated) << out[with].report.reason;
  }
  constexpr int p0 = fl::LivState::offset<fl::nav::p_G_I>();
  for (int a = 0; a < 3; ++a) {
    EXPECT_GE(out[1].P(p0 + a, p0 + a), 1e-4 * (1.0 - 1e-6)) << "axis " << a;
    EXPECT_LT(out[1].P(p0 + a, p0 + a), 0.5 * P(p0 + a, p0 + a)) << "axis " << a;
    EXPECT_LT(out[0].P(p0 + a, p0 + a), 0.25e-4) << "axis " << a;  // exact: far below the views'
  }
  const Vec3d p_prior = perturbed(T2, 1.0).get<fl::nav::p_G_I>();
  const double off = (p_prior - T2.p).norm();
  EXPECT_LT((out[1].x.get<fl::nav::p_G_I>() - T2.p).norm(), 0.3 * off);
}

TEST(CameraChannel, WithoutTiltTheRowsInformOnlyYawAndPosition) {
  // camera.inform_tilt false (the odometry's default, where gravity observes the tilt): the
  // update's rotation information lies along the world yaw only, so the prior's roll and pitch
  // error stays, while the yaw is corrected.
  Fixture fx;
  fx.config.use_recorded_exposure = false;
  fx.config.inform_tilt = false;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch, 0.0);
  const fl::Pose T2 = yawed(0.07, Vec3d(0.35, 0.05, 1.25));
  const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 0.8, 2.0, 0.0)});
  const fl::LivState prior = perturbed(T2, 1.0);
  const Outcome o = update_once(fx, ch, f2, prior, prior_covariance(0.3));
  ASSERT_TRUE(o.update.updated) << o.report.reason;
  constexpr int r0 = fl::LivState::offset<fl::nav::R_G_I>();
  const Eigen::Matrix3d H_rr = o.update.information.block<3, 3>(r0, r0);
  const Vec3d u = prior.get<fl::nav::R_G_I>().transpose() * Vec3d::UnitZ();
  const Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity() - u * u.transpose();
  EXPECT_LT((tilt * H_rr * tilt).norm(), 1e-9 * H_rr.norm());
  EXPECT_GT(u.dot(H_rr * u), 1e4);  // the yaw is informed (1/rad²)
  // Roll and pitch as the prior had them (in G), the yaw error smaller than the prior's.
  const Vec3d e_prior = fl::so3::Log(fl::Mat3d(prior.get<fl::nav::R_G_I>() * T2.R.transpose()));
  const Vec3d e_post = fl::so3::Log(fl::Mat3d(o.x.get<fl::nav::R_G_I>() * T2.R.transpose()));
  EXPECT_NEAR(e_post.x(), e_prior.x(), 2e-4);
  EXPECT_NEAR(e_post.y(), e_prior.y(), 2e-4);
  EXPECT_LT(std::abs(e_post.z()), 0.5 * std::abs(e_prior.z()));
}

TEST(CameraChannel, RecordedExposureIsTheExposurePrior) {
  Fixture fx;
  fx.config.patch_gain_sigma = 0.0;  // τ from the record and the patches (see the test above)
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch, 0.010);
  const fl::Pose T2 = yawed(0.03, Vec3d(0.2, 0.1, 1.2));
  // Exposure 8 ms after 10 ms: τ = 1.25 from the record, the image agrees.
  const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 0.8, 2.0, 0.008)});
  const Outcome o = update_once(fx, ch, f2, perturbed(T2, 1.0), prior_covariance(0.3));
  ASSERT_TRUE(o.update.updated) << o.report.reason;
  EXPECT_NEAR(o.x.get<fl::nav::inv_exposure>()(0), 1.25, 0.005);
  EXPECT_LT((o.x.get<fl::nav::p_G_I>() - T2.p).norm(), 4e-3);  // 2.9 mm measured
  // The pre-alignment alone (coarse to fine) already lands near the truth.
  EXPECT_LT((ch.pre_aligned().get<fl::nav::p_G_I>() - T2.p).norm(), 5e-3);
}

TEST(CameraChannel, BadImagesGiveNoUpdateAndSayWhy) {
  Fixture fx;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch);
  const fl::Pose T2 = yawed(0.02, Vec3d(0.2, 0.1, 1.2));
  const fl::LivState x_hat = perturbed(T2, 1.0);
  const auto P = prior_covariance(0.3);
  const fl::Image good = fx.image_at(T2, 1.0, 2.0, 0.01);
  struct Case {
    const char* what;
    fl::Image image;
    const char* reason;
  };
  std::vector<Case> cases;
  fl::Image small = render(
      fx.corridor, fl::PinholeCamera(fl::CameraIntrinsics{160, 120, 150, 150, 80, 60, 0, 0, 0, 0}),
      Eigen::Isometry3d::Identity(), 1.0, 2.0, 0.01);
  cases.push_back({"wrong size", small, "bad image"});
  fl::Image short_buffer = good;
  short_buffer.data.resize(short_buffer.data.size() / 2);
  cases.push_back({"short buffer", short_buffer, "bad image"});
  fl::Image mislabelled = good;
  mislabelled.format = fl::PixelFormat::kRgb8;
  cases.push_back({"wrong encoding", mislabelled, "bad image"});
  fl::Image black = good;
  std::fill(black.data.begin(), black.data.end(), std::uint8_t{1});
  cases.push_back({"black", black, "black frame"});
  fl::Image white = good;
  std::fill(white.data.begin(), white.data.end(), std::uint8_t{255});
  cases.push_back({"saturated", white, "saturated frame"});
  fl::Image flat = good;
  std::fill(flat.data.begin(), flat.data.end(), std::uint8_t{120});
  cases.push_back({"flat", flat, "no valid patches"});
  fl::Image noise = good;
  std::mt19937 rng(7);
  for (auto& b : noise.data) b = static_cast<std::uint8_t>(30 + rng() % 200);
  cases.push_back({"noise", noise, "no valid patches"});
  for (const Case& c : cases) {
    const fl::Frame f = fx.frame(T2, 2.0, {c.image});
    const Outcome o = update_once(fx, ch, f, x_hat, P);
    EXPECT_FALSE(o.update.updated) << c.what;
    EXPECT_FALSE(ch.contributed()) << c.what;
    EXPECT_EQ(o.report.matched, 0) << c.what;
    EXPECT_NE(o.report.reason.find(c.reason), std::string::npos)
        << c.what << ": " << o.report.reason;
    EXPECT_EQ((o.x.get<fl::nav::p_G_I>() - x_hat.get<fl::nav::p_G_I>()).norm(), 0.0) << c.what;
  }
  // No image at all.
  const Outcome none = update_once(fx, ch, fx.frame(T2, 2.0, {}), x_hat, P);
  EXPECT_FALSE(none.update.updated);
  EXPECT_FALSE(none.report.has_data);
  EXPECT_EQ(none.report.reason, "no image in the frame");
  EXPECT_FALSE(std::isfinite(none.report.observability));
  // The channel still works on a good image afterwards.
  const Outcome ok = update_once(fx, ch, fx.frame(T2, 3.0, {good}), x_hat, P);
  EXPECT_TRUE(ok.update.updated) << ok.report.reason;
  EXPECT_GE(ch.stats().bad_images, 5u);
}

TEST(CameraChannel, AFarPriorIsGatedNotFollowed) {
  Fixture fx;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch);
  const fl::Pose T2 = yawed(0.02, Vec3d(0.2, 0.1, 1.2));
  // The prior claims 1 mm / 0.03° while it is 2.7 cm / 0.46° off: the visual correction is
  // ≫ the prior's σ, so the gate refuses it rather than trusting either side.
  fl::ComponentSigmas<fl::LivState> s(0.1);
  s.set<fl::nav::R_G_I>(5e-4);
  s.set<fl::nav::p_G_I>(1e-3);
  s.set<fl::nav::inv_exposure>(0.3);
  const fl::Frame f2 = fx.frame(T2, 2.0, {fx.image_at(T2, 1.0, 2.0, 0.01)});
  const fl::LivState x_hat = perturbed(T2, 1.0);
  const Outcome o = update_once(fx, ch, f2, x_hat, s.covariance());
  EXPECT_FALSE(o.update.updated);
  EXPECT_NE(o.report.reason.find("gate"), std::string::npos) << o.report.reason;
  EXPECT_EQ(ch.stats().gated, 1u);
}

TEST(CameraChannel, WeightZeroSwitchesTheUpdateOff) {
  Fixture fx;
  fl::CameraChannel<fl::LivState> ch(fx.config, fx.rig);
  ch.set_weight(1.0);
  fx.seed(ch);
  ch.set_weight(0.0);
  const fl::Pose T2 = yawed(0.02, Vec3d(0.2, 0.1, 1.2));
  const Outcome o = update_once(fx, ch, fx.frame(T2, 2.0, {fx.image_at(T2, 1.0, 2.0, 0.01)}),
                                perturbed(T2, 1.0), prior_covariance(0.3));
  EXPECT_FALSE(o.update.updated);
  EXPECT_TRUE(o.report.has_data);  // O_V is still read
  EXPECT_TRUE(std::isfinite(o.report.observability));
  EXPECT_EQ(o.report.reason, "camera weight 0");
}

TEST(CameraChannel, ConfigurationErrorsNameTheKey) {
  fl::CameraChannelConfig c;
  c.levels = 5;
  EXPECT_THROW(
      {
        try {
          c.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("levels"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  c = fl::CameraChannelConfig{};
  c.map.grid_cell_px = 2;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = fl::CameraChannelConfig{};
  c.sigma_grey = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}
