#pragma once
/// @file SO(3) maths templated on the scalar, so that every function also runs on ceres::Jet.
///
/// Conventions (docs/conventions.md): right perturbation R ⊞ δ = R·Exp(δ); the right Jacobian
/// J_r(φ) satisfies Exp(φ + δ) ≈ Exp(φ)·Exp(J_r(φ)·δ). Every function is safe at θ = 0 (Taylor
/// branches that never take sqrt(0), so Jet derivatives stay finite) and at θ = π (Log goes through
/// a quaternion and atan2 instead of acos and 1/sin θ).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <cmath>

namespace fire_livwo {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
using Vec3d = Vec3<double>;
using Mat3d = Mat3<double>;

namespace so3 {

/// π.
inline constexpr double kPi = 3.14159265358979323846;

/// Below this θ² the closed forms are replaced by their Taylor series (error < 1e-20).
inline constexpr double kSmallAngleSq = 1e-6;

/// Skew-symmetric matrix: hat(a)·b = a × b.
template <typename Derived>
Mat3<typename Derived::Scalar> hat(const Eigen::MatrixBase<Derived>& v) {
  using T = typename Derived::Scalar;
  Mat3<T> m;
  m << T(0), -v(2), v(1),  //
      v(2), T(0), -v(0),   //
      -v(1), v(0), T(0);
  return m;
}

/// Inverse of hat for a skew-symmetric matrix (the antisymmetric part of any matrix).
template <typename Derived>
Vec3<typename Derived::Scalar> vee(const Eigen::MatrixBase<Derived>& m) {
  using T = typename Derived::Scalar;
  return Vec3<T>(T(0.5) * (m(2, 1) - m(1, 2)), T(0.5) * (m(0, 2) - m(2, 0)),
                 T(0.5) * (m(1, 0) - m(0, 1)));
}

namespace detail {
/// Coefficients of the Rodrigues-type series shared by Exp and the Jacobians:
/// a = sin θ/θ, b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³.
template <typename T>
struct RodriguesCoefficients {
  T a, b, c;
};

template <typename T>
RodriguesCoefficients<T> rodrigues(const T& theta_sq) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  RodriguesCoefficients<T> k;
  if (theta_sq < T(kSmallAngleSq)) {
    const T t2 = theta_sq;
    const T t4 = t2 * t2;
    k.a = T(1) - t2 / T(6) + t4 / T(120);
    k.b = T(0.5) - t2 / T(24) + t4 / T(720);
    k.c = T(1.0 / 6.0) - t2 / T(120) + t4 / T(5040);
  } else {
    const T theta = sqrt(theta_sq);
    const T s = sin(theta);
    const T co = cos(theta);
    k.a = s / theta;
    k.b = (T(1) - co) / theta_sq;
    k.c = (theta - s) / (theta_sq * theta);
  }
  return k;
}
}  // namespace detail

/// Exponential map R = Exp(φ) (Rodrigues).
template <typename Derived>
Mat3<typename Derived::Scalar> Exp(const Eigen::MatrixBase<Derived>& phi) {
  using T = typename Derived::Scalar;
  const auto k = detail::rodrigues<T>(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() + k.a * W + k.b * (W * W);
}

/// Unit quaternion (w, x, y, z) of a rotation matrix, w ≥ 0 (Shepperd's method: the largest
/// diagonal combination is chosen so that no division by a small number happens).
template <typename T>
Eigen::Matrix<T, 4, 1> quaternion_wxyz(const Mat3<T>& R) {
  using std::sqrt;
  Eigen::Matrix<T, 4, 1> q;
  const T tr = R(0, 0) + R(1, 1) + R(2, 2);
  if (tr > R(0, 0) && tr > R(1, 1) && tr > R(2, 2)) {
    const T s = T(2) * sqrt(T(1) + tr);
    q << T(0.25) * s, (R(2, 1) - R(1, 2)) / s, (R(0, 2) - R(2, 0)) / s, (R(1, 0) - R(0, 1)) / s;
  } else if (R(0, 0) > R(1, 1) && R(0, 0) > R(2, 2)) {
    const T s = T(2) * sqrt(T(1) + R(0, 0) - R(1, 1) - R(2, 2));
    q << (R(2, 1) - R(1, 2)) / s, T(0.25) * s, (R(0, 1) + R(1, 0)) / s, (R(0, 2) + R(2, 0)) / s;
  } else if (R(1, 1) > R(2, 2)) {
    const T s = T(2) * sqrt(T(1) + R(1, 1) - R(0, 0) - R(2, 2));
    q << (R(0, 2) - R(2, 0)) / s, (R(0, 1) + R(1, 0)) / s, T(0.25) * s, (R(1, 2) + R(2, 1)) / s;
  } else {
    const T s = T(2) * sqrt(T(1) + R(2, 2) - R(0, 0) - R(1, 1));
    q << (R(1, 0) - R(0, 1)) / s, (R(0, 2) + R(2, 0)) / s, (R(1, 2) + R(2, 1)) / s, T(0.25) * s;
  }
  if (q(0) < T(0)) q = -q;
  return q / q.norm();
}

/// Logarithm φ = Log(R), |φ| ∈ [0, π]. Through the quaternion: θ = 2·atan2(|v|, w), which stays
/// well conditioned at θ = π where the usual (R − Rᵀ)/(2 sin θ) formula breaks down.
template <typename T>
Vec3<T> Log(const Mat3<T>& R) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<T, 4, 1> q = quaternion_wxyz(R);
  const Vec3<T> v = q.template tail<3>();
  const T n_sq = v.squaredNorm();
  const T& w = q(0);
  if (n_sq < T(kSmallAngleSq) * T(0.25)) {
    // 2·atan(n/w)/n = (2/w)(1 − n²/(3w²) + n⁴/(5w⁴)); w ≈ 1 here.
    const T w_sq = w * w;
    const T r = n_sq / w_sq;
    return (T(2) / w) * (T(1) - r / T(3) + r * r / T(5)) * v;
  }
  const T n = sqrt(n_sq);
  return (T(2) * atan2(n, w) / n) * v;
}

/// Right Jacobian J_r(φ) = I − b·[φ]× + c·[φ]×², so that Exp(φ + δ) ≈ Exp(φ)·Exp(J_r(φ)·δ).
template <typename Derived>
Mat3<typename Derived::Scalar> right_jacobian(const Eigen::MatrixBase<Derived>& phi) {
  using T = typename Derived::Scalar;
  const auto k = detail::rodrigues<T>(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() - k.b * W + k.c * (W * W);
}

/// Left Jacobian J_l(φ) = J_r(−φ), so that Exp(φ + δ) ≈ Exp(J_l(φ)·δ)·Exp(φ).
template <typename Derived>
Mat3<typename Derived::Scalar> left_jacobian(const Eigen::MatrixBase<Derived>& phi) {
  using T = typename Derived::Scalar;
  const auto k = detail::rodrigues<T>(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() + k.b * W + k.c * (W * W);
}

namespace detail {
/// d = 1/θ² − (1 + cos θ)/(2θ sin θ) = 1/θ² − cot(θ/2)/(2θ); finite at θ = π (cot(π/2) = 0).
template <typename T>
T inverse_jacobian_coefficient(const T& theta_sq) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (theta_sq < T(kSmallAngleSq)) {
    return T(1.0 / 12.0) + theta_sq / T(720) + theta_sq * theta_sq / T(30240);
  }
  const T theta = sqrt(theta_sq);
  const T half = T(0.5) * theta;
  return T(1) / theta_sq - cos(half) / (T(2) * theta * sin(half));
}
}  // namespace detail

/// J_r(φ)⁻¹ = I + ½[φ]× + d·[φ]×²; valid for |φ| ≤ π (singular only at 2π).
template <typename Derived>
Mat3<typename Derived::Scalar> right_jacobian_inverse(const Eigen::MatrixBase<Derived>& phi) {
  using T = typename Derived::Scalar;
  const T d = detail::inverse_jacobian_coefficient<T>(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() + T(0.5) * W + d * (W * W);
}

/// J_l(φ)⁻¹ = J_r(−φ)⁻¹.
template <typename Derived>
Mat3<typename Derived::Scalar> left_jacobian_inverse(const Eigen::MatrixBase<Derived>& phi) {
  using T = typename Derived::Scalar;
  const T d = detail::inverse_jacobian_coefficient<T>(phi.squaredNorm());
  const Mat3<T> W = hat(phi);
  return Mat3<T>::Identity() - T(0.5) * W + d * (W * W);
}

/// Nearest rotation matrix to a matrix that drifted from SO(3) by rounding (via the quaternion).
template <typename T>
Mat3<T> orthonormalize(const Mat3<T>& R) {
  const Eigen::Matrix<T, 4, 1> q = quaternion_wxyz(R);
  const T w = q(0), x = q(1), y = q(2), z = q(3);
  Mat3<T> out;
  out << T(1) - T(2) * (y * y + z * z), T(2) * (x * y - w * z), T(2) * (x * z + w * y),  //
      T(2) * (x * y + w * z), T(1) - T(2) * (x * x + z * z), T(2) * (y * z - w * x),     //
      T(2) * (x * z - w * y), T(2) * (y * z + w * x), T(1) - T(2) * (x * x + y * y);
  return out;
}

}  // namespace so3
}  // namespace fire_livwo
