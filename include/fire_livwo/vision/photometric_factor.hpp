#pragma once
/// @file Sparse direct photometric residual of one visual map point, paper eq. (11), with the
/// inverse exposure τ of FAST-LIVO2 (REFERENCES.md: residual τ_cur·I_cur − τ_ref·P_ref):
///
///   p_I = R_G_Iᵀ (p_G − p_G_I),  p_C = R_C_I p_I + p_C_I        (T_C_I = T_I_C⁻¹, fixed)
///   u_i = π(p_C)                                                (level-0 pixel,
///   pinhole_camera.hpp) r_k = (τ · I_l(u_i / 2^l + Δu_k) − τ_r · P_k) / σ,  k = 0..63 (8×8 patch
///   on level l)
///
/// with I_l the current image's pyramid level l sampled bilinearly, Δu_k the patch offsets
/// (patch.hpp), P_k the reference patch already warped by A_i^r into the current patch grid
/// (patch_warp.hpp: P_k = I_r(u'_i + A_i^r 2^l Δu_k)), τ_r the reference image's inverse exposure
/// and σ the photometric noise [grey levels] (FAST-LIVO2: σ² = 100). Sign: current minus
/// reference, as eq. (11) writes it. The state x is the IMU state at the image's mid-exposure
/// stamp; the camera channel (a later step) aligns it.
///
/// Jacobians (right perturbation R ⊞ δθ = R·Exp(δθ); g_k = ∇I_l at the sample, the exact
/// gradient of the bilinear interpolant; J_π = ∂u/∂p_C):
///   ∂r_k/∂δθ      = (τ/σ) g_kᵀ 2^−l J_π R_C_I [p_I]×
///   ∂r_k/∂δp_G_I  = −(τ/σ) g_kᵀ 2^−l J_π R_C_I R_G_Iᵀ
///   ∂r_k/∂δτ      = I_l(·) / σ
/// rows k, columns (δθ, δp_G_I[, δτ]). The warped reference patch and A_i^r do not depend on the
/// state (computed at the prior pose, as FAST-LIVO2 does).
///
/// PhotometricFactor takes τ from the state (ExtendState<NavState, nav::inv_exposure>; with the
/// random walk of AugmentedProcessModel and the camera's recorded exposure as its prior);
/// PhotometricFixedExposureFactor takes the patch's fixed τ and touches the pose only.

#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/patch.hpp>
#include <fire_livwo/vision/patch_information.hpp>
#include <fire_livwo/vision/patch_screen.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace fire_livwo {
namespace nav {
/// Inverse exposure τ of the current image as an augmented state component (unitless; τ₀ = 1,
/// FAST-LIVO2's inv_expo_time).
struct inv_exposure : Component<EuclideanManifold<1>> {
  static constexpr const char* kName = "inv_exposure";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
}  // namespace nav

/// One map point's photometric measurement on one pyramid level.
struct PhotometricPatch {
  Vec3d p_G = Vec3d::Zero();                    ///< visual map point in G [m]
  PatchVector reference = PatchVector::Zero();  ///< P_k: warped reference patch [grey levels]
  double ref_inv_exposure = 1.0;                ///< τ_r of the reference image
  double inv_exposure = 1.0;  ///< τ of the current image (PhotometricFixedExposureFactor only)
  int level = 0;              ///< pyramid level l of the current image the patch lives on
  double sigma = 10.0;        ///< photometric noise σ [grey levels], > 0
};

/// Eq. (11) for one patch on one level, over (R_G_I, p_G_I[, inv_exposure]).
template <bool kEstimateExposure>
class PhotometricPatchFactor {
 public:
  static constexpr int kResidualDim = kPatchArea;
  using Components = std::conditional_t<kEstimateExposure,
                                        ComponentList<nav::R_G_I, nav::p_G_I, nav::inv_exposure>,
                                        ComponentList<nav::R_G_I, nav::p_G_I>>;
  /// Columns of J: (δθ, δp_G_I[, δτ]).
  static constexpr int kDof = Components::kDof;

