// Photometric factor (paper eq. (11)) and the plane-induced affine warp: Jacobians vs Ceres
// autodiff and manifold central differences (τ in the state and fixed), warp consistency on a
// textured plane rendered from two poses, the residual at the true and at wrong poses and
// exposures, a Gauss–Newton solve coarse to fine that recovers pose and τ, and every rejection.
#include <fire_livwo/testing/gtest_helpers.hpp>
#include <fire_livwo/vision/patch_information.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/patch_warp.hpp>
#include <fire_livwo/vision/photometric_factor.hpp>

#include "vision/textured_plane.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace fl = fire_livwo;
using fl::test::pose;

namespace {

using ExpoState = fl::ExtendState<fl::NavState, fl::nav::inv_exposure>;

const Eigen::Isometry3d& T_I_C() {
  static const Eigen::Isometry3d T = pose(fl::Vec3d(0.1, -0.2, 0.3), fl::Vec3d(0.05, -0.02, 0.1));
  return T;
}

// The plane seen from the reference camera (at the origin, looking along +z) and from a current
// camera rotated 14° about its optical axis, tilted and moved 45 cm.
struct Scene {
  fl::PinholeCamera camera{fl::test::test_intrinsics()};
  fl::test::TexturedPlane plane = fl::test::tilted_plane();
  Eigen::Isometry3d T_G_Cr = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_G_Cc = pose(fl::Vec3d(0.04, -0.07, 0.25), fl::Vec3d(0.25, -0.1, 0.35));
  double gain = 1.25;  // the current image is 25 % brighter: τ = 0.8 against τ_r = 1
  fl::ImagePyramid ref, cur;

