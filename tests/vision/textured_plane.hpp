#pragma once
// Test scene for the vision tests: a plane with an analytic texture, rendered by ray casting
// through the distorted pinhole camera (each pixel centre's ray meets the plane; the texture is
// evaluated there), so an image from any pose is known exactly.
#include <fire_livwo/vision/image_pyramid.hpp>
#include <fire_livwo/vision/pinhole_camera.hpp>

#include <Eigen/Geometry>
#include <cmath>

namespace fire_livwo::test {

/// The camera of the vision tests: 320×240, mild plumb-bob distortion.
inline CameraIntrinsics test_intrinsics() {
  CameraIntrinsics K;
  K.width = 320;
  K.height = 240;
  K.fx = 300.0;
  K.fy = 295.0;
  K.cx = 161.3;
  K.cy = 118.6;
  K.k1 = -0.06;
  K.k2 = 0.012;
  K.p1 = 0.0012;
  K.p2 = -0.0008;
  return K;
}

/// A plane through `origin` spanned by the orthonormal (e1, e2), normal e1 × e2.
struct TexturedPlane {
  Vec3d origin = Vec3d(0.0, 0.0, 2.5);
  Vec3d e1 = Vec3d::UnitX();
  Vec3d e2 = Vec3d::UnitY();

  [[nodiscard]] Vec3d normal() const { return e1.cross(e2).normalized(); }

  /// Grey level at in-plane coordinates (a, b) [m]: sums of sinusoids, periods 13–58 cm, range
  /// ≈ 40–216.
  [[nodiscard]] static double texture(double a, double b) {
    constexpr double k2pi = 6.283185307179586;
    return 128.0 + 38.0 * std::sin(k2pi * a / 0.26 + 0.3) * std::cos(k2pi * b / 0.22) +
           28.0 * std::sin(k2pi * (a + 2.0 * b) / 0.58) +
           22.0 * std::cos(k2pi * (3.0 * a - b) / 0.46);
  }

  /// Where the ray o + λ d meets the plane (λ > 0), else false.
  [[nodiscard]] bool intersect(const Vec3d& o, const Vec3d& d, Vec3d* X) const {
    const Vec3d n = normal();
    const double den = n.dot(d);
    if (std::abs(den) < 1e-12) return false;
    const double lambda = n.dot(origin - o) / den;
    if (!(lambda > 0.0)) return false;
    *X = o + lambda * d;
    return true;
  }

  /// Grey level of the plane point X.
  [[nodiscard]] double intensity(const Vec3d& X) const {
    return texture(e1.dot(X - origin), e2.dot(X - origin));
  }

  /// The image seen by a camera at T_G_C, times `gain` (exposure), 0 where the plane is missed.
  [[nodiscard]] GreyImage render(const PinholeCamera& camera, const Eigen::Isometry3d& T_G_C,
                                 double gain = 1.0) const {
    GreyImage img(camera.width(), camera.height(), 0.0f);
    for (int r = 0; r < img.height; ++r) {
      for (int c = 0; c < img.width; ++c) {
        const Vec3d d = T_G_C.linear() * camera.ray(Vec2d(c, r));
        Vec3d X;
        if (intersect(T_G_C.translation(), d, &X)) {
          img.at(r, c) = static_cast<float>(gain * intensity(X));
        }
      }
    }
    return img;
  }
};

/// A tilted plane facing a camera at the origin that looks along +z.
inline TexturedPlane tilted_plane() {
  TexturedPlane p;
  p.origin = Vec3d(0.1, -0.05, 2.5);
  p.e1 = Vec3d(1.0, 0.0, 0.25).normalized();
  p.e2 = (Vec3d(0.0, 1.0, -0.2) - Vec3d(0.0, 1.0, -0.2).dot(p.e1) * p.e1).normalized();
  return p;
}

/// A pose from a rotation vector and a translation.
inline Eigen::Isometry3d pose(const Vec3d& rotvec, const Vec3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(rotvec.norm(), rotvec.norm() > 0 ? rotvec.normalized() : Vec3d::UnitZ())
          .toRotationMatrix();
  T.translation() = t;
  return T;
}

}  // namespace fire_livwo::test