  PhotometricPatchFactor() = default;
  /// @param current  level m.level of the current image's pyramid (not owned: it must outlive
  ///                 the factor)
  /// @param camera   the camera (level 0 intrinsics)
  /// @param T_I_C    camera → IMU extrinsic (fixed)
  /// @throws std::invalid_argument naming the value for σ ≤ 0, a negative level, a non-finite
  ///         input, or a view whose size is not the camera's at that level.
  PhotometricPatchFactor(const GreyImageView& current, const PinholeCamera& camera,
                         const Eigen::Isometry3d& T_I_C, const PhotometricPatch& m)
      : image_(current), camera_(camera), m_(m) {
    const char* who = kEstimateExposure ? "PhotometricFactor" : "PhotometricFixedExposureFactor";
    if (!(m.sigma > 0.0) || !std::isfinite(m.sigma)) {
      throw std::invalid_argument(std::string(who) + ": sigma must be finite and > 0, got " +
                                  std::to_string(m.sigma));
    }
    if (m.level < 0 || m.level > 16) {
      throw std::invalid_argument(std::string(who) + ": level must be in [0, 16], got " +
                                  std::to_string(m.level));
    }
    if (!m.p_G.allFinite() || !m.reference.allFinite() || !std::isfinite(m.ref_inv_exposure) ||
        !std::isfinite(m.inv_exposure) || !T_I_C.matrix().allFinite()) {
      throw std::invalid_argument(std::string(who) +
                                  ": point, patch, exposure or T_I_C not finite");
    }
    if (!current.samplable() || current.width != camera.level_width(m.level) ||
        current.height != camera.level_height(m.level)) {
      throw std::invalid_argument(
          std::string(who) + ": image level is " + std::to_string(current.width) + "x" +
          std::to_string(current.height) + ", the camera's level " + std::to_string(m.level) +
          " is " + std::to_string(camera.level_width(m.level)) + "x" +
          std::to_string(camera.level_height(m.level)));
    }
    R_C_I_ = T_I_C.linear().transpose();
    p_C_I_ = -R_C_I_ * T_I_C.translation();
    scale_ = std::ldexp(1.0, -m.level);
  }

  /// Whitened residual and its Jacobian over (δθ, δp_G_I[, δτ]); false when the point is behind
  /// the camera or the patch leaves the image (rejection() says which). With J and `N`, also the
  /// residual's derivatives w.r.t. the patch's nuisances (patch_information.hpp), columns
  ///   0, 1: the patch centre's level-0 pixel position u_i, (τ/σ) 2^−l g_kᵀ (the pose columns
  ///         of J are N.leftCols(2) · ∂u_i/∂(δθ, δp));
  ///   2:    a relative gain of the current patch, I ← (1 + γ) I: τ I_l / σ;
  ///   3:    an offset of the current patch, I ← I + b [grey levels]: τ / σ.
  template <class State>
  bool linearize(const State& x, FactorResidual<PhotometricPatchFactor>& r,
                 FactorJacobian<PhotometricPatchFactor>* J = nullptr,
                 PatchNuisanceJacobian* N = nullptr) const {
    const bool jac = J != nullptr;
    return visit_pixels(x, jac,
                        [&](int k, double I, double res, double gu, double gv, double a,
                            double inv_sigma, const Eigen::Matrix<double, 2, 6>& M) {
                          r(k) = res;
                          if (!jac) return;
                          J->template block<1, 6>(k, 0) = (a * gu) * M.row(0) + (a * gv) * M.row(1);
                          if constexpr (kEstimateExposure) (*J)(k, 6) = inv_sigma * I;
                          if (N != nullptr) N->row(k) << a * scale_ * gu, a * scale_ * gv, a * I, a;
                        });
  }