  Scene() {
    const fl::PyramidResult r = fl::build_image_pyramid(plane.render(camera, T_G_Cr), {3, 0, 0});
    const fl::PyramidResult c =
        fl::build_image_pyramid(plane.render(camera, T_G_Cc, gain), {3, 0, 0});
    EXPECT_TRUE(r.ok && c.ok);
    ref = r.pyramid;
    cur = c.pyramid;
  }
  // Map points: the plane under a grid of reference pixels.
  [[nodiscard]] std::vector<fl::Vec3d> points() const {
    std::vector<fl::Vec3d> pts;
    for (int v = 40; v <= 200; v += 32) {
      for (int u = 40; u <= 280; u += 30) {
        fl::Vec3d X;
        if (plane.intersect(T_G_Cr.translation(), T_G_Cr.linear() * camera.ray(fl::Vec2d(u, v)),
                            &X)) {
          pts.push_back(X);
        }
      }
    }
    return pts;
  }
  // The IMU state whose camera sits at T_G_C, with inverse exposure tau.
  static ExpoState state_at(const Eigen::Isometry3d& T_G_C, double tau) {
    const Eigen::Isometry3d T_G_I = T_G_C * T_I_C().inverse();
    ExpoState x;
    x.get<fl::nav::R_G_I>() = T_G_I.linear();
    x.get<fl::nav::p_G_I>() = T_G_I.translation();
    x.get<fl::nav::inv_exposure>()(0) = tau;
    return x;
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

// The current camera 0.5° and 2 cm off (a shift of a few pixels).
Eigen::Isometry3d wrong_camera_pose(const Scene& s) {
  return s.T_G_Cc * pose(fl::Vec3d(0.0, 0.0087, 0.0), fl::Vec3d(0.02, 0.0, 0.0));
}

double rms(const fl::PatchVector& a) { return std::sqrt(a.squaredNorm() / fl::kPatchArea); }

// The current patch I_l(u / 2^l + Δu_k) at level-0 pixel uv.
fl::PatchVector sample_patch(const fl::ImagePyramid& p, const fl::Vec2d& uv, int level) {
  fl::PatchVector out;
  const fl::Vec2d c = uv * std::ldexp(1.0, -level);
  for (int k = 0; k < fl::kPatchArea; ++k) {
    const fl::Vec2d s = c + fl::patch_offset(k);
    out(k) = fl::sample_bilinear(p.level(level), s.x(), s.y(), nullptr);
  }
  return out;
}

// Factor for map point p_G on `level`, reference patch warped at the camera pose T_G_Cc_prior.
template <bool kExpo>
bool make_factor(const Scene& s, const fl::Vec3d& p_G, int level,
                 const Eigen::Isometry3d& T_G_Cc_prior, fl::PhotometricPatchFactor<kExpo>* f) {
  const fl::PatchWarp w =
      fl::plane_affine_warp(s.camera, s.T_G_Cr, T_G_Cc_prior, p_G, s.plane.normal());
  if (w.status != fl::PatchRejection::kNone) return false;
  fl::PhotometricPatch m;
  m.p_G = p_G;
  m.level = level;
  m.ref_inv_exposure = 1.0;
  m.inv_exposure = 1.0 / s.gain;
  if (fl::warp_reference_patch(s.ref, w.uv_ref, w.A_ref_cur, level, &m.reference) !=
      fl::PatchRejection::kNone) {
    return false;
  }
  *f = fl::PhotometricPatchFactor<kExpo>(s.cur.level(level), s.camera, T_I_C(), m);
  return true;
}

}  // namespace

TEST(PhotometricFactor, JacobiansMatchAutodiffAndNumeric) {
  // The standard sweep of states (identity, near identity, 8 random, rotations up to π): the
  // map point is placed in front of each state's camera, at a level-l pixel whose samples sit
  // 0.3–0.5 px away from the bilinear cell edges, where the interpolant is smooth (a central
  // difference across an edge would measure the kink, not the Jacobian).
  const Scene& s = scene();
  const auto states = fl::testing::standard_test_states<ExpoState>(42);
  int checked = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    for (int level = 0; level < 3; ++level) {
      for (double frac : {0.0, 0.2, -0.2}) {
        for (double tau_shift : {0.0, 1.0}) {
          ExpoState x = states[i];
          x.get<fl::nav::inv_exposure>()(0) = tau_shift + 0.2 * x.get<fl::nav::inv_exposure>()(0);
          const int wl = s.camera.level_width(level), hl = s.camera.level_height(level);
          const fl::Vec2d c_l(std::floor(0.4 * wl) + frac, std::floor(0.55 * hl) + frac);
          const fl::Vec2d uv0 = c_l * std::ldexp(1.0, level);
          const fl::Vec3d p_C =
              (1.5 + 0.3 * level + 0.1 * static_cast<double>(i)) * s.camera.ray(uv0);
          Eigen::Isometry3d T_G_I = Eigen::Isometry3d::Identity();
          T_G_I.linear() = x.get<fl::nav::R_G_I>();
          T_G_I.translation() = x.get<fl::nav::p_G_I>();
          fl::PhotometricPatch m;
          m.p_G = T_G_I * T_I_C() * p_C;
          m.level = level;
          m.ref_inv_exposure = 1.1;
          m.inv_exposure = 0.9;
          m.sigma = 8.0;
          const fl::PatchVector cur = sample_patch(s.cur, uv0, level);
          for (int k = 0; k < fl::kPatchArea; ++k)
            m.reference(k) = 0.9 * cur(k) + 5.0 * std::sin(k);
          const fl::PhotometricFactor f(s.cur.level(level), s.camera, T_I_C(), m);
          EXPECT_TRUE(fl::testing::factor_jacobians_match(f, x))
              << "state " << i << " level " << level << " frac " << frac;
          const fl::PhotometricFixedExposureFactor g(s.cur.level(level), s.camera, T_I_C(), m);
          fl::NavState xn;
          xn.get<fl::nav::R_G_I>() = x.get<fl::nav::R_G_I>();
          xn.get<fl::nav::p_G_I>() = x.get<fl::nav::p_G_I>();
          EXPECT_TRUE(fl::testing::factor_jacobians_match(g, xn))
              << "state " << i << " level " << level << " frac " << frac;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 10 * 3 * 3 * 2);
}

TEST(PhotometricFactor, TauColumnIsTheCurrentPatchAndPoseColumnsScaleWithTau) {
  const Scene& s = scene();
  const fl::Vec3d p_G = s.points()[20];
  fl::PhotometricFactor f;
  ASSERT_TRUE(make_factor(s, p_G, 0, s.T_G_Cc, &f));
  const ExpoState x1 = Scene::state_at(s.T_G_Cc, 1.0), x2 = Scene::state_at(s.T_G_Cc, 2.0);
  fl::FactorResidual<fl::PhotometricFactor> r1, r2;
  fl::FactorJacobian<fl::PhotometricFactor> J1, J2;
  ASSERT_TRUE(f.linearize(x1, r1, &J1));
  ASSERT_TRUE(f.linearize(x2, r2, &J2));
  fl::PatchVector cur;
  ASSERT_EQ(f.current_patch(x1, &cur), fl::PatchRejection::kNone);
  EXPECT_LT((J1.col(6) - cur / f.patch().sigma).norm(), 1e-9);
  EXPECT_LT((J2.leftCols<6>() - 2.0 * J1.leftCols<6>()).norm(), 1e-9 * J1.norm());
  EXPECT_LT((r2 - r1 - cur / f.patch().sigma).norm(), 1e-9);
}

TEST(PatchWarp, PlaneInducedWarpReproducesTheRenderedPatch) {
  // The reference patch warped by A_i^r matches the patch rendered at the second pose; without
  // the warp (A = I; 14° about the optical axis) or at a wrong pose (2 cm, 0.5°) it does not.
  const Scene& s = scene();
  const Eigen::Isometry3d wrong = wrong_camera_pose(s);
  for (int level = 0; level < 3; ++level) {
    std::vector<double> warped, identity, wrong_pose, contrast;
    for (const fl::Vec3d& p_G : s.points()) {
      const fl::PatchWarp w =
          fl::plane_affine_warp(s.camera, s.T_G_Cr, s.T_G_Cc, p_G, s.plane.normal());
      ASSERT_EQ(w.status, fl::PatchRejection::kNone);
      if (!s.camera.in_image(w.uv_cur, fl::kPatchHalfExtent + 1.0, level)) continue;
      fl::PatchVector P, P_id;
      if (fl::warp_reference_patch(s.ref, w.uv_ref, w.A_ref_cur, level, &P) !=
              fl::PatchRejection::kNone ||
          fl::warp_reference_patch(s.ref, w.uv_ref, Eigen::Matrix2d::Identity(), level, &P_id) !=
              fl::PatchRejection::kNone) {
        continue;
      }
      const fl::Vec2d uv_wrong = s.camera.project(fl::Vec3d(wrong.inverse() * p_G), nullptr);
      if (!s.camera.in_image(uv_wrong, fl::kPatchHalfExtent, level)) continue;
      const fl::PatchVector C = sample_patch(s.cur, w.uv_cur, level) / s.gain;
      warped.push_back(rms(C - P));
      identity.push_back(rms(C - P_id));
      wrong_pose.push_back(rms(sample_patch(s.cur, uv_wrong, level) / s.gain - P));
      contrast.push_back(rms(P.array() - P.mean()));
    }
    ASSERT_GE(warped.size(), 15u) << "level " << level;
    const auto mean = [](const std::vector<double>& v) {
      double m = 0;
      for (double e : v) m += e;
      return m / static_cast<double>(v.size());
    };
    const double e = mean(warped), e_id = mean(identity), e_wrong = mean(wrong_pose);
    const double c = mean(contrast);
    RecordProperty("level" + std::to_string(level) + "_rms_warp", std::to_string(e));
    std::printf(
        "level %d: %zu patches, contrast %.1f, rms warped %.2f, identity %.2f, wrong %.2f\n", level,
        warped.size(), c, e, e_id, e_wrong);
    // Level 0 is the rendering itself: what is left is the affine approximation of the
    // homography and bilinear interpolation. Coarser levels add pyrDown's blur, applied in each
    // image's own pixels: the views differ in scale by ≈ 16 %, so the blurs differ too.
    const double tolerance[3] = {0.03, 0.08, 0.2};
    EXPECT_LT(e, tolerance[level] * c) << "level " << level;
    EXPECT_GT(e_id, 3.0 * e) << "level " << level;
    EXPECT_GT(e_wrong, 5.0 * e) << "level " << level;
  }
}

TEST(PhotometricFactor, SmallAtTheTruthLargeAtAWrongPoseOrExposure) {
  const Scene& s = scene();
  const ExpoState truth = Scene::state_at(s.T_G_Cc, 1.0 / s.gain);
  const ExpoState wrong_tau = Scene::state_at(s.T_G_Cc, 1.0);
  const ExpoState wrong_pose = Scene::state_at(wrong_camera_pose(s), 1.0 / s.gain);
  int n = 0;
  double e_truth = 0, e_tau = 0, e_pose = 0;
  for (const fl::Vec3d& p_G : s.points()) {
    fl::PhotometricFactor f;
    if (!make_factor(s, p_G, 0, s.T_G_Cc, &f)) continue;
    fl::FactorResidual<fl::PhotometricFactor> r0, r1, r2;
    if (!f.linearize(truth, r0) || !f.linearize(wrong_tau, r1) || !f.linearize(wrong_pose, r2)) {
      continue;
    }
    e_truth += r0.squaredNorm() / fl::kPatchArea;
    e_tau += r1.squaredNorm() / fl::kPatchArea;
    e_pose += r2.squaredNorm() / fl::kPatchArea;
    EXPECT_EQ(fl::screen_residual(r0), fl::PatchRejection::kNone);
    ++n;
  }
  ASSERT_GE(n, 20);
  e_truth = std::sqrt(e_truth / n);
  e_tau = std::sqrt(e_tau / n);
  e_pose = std::sqrt(e_pose / n);
  std::printf("whitened rms: truth %.3f, τ = 1 %.3f, wrong pose %.3f (%d patches)\n", e_truth,
              e_tau, e_pose, n);
  EXPECT_LT(e_truth, 0.15);  // σ = 10 grey levels: below 1.5 grey levels
  EXPECT_GT(e_tau, 10.0 * e_truth);
  EXPECT_GT(e_pose, 10.0 * e_truth);
}

TEST(PhotometricFactor, GaussNewtonCoarseToFineRecoversPoseAndExposure) {
  // From a prior 2 cm and 0.6° off with τ = 1 (truth 0.8), 3 levels × 4 iterations of
  // Gauss–Newton on the patches (warps at the prior, as the filter would) land on the truth.
  const Scene& s = scene();
  const ExpoState truth = Scene::state_at(s.T_G_Cc, 1.0 / s.gain);
  const Eigen::Isometry3d prior_C =
      s.T_G_Cc * pose(fl::Vec3d(0.006, -0.008, 0.004), fl::Vec3d(0.012, -0.01, 0.011));
  ExpoState x = Scene::state_at(prior_C, 1.0);
  const std::vector<fl::Vec3d> pts = s.points();
  for (int level = 2; level >= 0; --level) {
    std::vector<fl::PhotometricFactor> factors;
    for (const fl::Vec3d& p_G : pts) {
      fl::PhotometricFactor f;
      if (make_factor(s, p_G, level, prior_C, &f) && f.check(x) == fl::PatchRejection::kNone) {
        factors.push_back(f);
      }
    }
    ASSERT_GE(factors.size(), 15u) << "level " << level;
    for (int it = 0; it < 4; ++it) {
      Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
      Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
      for (const auto& f : factors) {
        fl::FactorResidual<fl::PhotometricFactor> r;
        fl::FactorJacobian<fl::PhotometricFactor> J;
        if (!f.linearize(x, r, &J)) continue;
        H += J.transpose() * J;
        b += J.transpose() * r;
      }
      const Eigen::Matrix<double, 7, 1> d = -H.ldlt().solve(b);
      ExpoState::Tangent t = ExpoState::Tangent::Zero();
      t.segment<3>(ExpoState::offset<fl::nav::R_G_I>()) = d.head<3>();
      t.segment<3>(ExpoState::offset<fl::nav::p_G_I>()) = d.segment<3>(3);
      t(ExpoState::offset<fl::nav::inv_exposure>()) = d(6);
      x = x.plus(t);
    }
  }
  const ExpoState::Tangent e = x.minus(truth);
  const double e_rot = e.segment<3>(ExpoState::offset<fl::nav::R_G_I>()).norm();
  const double e_pos = e.segment<3>(ExpoState::offset<fl::nav::p_G_I>()).norm();
  const double e_tau = std::abs(e(ExpoState::offset<fl::nav::inv_exposure>()));
  std::printf("after GN: rotation %.2e rad, position %.2e m, τ %.2e\n", e_rot, e_pos, e_tau);
  EXPECT_LT(e_rot, 3e-4);
  EXPECT_LT(e_pos, 1e-3);
  EXPECT_LT(e_tau, 2e-3);
}

TEST(PhotometricFactor, UnusablePatchesSayWhy) {
  const Scene& s = scene();
  const ExpoState truth = Scene::state_at(s.T_G_Cc, 1.0 / s.gain);
  fl::PhotometricFactor f;
  const fl::Vec3d p_G = s.points()[20];
  ASSERT_TRUE(make_factor(s, p_G, 0, s.T_G_Cc, &f));
  EXPECT_EQ(f.check(truth), fl::PatchRejection::kNone);
  fl::FactorResidual<fl::PhotometricFactor> r;

  // Behind the camera: turn the camera around.
  const ExpoState back =
      Scene::state_at(s.T_G_Cc * pose(fl::Vec3d(0.0, M_PI, 0.0), fl::Vec3d::Zero()), 1.0);
  EXPECT_FALSE(f.linearize(back, r));
  EXPECT_EQ(f.rejection(back), fl::PatchRejection::kBehindCamera);
  // Leaving the image: the camera turned 30° sideways.
  const ExpoState side =
      Scene::state_at(s.T_G_Cc * pose(fl::Vec3d(0.0, 0.6, 0.0), fl::Vec3d::Zero()), 1.0);
  EXPECT_FALSE(f.linearize(side, r));
  EXPECT_EQ(f.check(side), fl::PatchRejection::kOutsideImage);
  EXPECT_STREQ(fl::to_string(f.check(side)), "patch leaves the image");

  // Clipped or flat current images.
  const fl::PatchWarp w =
      fl::plane_affine_warp(s.camera, s.T_G_Cr, s.T_G_Cc, p_G, s.plane.normal());
  const auto with_image = [&](float value) {
    fl::GreyImage* img = new fl::GreyImage(s.camera.width(), s.camera.height(), value);
    fl::PhotometricPatch m = f.patch();
    return std::make_pair(std::unique_ptr<fl::GreyImage>(img),
                          fl::PhotometricFactor(img->view(), s.camera, T_I_C(), m));
  };
  EXPECT_EQ(with_image(255.0f).second.check(truth), fl::PatchRejection::kSaturated);
  EXPECT_EQ(with_image(1.0f).second.check(truth), fl::PatchRejection::kUnderexposed);
  EXPECT_EQ(with_image(120.0f).second.check(truth), fl::PatchRejection::kLowTexture);
  // A saturated reference patch is rejected too.
  fl::PhotometricPatch sat = f.patch();
  sat.reference.setConstant(255.0);
  EXPECT_EQ(fl::PhotometricFactor(s.cur.level(0), s.camera, T_I_C(), sat).check(truth),
            fl::PatchRejection::kSaturated);

  // Occlusion: a scan point 1 m nearer on the same ray covers the map point.
  const fl::Vec3d p_C = f.point_in_camera(truth);
  const fl::GreyImage clear = fl::render_sparse_depth({p_C, fl::Vec3d(p_C * 1.05)}, s.camera);
  const fl::GreyImage blocked =
      fl::render_sparse_depth({p_C, fl::Vec3d(p_C * (1.0 - 1.0 / p_C.norm()))}, s.camera);
  EXPECT_EQ(fl::screen_occlusion(clear.view(), w.uv_cur, p_C.z()), fl::PatchRejection::kNone);
  EXPECT_EQ(fl::screen_occlusion(blocked.view(), w.uv_cur, p_C.z()), fl::PatchRejection::kOccluded);

  // A residual far above the noise is an outlier.
  fl::PatchVector big = fl::PatchVector::Constant(4.0);
  EXPECT_EQ(fl::screen_residual(big), fl::PatchRejection::kPhotometricOutlier);
  EXPECT_EQ(fl::screen_residual(fl::PatchVector::Constant(1.0)), fl::PatchRejection::kNone);

  // Edge-on plane, a level the pyramid lacks, a warp reading outside the reference.
  const fl::Vec3d along = s.T_G_Cc.linear() * fl::Vec3d::UnitX();
  const fl::Vec3d edge_on_normal = (s.T_G_Cc.translation() - p_G).cross(along).normalized();
  EXPECT_EQ(fl::plane_affine_warp(s.camera, s.T_G_Cr, s.T_G_Cc, p_G, edge_on_normal).status,
            fl::PatchRejection::kDegenerateWarp);
  fl::PatchVector P;
  EXPECT_EQ(fl::warp_reference_patch(s.ref, w.uv_ref, w.A_ref_cur, 3, &P),
            fl::PatchRejection::kBadLevel);
  EXPECT_EQ(fl::warp_reference_patch(s.ref, fl::Vec2d(2.0, 100.0), w.A_ref_cur, 0, &P),
            fl::PatchRejection::kOutsideImage);
}

TEST(PhotometricFactor, RejectsBadConstruction) {
  const Scene& s = scene();
  fl::PhotometricPatch m;
  m.p_G = fl::Vec3d(0.0, 0.0, 2.0);
  m.sigma = 0.0;
  EXPECT_THROW(fl::PhotometricFactor(s.cur.level(0), s.camera, T_I_C(), m), std::invalid_argument);
  m.sigma = 10.0;
  m.level = 1;  // level-0 view given for level 1
  EXPECT_THROW(fl::PhotometricFactor(s.cur.level(0), s.camera, T_I_C(), m), std::invalid_argument);
  m.level = 0;
  m.reference(3) = std::nan("");
  EXPECT_THROW(fl::PhotometricFactor(s.cur.level(0), s.camera, T_I_C(), m), std::invalid_argument);
  m.reference(3) = 0.0;
  EXPECT_NO_THROW(fl::PhotometricFactor(s.cur.level(0), s.camera, T_I_C(), m));
}

// The nuisance Jacobian of linearize(): its position columns factor the pose columns of J
// (J_pose = N₀₁·M for one 2×6 M, the projection's Jacobian shared by the 64 rows), the gain
// column is τ times J's τ column (τ I / σ) and the offset column is τ / σ.
TEST(PatchInformation, NuisanceJacobianOfTheFactor) {
  const Scene& s = scene();
  const std::vector<fl::Vec3d> points = s.points();
  int checked = 0;
  for (int level = 0; level < 3; ++level) {
    for (std::size_t i = 0; i < points.size() && checked < 12 * (level + 1); i += 7) {
      fl::PhotometricFactor f;
      if (!make_factor(s, points[i], level, s.T_G_Cc, &f)) continue;
      const double tau = 1.3;
      const ExpoState x = Scene::state_at(s.T_G_Cc, tau);
      fl::FactorResidual<fl::PhotometricFactor> r;
      fl::FactorJacobian<fl::PhotometricFactor> J;
      fl::PatchNuisanceJacobian N;
      if (!f.linearize(x, r, &J, &N)) continue;
      const Eigen::Matrix<double, fl::kPatchArea, 2> G = N.leftCols<2>();
      const Eigen::Matrix<double, 2, 6> M =
          (G.transpose() * G).ldlt().solve(G.transpose() * J.leftCols<6>());
      EXPECT_LT((G * M - J.leftCols<6>()).norm(), 1e-9 * (1.0 + J.leftCols<6>().norm()))
          << "level " << level;
      EXPECT_LT((N.col(2) - tau * J.col(6)).norm(), 1e-9 * N.col(2).norm());
      EXPECT_LT((N.col(3).array() - tau / f.patch().sigma).abs().maxCoeff(), 1e-12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 12);
}

// linearize_gram + the Gram form of add_patch_information equal linearize + the 64-row form, for
// both factors, every subset of the nuisances, with and without a carried shift.
template <class Factor, class State>
void expect_gram_matches_rows(const Factor& f, const State& x, int seed) {
  constexpr int K = Factor::kDof;
  fl::FactorResidual<Factor> r;
  fl::FactorJacobian<Factor> J;
  fl::PatchNuisanceJacobian N;
  ASSERT_TRUE(f.linearize(x, r, &J, &N));
  fl::PatchGram<K> pg;
  ASSERT_TRUE(f.linearize_gram(x, pg));
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::normal_distribution<double> n(0.0, 1.0);
  for (int subset = 0; subset < 16; ++subset) {
    const fl::PatchNuisanceSigmas sigma{subset & 1 ? 0.5 : 0.0, subset & 1 ? 0.5 : 0.0,
                                        subset & 2 ? 0.2 : 0.0, subset & 4 ? 5.0 : 0.0};
    Eigen::Matrix<double, K, 1> shift;
    for (int i = 0; i < K; ++i) shift(i) = 1e-3 * n(rng);
    const bool shifted = (subset & 8) != 0;
    const Eigen::Matrix<double, fl::kPatchArea, 1> rs = shifted ? (r + J * shift).eval() : r;
    Eigen::Matrix<double, K, K> H_rows = Eigen::Matrix<double, K, K>::Zero(), H_gram = H_rows;
    Eigen::Matrix<double, K, 1> g_rows = Eigen::Matrix<double, K, 1>::Zero(), g_gram = g_rows;
    double c_rows = 0.0, c_gram = 0.0;
    const double ns = 1.0 + 0.5 * (subset % 3);
    fl::add_patch_information(J, rs, N, sigma, ns, H_rows, g_rows, c_rows);
    fl::add_patch_information(pg, sigma, ns, H_gram, g_gram, c_gram, shifted ? &shift : nullptr);
    EXPECT_LT((H_gram - H_rows).norm(), 1e-9 * H_rows.norm()) << subset;
    EXPECT_LT((g_gram - g_rows).norm(), 1e-9 * (1.0 + g_rows.norm())) << subset;
    EXPECT_NEAR(c_gram, c_rows, 1e-9 * (1.0 + c_rows)) << subset;
  }
}

TEST(PatchInformation, GramFormEqualsTheRows) {
  const Scene& sc = scene();
  const std::vector<fl::Vec3d> pts = sc.points();
  ASSERT_GE(pts.size(), 10u);
  const ExpoState x = Scene::state_at(sc.T_G_Cc, 0.8);
  int checked = 0;
  for (std::size_t i = 0; i < pts.size(); i += 3) {
    for (int level = 0; level < 3; ++level) {
      fl::PhotometricPatch m;
      m.p_G = pts[i];
      m.level = level;
      m.sigma = 4.0;
      m.ref_inv_exposure = 1.0;
      m.inv_exposure = 0.8;
      for (int k = 0; k < fl::kPatchArea; ++k)
        m.reference(k) = 100.0 + 3.0 * (k % 7) - 2.0 * (k / 9);
      const fl::PhotometricFactor f(sc.cur.level(level), sc.camera, T_I_C(), m);
      fl::FactorResidual<fl::PhotometricFactor> r;
      if (!f.linearize(x, r)) continue;
      expect_gram_matches_rows(f, x, static_cast<int>(i) * 3 + level);
      const fl::PhotometricFixedExposureFactor ff(sc.cur.level(level), sc.camera, T_I_C(), m);
      expect_gram_matches_rows(ff, x, static_cast<int>(i) * 3 + level + 1000);
      ++checked;
    }
  }
  EXPECT_GE(checked, 6);
}

// add_patch_information equals the explicit 64×64 inverse of R = ns·I + N Σ Nᵀ (any subset of
// the nuisances), reduces to JᵀJ/ns without nuisances, bounds a patch's pose information by the
// image point's Mᵀ M / σ_u², and a pure brightness change of the patch gives no pose gradient.
TEST(PatchInformation, WoodburyMatchesTheExplicitInverseAndBoundsThePatch) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 24; ++trial) {
    fl::PatchNuisanceJacobian N;
    for (int k = 0; k < fl::kPatchArea; ++k) {
      N.row(k) << 3.0 * n(rng), 3.0 * n(rng), 10.0 + 3.0 * n(rng), 0.1;
    }
    Eigen::Matrix<double, 2, 7> M;
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 7; ++b) M(a, b) = 50.0 * n(rng);
    }
    Eigen::Matrix<double, fl::kPatchArea, 7> J = N.leftCols<2>() * M;
    J.col(6) = N.col(2);  // the exposure column
    Eigen::Matrix<double, fl::kPatchArea, 1> r;
    for (int k = 0; k < fl::kPatchArea; ++k) r(k) = n(rng);
    const double ns = 1.0 + trial % 3, su = 0.25 * (1 + trial % 4);
    fl::PatchNuisanceSigmas sigma{su, su, trial % 2 == 0 ? 0.3 : 0.0, trial % 3 == 0 ? 0.0 : 10.0};
    Eigen::Matrix<double, 7, 7> H = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> g = Eigen::Matrix<double, 7, 1>::Zero();
    double cost = 0.0;
    fl::add_patch_information(J, r, N, sigma, ns, H, g, cost);
    Eigen::MatrixXd R = ns * Eigen::MatrixXd::Identity(fl::kPatchArea, fl::kPatchArea);
    for (int c = 0; c < 4; ++c) {
      const double s = sigma[static_cast<std::size_t>(c)];
      R += s * s * N.col(c) * N.col(c).transpose();
    }
    const Eigen::MatrixXd Ri = R.inverse();
    const Eigen::MatrixXd H_ref = J.transpose() * Ri * J;
    EXPECT_LT((H - H_ref).norm(), 1e-7 * H_ref.norm()) << trial;
    EXPECT_LT((g - J.transpose() * Ri * r).norm(), 1e-7 * (1.0 + g.norm())) << trial;
    EXPECT_NEAR(cost, r.dot(Ri * r), 1e-7 * cost) << trial;
    const Eigen::Matrix<double, 6, 6> bound =
        M.leftCols<6>().transpose() * M.leftCols<6>() / (su * su) - H.topLeftCorner<6, 6>();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(bound);
    EXPECT_GE(es.eigenvalues().minCoeff(), -1e-7 * bound.norm()) << trial;
    if (sigma[2] > 0.0 && sigma[3] > 0.0) {
      // A brightness change γ·I + b of the patch: no pose gradient (up to 1/(σ² NᵀN)).
      Eigen::Matrix<double, 7, 7> Hb = Eigen::Matrix<double, 7, 7>::Zero();
      Eigen::Matrix<double, 7, 1> gb = Eigen::Matrix<double, 7, 1>::Zero();
      double cb = 0.0;
      const Eigen::Matrix<double, fl::kPatchArea, 1> rb = 0.2 * N.col(2) + 5.0 * N.col(3);
      fl::add_patch_information(J, rb, N, sigma, ns, Hb, gb, cb);
      Eigen::Matrix<double, 7, 1> g_plain = J.transpose() * rb / ns;
      EXPECT_LT(gb.head<6>().norm(), 0.05 * g_plain.head<6>().norm()) << trial;
    }
  }
  fl::PatchNuisanceJacobian N = fl::PatchNuisanceJacobian::Random();
  const Eigen::Matrix<double, fl::kPatchArea, 7> J =
      Eigen::Matrix<double, fl::kPatchArea, 7>::Random();
  const Eigen::Matrix<double, fl::kPatchArea, 1> r =
      Eigen::Matrix<double, fl::kPatchArea, 1>::Random();
  Eigen::Matrix<double, 7, 7> H0 = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> g0 = Eigen::Matrix<double, 7, 1>::Zero();
  double c0 = 0.0;
  fl::add_patch_information(J, r, N, fl::PatchNuisanceSigmas{0.0, 0.0, 0.0, 0.0}, 2.0, H0, g0, c0);
  EXPECT_LT((H0 - J.transpose() * J / 2.0).norm(), 1e-9 * H0.norm());
  EXPECT_NEAR(c0, r.squaredNorm() / 2.0, 1e-9 * c0);
}
