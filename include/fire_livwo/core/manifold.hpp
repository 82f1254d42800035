#pragma once
/// @file The manifolds a state component can live on. Each one is a stateless traits type with
/// its degrees of freedom, a value type templated on the scalar, and ⊞ / ⊟:
///   plus(x, δ)    = x ⊞ δ
///   minus(x, y)   = x ⊟ y, so that y ⊞ (x ⊟ y) = x
///   d_minus_d_x   = ∂((x ⊞ δ) ⊟ y)/∂δ at δ = 0 (used by the filter's prior term on the manifold)
///   transport     = ∂((x ⊞ (δ + ε)) ⊟ (x ⊞ δ))/∂ε at ε = 0: how error coordinates at x map to
///                   error coordinates at x ⊞ δ (the filter moves its posterior covariance to the
///                   final iterate with it: P ← J P Jᵀ)
///   kVectorSpace (optional) = true when ⊞ is + (d_minus_d_x and transport are identities), so
///                   the filter can skip those blocks
/// Add a manifold by writing one more such type; the composite state needs no change.

#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <limits>
#include <type_traits>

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
  /// Log(Exp(δ)ᵀ·Exp(δ + ε)) ≈ J_r(δ)·ε, whatever x.
  template <typename T, typename Derived>
  static Mat3<T> transport(const Value<T>& /*x*/, const Eigen::MatrixBase<Derived>& delta) {
    return so3::right_jacobian(delta);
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
  static constexpr bool kVectorSpace = true;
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
  template <typename T, typename Derived>
  static Eigen::Matrix<T, N, N> transport(const Value<T>& /*x*/,
                                          const Eigen::MatrixBase<Derived>& /*delta*/) {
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
/// The tag type is the name; `Manifold` says what the slot holds. Optional members of the tag:
///   static constexpr const char* kName = "p_G_I";   // messages and configuration keys
///   static constexpr double kConvergenceScale = 1.0; // see convergence_scale()
template <class ManifoldT>
struct Component {
  using Manifold = ManifoldT;
};

/// kConvergenceScale of a component that never holds the iterated update back.
inline constexpr double kNotInConvergenceTest = std::numeric_limits<double>::infinity();

namespace detail {
template <class Tag, class = void>
struct has_convergence_scale : std::false_type {};
template <class Tag>
struct has_convergence_scale<Tag, std::void_t<decltype(Tag::kConvergenceScale)>> : std::true_type {
};
template <class M, class = void>
struct is_vector_space : std::false_type {};
template <class M>
struct is_vector_space<M, std::void_t<decltype(M::kVectorSpace)>>
    : std::bool_constant<M::kVectorSpace> {};
}  // namespace detail

/// The step of component `Tag`, in its own tangent unit, that the iterated update's convergence
/// threshold is measured in: the update has converged when |δ_i| / scale < threshold for every
/// DoF i of every component (IeskfOptions::convergence_threshold). `Tag::kConvergenceScale` when
/// the tag declares it (kNotInConvergenceTest leaves the component out), else 1: rad for SO(3),
/// the component's unit for vectors — so an augmented component (lever arm [m], inverse
/// exposure, wheel scale [–]) takes part with the threshold in its own unit without any edit.
template <class Tag>
constexpr double convergence_scale() {
  if constexpr (detail::has_convergence_scale<Tag>::value) {
    return Tag::kConvergenceScale;
  } else {
    return 1.0;
  }
}

}  // namespace fire_livwo