  /// The linearisation of linearize() with J and N, reduced to its Gram matrix
  /// (patch_information.hpp, PatchGram): what add_patch_information needs, at a fraction of the
  /// cost. False where linearize() is false.
  template <class State>
  bool linearize_gram(const State& x, PatchGram<kDof>& out) const {
    // The 15 distinct products of b = (a g_u, a g_v, I/σ, 1, r), kept in registers.
    double s00 = 0, s01 = 0, s02 = 0, s03 = 0, s04 = 0, s11 = 0, s12 = 0, s13 = 0, s14 = 0;
    double s22 = 0, s23 = 0, s24 = 0, s34 = 0, s44 = 0;
    double a_x = 0.0, inv_sigma_x = 1.0;
    Eigen::Matrix<double, 2, 6> M_x = Eigen::Matrix<double, 2, 6>::Zero();
    const bool ok =
        visit_pixels(x, true,
                     [&](int k, double I, double res, double gu, double gv, double a,
                         double inv_sigma, const Eigen::Matrix<double, 2, 6>& M) {
                       const double b0 = a * gu, b1 = a * gv, b2 = inv_sigma * I;
                       s00 += b0 * b0, s01 += b0 * b1, s02 += b0 * b2, s03 += b0, s04 += b0 * res;
                       s11 += b1 * b1, s12 += b1 * b2, s13 += b1, s14 += b1 * res;
                       s22 += b2 * b2, s23 += b2, s24 += b2 * res, s34 += res, s44 += res * res;
                       if (k == 0) a_x = a, inv_sigma_x = inv_sigma, M_x = M;
                     });
    if (!ok) return false;
    const double n = static_cast<double>(kPatchArea);  // Σ 1·1
    out.G << s00, s01, s02, s03, s04,                  //
        s01, s11, s12, s13, s14,                       //
        s02, s12, s22, s23, s24,                       //
        s03, s13, s23, n, s34,                         //
        s04, s14, s24, s34, s44;
    out.T_J.setZero();
    out.T_J.template block<2, 6>(0, 0) = M_x;
    if constexpr (kEstimateExposure) out.T_J(2, 6) = 1.0;
    out.t_N << scale_, scale_, a_x / inv_sigma_x, a_x;
    return true;
  }

  /// The same residual on any scalar (for autodiff checks).
  template <class State>
  bool residual(const State& x, Eigen::Matrix<typename State::Scalar, kPatchArea, 1>& r) const {
    using T = typename State::Scalar;
    const Mat3<T>& R = x.template get<nav::R_G_I>();
    const Vec3<T> p_I = R.transpose() * (m_.p_G.cast<T>() - x.template get<nav::p_G_I>());
    const Vec3<T> p_C = R_C_I_.cast<T>() * p_I + p_C_I_.cast<T>();
    if (!PinholeCamera::is_in_front(p_C)) return false;
    const Vec2<T> uv = camera_.project<T>(p_C);
    const Vec2d uv_value(detail::scalar_of(uv.x()), detail::scalar_of(uv.y()));
    if (!camera_.in_image(uv_value, kPatchHalfExtent, m_.level)) return false;
    const T tau = inv_exposure(x);
    for (int k = 0; k < kPatchArea; ++k) {
      const Vec2d o = patch_offset(k);
      const T I =
          sample_bilinear<T>(image_, uv.x() * T(scale_) + T(o.x()), uv.y() * T(scale_) + T(o.y()));
      r(k) = (tau * I - T(m_.ref_inv_exposure * m_.reference(k))) / T(m_.sigma);
    }
    return true;
  }

  /// Why linearize() gives no residual at x (kBehindCamera, kOutsideImage), else kNone.
  template <class State>
  PatchRejection rejection(const State& x) const {
    const Vec3d p_C = point_in_camera(x);
    if (!PinholeCamera::is_in_front(p_C)) return PatchRejection::kBehindCamera;
    if (!camera_.in_image(camera_.project(p_C, nullptr), kPatchHalfExtent, m_.level)) {
      return PatchRejection::kOutsideImage;
    }
    return PatchRejection::kNone;
  }

  /// rejection(), then the clipping and texture tests of both the current patch at x and the
  /// reference patch (patch_screen.hpp): what a channel asks once per image before iterating.
  template <class State>
  PatchRejection check(const State& x, const PatchScreenOptions& o = {}) const {
    PatchVector cur;
    if (const PatchRejection g = current_patch(x, &cur); g != PatchRejection::kNone) return g;
    if (const PatchRejection c = screen_patch_intensities(cur, o); c != PatchRejection::kNone) {
      return c;
    }
    return screen_patch_intensities(m_.reference, o);
  }

  /// The current patch I_l(u_i / 2^l + Δu_k) at x [grey levels], or the geometric rejection.
  template <class State>
  PatchRejection current_patch(const State& x, PatchVector* patch) const {
    if (const PatchRejection g = rejection(x); g != PatchRejection::kNone) return g;
    const Vec2d c = camera_.project(point_in_camera(x), nullptr) * scale_;
    for (int k = 0; k < kPatchArea; ++k) {
      const Vec2d s = c + patch_offset(k);
      (*patch)(k) = sample_bilinear(image_, s.x(), s.y(), nullptr);
    }
    return PatchRejection::kNone;
  }

