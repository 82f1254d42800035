#pragma once
/// @file Pinhole camera with plumb-bob (radial-tangential k1 k2 p1 p2) distortion, OpenCV's model
/// and pixel convention (u = column, v = row, pixel centres at integers), templated on the scalar
/// so that the photometric factor's residual also runs on ceres::Jet:
///
///   x = X/Z, y = Y/Z,  r² = x² + y²,  ρ = 1 + k1 r² + k2 r⁴
///   x_d = x ρ + 2 p1 x y + p2 (r² + 2x²),   y_d = y ρ + p1 (r² + 2y²) + 2 p2 x y
///   u = fx x_d + cx,  v = fy y_d + cy                     (what cv::projectPoints computes)
///
/// ∂uv/∂p_C = diag(fx, fy) · ∂(x_d, y_d)/∂(x, y) · ∂(x, y)/∂p_C, analytic (project()).
///
/// Pyramid level l halves the image l times with cv::pyrDown, which keeps the even pixels of the
/// blurred image: level-l coordinates are uv / 2^l exactly (image_pyramid.hpp). The in-image test
/// takes the level's own size and a margin in that level's pixels, in floating point, so a patch
/// border never overflows at any level (FAST-LIVO2 checks one level-0 border for all levels).

#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/sensors/calibration.hpp>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fire_livwo {

template <typename T>
using Vec2 = Eigen::Matrix<T, 2, 1>;
using Vec2d = Vec2<double>;
/// ∂uv/∂p_C.
using ProjectionJacobian = Eigen::Matrix<double, 2, 3>;

/// Rows and columns of pyramid level `level` of an image of `size` pixels along one axis
/// (cv::pyrDown: ⌈n/2⌉ per level).
inline int pyramid_level_size(int size, int level) {
  for (int l = 0; l < level; ++l) size = (size + 1) / 2;
  return size;
}

/// The camera model of the file comment on top of CameraIntrinsics.
class PinholeCamera {
 public:
  /// Points closer than this along z_C do not project (behind or at the camera) [m].
  static constexpr double kMinDepth = 1e-3;

  PinholeCamera() = default;
  /// @throws std::invalid_argument naming the value for a non-positive size or focal length or a
  ///         non-finite coefficient.
  explicit PinholeCamera(const CameraIntrinsics& K) : K_(K) {
    if (K.width <= 0 || K.height <= 0) {
      throw std::invalid_argument("PinholeCamera: image size must be > 0, got " +
                                  std::to_string(K.width) + "x" + std::to_string(K.height));
    }
    if (!(K.fx > 0.0) || !(K.fy > 0.0) || !std::isfinite(K.fx) || !std::isfinite(K.fy)) {
      throw std::invalid_argument("PinholeCamera: fx, fy must be finite and > 0, got " +
                                  std::to_string(K.fx) + ", " + std::to_string(K.fy));
    }
    for (double c : {K.cx, K.cy, K.k1, K.k2, K.p1, K.p2}) {
      if (!std::isfinite(c)) {
        throw std::invalid_argument("PinholeCamera: principal point or distortion not finite");
      }
    }
  }

  /// The intrinsics.
  [[nodiscard]] const CameraIntrinsics& intrinsics() const { return K_; }
  [[nodiscard]] int width() const { return K_.width; }
  [[nodiscard]] int height() const { return K_.height; }

  /// Distorted normalised coordinates of undistorted normalised (x, y), on any scalar.
  template <typename T>
  [[nodiscard]] Vec2<T> distort(const Vec2<T>& xy) const {
    const T x = xy.x(), y = xy.y();
    const T r2 = x * x + y * y;
    const T rho = T(1.0) + T(K_.k1) * r2 + T(K_.k2) * r2 * r2;
    return {x * rho + T(2.0 * K_.p1) * x * y + T(K_.p2) * (r2 + T(2.0) * x * x),
            y * rho + T(K_.p1) * (r2 + T(2.0) * y * y) + T(2.0 * K_.p2) * x * y};
  }

