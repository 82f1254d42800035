#pragma once
/// @file The plane-induced affine warp A_i^r of paper eq. (11) and the warped reference patch.
///
/// A map point p_G on a plane of unit normal n_G, seen by a reference camera C_r (T_G_Cr) and by
/// the current camera C_c (T_G_Cc, the prior pose of the update):
///   in C_c the plane is n_cᵀ X = d_c with n_c = R_G_Ccᵀ n_G, d_c = n_cᵀ p_c;
///   a current ray r_c = (x, y, 1) meets it at X_c = d_c r_c / (n_cᵀ r_c), so
///   X_r = R_rc X_c + t_rc ∝ H r_c,   H = R_rc + t_rc n_cᵀ / d_c   (homography C_c → C_r);
///   u_r(u_c) = π(H r(u_c)),  A_i^r = ∂u_r/∂u_c at u_c = π(p_c) = J_π(H r_c) · H · [I; 0] · ∂(x,
///   y)/∂u_c
/// (analytic; FAST-LIVO2 forms A from finite differences half a patch wide).
///
/// The reference term of eq. (11), I_r(u'_i + A_i^r Δu), for a patch on current level l: sample k
/// sits 2^l Δu_k level-0 pixels from u_i in the current image, hence A 2^l Δu_k from u'_i in the
/// reference, read on reference level m at (u'_i + A 2^l Δu_k) / 2^m. m ≥ l is the first level
/// where the warped patch is no more than 3 times the area of the current one
/// (|det A| / 4^(m−l) ≤ 3, FAST-LIVO2's search level), so the reference is not undersampled when
/// the current view is farther away.
///
/// The warp is computed once per image at the prior pose and kept over the iterations, as
/// FAST-LIVO2 does: the photometric factor depends on the state through the current samples only.

#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

namespace fire_livwo {

/// The affine warp of one map point between a reference and the current view.
struct PatchWarp {
  PatchRejection status = PatchRejection::kNone;            ///< kNone when the fields hold
  Eigen::Matrix2d A_ref_cur = Eigen::Matrix2d::Identity();  ///< A_i^r = ∂u_r/∂u_c
  Vec2d uv_ref = Vec2d::Zero();                             ///< u'_i, level-0 pixel in C_r
  Vec2d uv_cur = Vec2d::Zero();                             ///< u_i, level-0 pixel in C_c
};

/// Below this |cos| between the plane normal and the viewing ray (≈ 87°) a view is edge-on.
inline constexpr double kMinWarpViewCosine = 0.05;

/// A_i^r of the plane through p_G with normal n_G (see the file comment).
inline PatchWarp plane_affine_warp(const PinholeCamera& camera, const Eigen::Isometry3d& T_G_Cr,
                                   const Eigen::Isometry3d& T_G_Cc, const Vec3d& p_G,
                                   const Vec3d& n_G) {
  PatchWarp w;
  const Vec3d p_r = T_G_Cr.inverse() * p_G;
  const Vec3d p_c = T_G_Cc.inverse() * p_G;
  if (!PinholeCamera::is_in_front(p_r) || !PinholeCamera::is_in_front(p_c)) {
    w.status = PatchRejection::kBehindCamera;
    return w;
  }
  const double n_norm = n_G.norm();
  if (!(n_norm > 0.0) || !std::isfinite(n_norm)) {
    w.status = PatchRejection::kDegenerateWarp;
    return w;
  }
  const Vec3d n_c = T_G_Cc.linear().transpose() * (n_G / n_norm);
  const double d_c = n_c.dot(p_c);
  const double d_r = (T_G_Cr.linear().transpose() * (n_G / n_norm)).dot(p_r);
  if (std::abs(d_c) < kMinWarpViewCosine * p_c.norm() ||
      std::abs(d_r) < kMinWarpViewCosine * p_r.norm()) {
    w.status = PatchRejection::kDegenerateWarp;
    return w;
  }
  const Eigen::Isometry3d T_r_c = T_G_Cr.inverse() * T_G_Cc;
  const Mat3d H = T_r_c.linear() + T_r_c.translation() * n_c.transpose() / d_c;
  const Vec2d xy_c(p_c.x() / p_c.z(), p_c.y() / p_c.z());
  w.uv_cur = camera.project(p_c, nullptr);
  ProjectionJacobian J_pi;
  w.uv_ref = camera.project(p_r, nullptr);
  camera.project(Vec3d(H * Vec3d(xy_c.x(), xy_c.y(), 1.0)), &J_pi);
  const Eigen::Matrix2d J_uv_xy =
      Eigen::Vector2d(camera.intrinsics().fx, camera.intrinsics().fy).asDiagonal() *
      camera.distort_jacobian(xy_c);
  w.A_ref_cur = J_pi * H.leftCols<2>() * J_uv_xy.inverse();
  const double det = w.A_ref_cur.determinant();
  if (!w.A_ref_cur.allFinite() || !(std::abs(det) > 1e-6) || !(std::abs(det) < 1e6)) {
    w.status = PatchRejection::kDegenerateWarp;
  }
  return w;
}

/// The reference level m for a current patch on level `level` (see the file comment), capped at
/// max_level.
inline int reference_level(const Eigen::Matrix2d& A_ref_cur, int level, int max_level) {
  int m = level;
  double area = std::abs(A_ref_cur.determinant());
  while (area > 3.0 && m < max_level) {
    ++m;
    area *= 0.25;
  }
  return m;
}

/// Eq. (11)'s reference term for a current patch on `level`: P_k = I_r,m((u'_i + A 2^l Δu_k) /
/// 2^m), on the reference level m = reference_level(); `ref_level` receives m. Returns
/// kBadLevel when the reference pyramid lacks level `level`, kOutsideImage when a sample leaves
/// level m (the patch is left untouched then).
inline PatchRejection warp_reference_patch(const ImagePyramid& reference, const Vec2d& uv_ref,
                                           const Eigen::Matrix2d& A_ref_cur, int level,
                                           PatchVector* patch, int* ref_level = nullptr) {
  if (level < 0 || level >= reference.num_levels()) return PatchRejection::kBadLevel;
  const int m = reference_level(A_ref_cur, level, reference.num_levels() - 1);
  const GreyImageView img = reference.level(m);
  if (!img.samplable()) return PatchRejection::kOutsideImage;
  const double to_m = std::ldexp(1.0, -m);
  const Eigen::Matrix2d A_m = A_ref_cur * (std::ldexp(1.0, level) * to_m);
  const Vec2d c = uv_ref * to_m;
  PatchVector out;
  for (int k = 0; k < kPatchArea; ++k) {
    const Vec2d s = c + A_m * patch_offset(k);
    if (!(s.x() >= 0.0 && s.y() >= 0.0 && s.x() <= img.width - 1.0 && s.y() <= img.height - 1.0)) {
      return PatchRejection::kOutsideImage;
    }
    out(k) = sample_bilinear(img, s.x(), s.y(), nullptr);
  }
  *patch = out;
  if (ref_level != nullptr) *ref_level = m;
  return PatchRejection::kNone;
}

}  // namespace fire_livwo
