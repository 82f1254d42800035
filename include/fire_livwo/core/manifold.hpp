#pragma once
/// @file The manifolds a state component can live on. Each one is a stateless traits type with
/// its degrees of freedom, a value type templated on the scalar, and ⊞ / ⊟:
///   plus(x, δ)    = x ⊞ δ
///   minus(x, y)   = x ⊟ y, so that y ⊞ (x ⊟ y) = x
///   d_minus_d_x   = ∂((x ⊞ δ) ⊟ y)/∂δ at δ = 0 (used by the filter's prior term on the manifold)
/// Add a manifold by writing one more such type; the composite state needs no change.

#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>

namespace fire_livwo {

/// SO(3) with right perturbation R ⊞ δθ = R·Exp(δθ).
struct SO3Manifold {
  static constexpr int kDof = 3;
  template <typename T>
  using Value = Mat3<T>;
  template <typename T>
  using Tangent = Vec3<T>;

  template <typename T>
  static Value<T> identity() {
    return Value<T>::Identity();
  }
  template <typename T, typename Derived>
  static Value<T> plus(const Value<T>& x, const Eigen::MatrixBase<Derived>& delta) {
    return x * so3::Exp(delta);
  }
  template <typename T>
  static Tangent<T> minus(const Value<T>& x, const Value<T>& y) {
    return so3::Log<T>(y.transpose() * x);
  }
  template <typename T>
  static Mat3<T> d_minus_d_x(const Value<T>& x, const Value<T>& y) {
    return so3::right_jacobian_inverse(minus<T>(x, y));
  }
  template <typename T>
  static bool all_finite(const Value<T>& x) {
    return x.allFinite();
  }
  /// Re-projects onto SO(3) after many products (rounding drift).
  template <typename T>
  static Value<T> normalized(const Value<T>& x) {
    return so3::orthonormalize<T>(x);
  }
};

/// Euclidean space Rⁿ: ⊞ and ⊟ are + and −.
template <int N>
struct EuclideanManifold {
  static_assert(N > 0, "EuclideanManifold needs at least one dimension");
  static constexpr int kDof = N;
  template <typename T>
  using Value = Eigen::Matrix<T, N, 1>;
  template <typename T>
  using Tangent = Eigen::Matrix<T, N, 1>;

  template <typename T>
  static Value<T> identity() {
    return Value<T>::Zero();
  }
  template <typename T, typename Derived>
  static Value<T> plus(const Value<T>& x, const Eigen::MatrixBase<Derived>& delta) {
    return x + delta;
  }
  template <typename T>
  static Tangent<T> minus(const Value<T>& x, const Value<T>& y) {
    return x - y;
  }
  template <typename T>
  static Eigen::Matrix<T, N, N> d_minus_d_x(const Value<T>& /*x*/, const Value<T>& /*y*/) {
    return Eigen::Matrix<T, N, N>::Identity();
  }
  template <typename T>
  static bool all_finite(const Value<T>& x) {
    return x.allFinite();
  }
  template <typename T>
  static Value<T> normalized(const Value<T>& x) {
    return x;
  }
};

/// A named slot of a composite state: `struct p_G_I : Component<EuclideanManifold<3>> {};`.
/// The tag type is the name; `Manifold` says what the slot holds.
template <class ManifoldT>
struct Component {
  using Manifold = ManifoldT;
};

}  // namespace fire_livwo