  /// ∂(x_d, y_d)/∂(x, y) at undistorted normalised (x, y).
  [[nodiscard]] Eigen::Matrix2d distort_jacobian(const Vec2d& xy) const {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double rho = 1.0 + K_.k1 * r2 + K_.k2 * r2 * r2;
    const double drho = 2.0 * (K_.k1 + 2.0 * K_.k2 * r2);  // ∂ρ/∂x = drho·x, ∂ρ/∂y = drho·y
    Eigen::Matrix2d D;
    D(0, 0) = rho + drho * x * x + 2.0 * K_.p1 * y + 6.0 * K_.p2 * x;
    D(0, 1) = drho * x * y + 2.0 * K_.p1 * x + 2.0 * K_.p2 * y;
    D(1, 0) = drho * x * y + 2.0 * K_.p1 * x + 2.0 * K_.p2 * y;
    D(1, 1) = rho + drho * y * y + 6.0 * K_.p1 * y + 2.0 * K_.p2 * x;
    return D;
  }

  /// Pixel of p_C on any scalar; the caller checks z > kMinDepth (is_in_front()).
  template <typename T>
  [[nodiscard]] Vec2<T> project(const Vec3<T>& p_C) const {
    const Vec2<T> d = distort<T>(Vec2<T>(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
    return {T(K_.fx) * d.x() + T(K_.cx), T(K_.fy) * d.y() + T(K_.cy)};
  }

  /// Pixel of p_C and, when J is given, ∂uv/∂p_C (analytic, distortion included).
  Vec2d project(const Vec3d& p_C, ProjectionJacobian* J) const {
    const double iz = 1.0 / p_C.z();
    const Vec2d xy(p_C.x() * iz, p_C.y() * iz);
    const Vec2d d = distort<double>(xy);
    if (J != nullptr) {
      Eigen::Matrix<double, 2, 3> J_xy_p;
      J_xy_p << iz, 0.0, -xy.x() * iz, 0.0, iz, -xy.y() * iz;
      *J = Eigen::Vector2d(K_.fx, K_.fy).asDiagonal() * distort_jacobian(xy) * J_xy_p;
    }
    return {K_.fx * d.x() + K_.cx, K_.fy * d.y() + K_.cy};
  }

  /// True when p_C lies in front of the camera (z > kMinDepth).
  template <typename T>
  [[nodiscard]] static bool is_in_front(const Vec3<T>& p_C) {
    return p_C.z() > T(kMinDepth);
  }

  /// Undistorted normalised coordinates of a pixel (CameraIntrinsics' fixed-point inversion).
  [[nodiscard]] Vec2d unproject_normalised(const Vec2d& uv) const {
    return K_.unproject_normalised(uv);
  }
  /// The ray (x, y, 1) of a pixel, in C.
  [[nodiscard]] Vec3d ray(const Vec2d& uv) const {
    const Vec2d xy = unproject_normalised(uv);
    return {xy.x(), xy.y(), 1.0};
  }
  /// ∂(x, y)/∂uv of the undistorted normalised coordinates at pixel uv (inverse of the
  /// projection's 2×2 pixel Jacobian there).
  [[nodiscard]] Eigen::Matrix2d unproject_jacobian(const Vec2d& uv) const {
    const Eigen::Matrix2d J_uv_xy =
        Eigen::Vector2d(K_.fx, K_.fy).asDiagonal() * distort_jacobian(unproject_normalised(uv));
    return J_uv_xy.inverse();
  }

  /// Columns of pyramid level `level`.
  [[nodiscard]] int level_width(int level) const { return pyramid_level_size(K_.width, level); }
  /// Rows of pyramid level `level`.
  [[nodiscard]] int level_height(int level) const { return pyramid_level_size(K_.height, level); }

  /// True when level-0 pixel uv, seen at pyramid level `level` (uv / 2^l), lies at least
  /// `margin` level-l pixels inside that level's image: margin ≤ u_l ≤ w_l − 1 − margin. The
  /// bilinear sampler reads pixels ⌊s⌋ and ⌊s⌋ + 1 with ⌊s⌋ clamped to w_l − 2, so a sample needs
  /// 0 ≤ s ≤ w_l − 1 and a patch of half extent e (kPatchHalfExtent) needs margin ≥ e. Non-finite
  /// uv is outside.
  [[nodiscard]] bool in_image(const Vec2d& uv, double margin, int level = 0) const {
    if (level < 0 || !uv.allFinite()) return false;
    const double s = std::ldexp(1.0, -level);
    const double u = uv.x() * s, v = uv.y() * s;
    return u >= margin && v >= margin && u <= level_width(level) - 1.0 - margin &&
           v <= level_height(level) - 1.0 - margin;
  }

 private:
  CameraIntrinsics K_;
};

}  // namespace fire_livwo