  /// The map point in C at x.
  template <class State>
  Vec3d point_in_camera(const State& x) const {
    return R_C_I_ * (x.template get<nav::R_G_I>().transpose() *
                     (m_.p_G - x.template get<nav::p_G_I>())) +
           p_C_I_;
  }

  /// The measurement.
  const PhotometricPatch& patch() const { return m_; }

 private:
  // The geometry of linearize() (false behind the camera or outside the image), then per pixel k
  // of the patch f(k, I, r_k, g_u, g_v, a = τ/σ, 1/σ, M) with M = ∂(u_i / 2^l)/∂(δθ, δp) (filled
  // only with `jac`).
  template <class State, class PixelFn>
  bool visit_pixels(const State& x, bool jac, PixelFn&& f) const {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d p_I = R.transpose() * (m_.p_G - x.template get<nav::p_G_I>());
    const Vec3d p_C = R_C_I_ * p_I + p_C_I_;
    if (!PinholeCamera::is_in_front(p_C)) return false;
    ProjectionJacobian J_pi;
    const Vec2d uv = camera_.project(p_C, jac ? &J_pi : nullptr);
    if (!camera_.in_image(uv, kPatchHalfExtent, m_.level)) return false;
    const Vec2d c = uv * scale_;
    const double inv_sigma = 1.0 / m_.sigma;
    const double tau = inv_exposure(x);
    const double a = tau * inv_sigma;
    const double b = m_.ref_inv_exposure * inv_sigma;
    Eigen::Matrix<double, 2, 6> M = Eigen::Matrix<double, 2, 6>::Zero();
    if (jac) {
      const Eigen::Matrix<double, 2, 3> JR = scale_ * J_pi * R_C_I_;
      M.leftCols<3>() = JR * so3::hat(p_I);
      M.rightCols<3>() = -JR * R.transpose();
    }
    // The 64 samples lie on a unit grid, so they share one pair of bilinear weights: read the
    // 9×9 block of pixels under the patch once (sample_bilinear's formula, FAST-LIVO2's trick).
    const Vec2d s0 = c - Vec2d::Constant(kPatchHalfExtent);
    int x0 = static_cast<int>(std::floor(s0.x()));
    int y0 = static_cast<int>(std::floor(s0.y()));
    x0 = std::min(x0, image_.width - kPatchSize - 1);  // s0 + 7 = w − 1 exactly: last cell
    y0 = std::min(y0, image_.height - kPatchSize - 1);
    const double wx = s0.x() - x0, wy = s0.y() - y0;
    for (int row = 0; row < kPatchSize; ++row) {
      const float* p0 = image_.data + static_cast<std::ptrdiff_t>(y0 + row) * image_.stride + x0;
      const float* p1 = p0 + image_.stride;
      for (int col = 0; col < kPatchSize; ++col) {
        const int k = row * kPatchSize + col;
        const double top = p0[col] + wx * (p0[col + 1] - p0[col]);
        const double bottom = p1[col] + wx * (p1[col + 1] - p1[col]);
        const double I = top + wy * (bottom - top);
        const double gu = (1.0 - wy) * (p0[col + 1] - p0[col]) + wy * (p1[col + 1] - p1[col]);
        const double gv = bottom - top;
        f(k, I, a * I - b * m_.reference(k), gu, gv, a, inv_sigma, M);
      }
    }
    return true;
  }

  template <class State>
  typename State::Scalar inv_exposure(const State& x) const {
    if constexpr (kEstimateExposure) {
      return x.template get<nav::inv_exposure>()(0);
    } else {
      return typename State::Scalar(m_.inv_exposure);
    }
  }

  GreyImageView image_;
  PinholeCamera camera_;
  PhotometricPatch m_;
  Mat3d R_C_I_ = Mat3d::Identity();
  Vec3d p_C_I_ = Vec3d::Zero();
  double scale_ = 1.0;
};

/// Eq. (11) with the inverse exposure τ as an augmented state (ExtendState<NavState,
/// nav::inv_exposure>).
using PhotometricFactor = PhotometricPatchFactor<true>;
/// Eq. (11) with the patch's fixed τ (pose only).
using PhotometricFixedExposureFactor = PhotometricPatchFactor<false>;

}  // namespace fire_livwo
