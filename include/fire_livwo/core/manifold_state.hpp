#pragma once
/// @file A compile-time composite state: a tuple of named manifold components with constexpr
/// tangent offsets, component-wise ⊞ / ⊟, and named access.
///
///   struct p_G_I : Component<EuclideanManifold<3>> { static constexpr const char* kName = "p_G_I";
///   }; using PoseState = ManifoldState<double, R_G_I, p_G_I>;      // 6 DoF x.get<p_G_I>() = ...;
///   PoseState::offset<p_G_I>() == 3; using Augmented = ExtendState<NavState, p_I_W, wheel_scale>;
///   // no edit of the core needed
///
/// The tangent vector is the concatenation of the component tangents in declaration order.

#include <fire_livwo/core/manifold.hpp>

#include <Eigen/Core>
#include <array>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

namespace fire_livwo {

/// An ordered list of component tags (used by factors to say which components they touch).
template <class... Tags>
struct ComponentList {
  static constexpr int kSize = static_cast<int>(sizeof...(Tags));
  static constexpr int kDof = (0 + ... + Tags::Manifold::kDof);
  /// True when `Tag` is in the list.
  template <class Tag>
  static constexpr bool contains() {
    return (std::is_same_v<Tag, Tags> || ...);
  }
};

namespace detail {

template <class Tag, class... Tags>
constexpr int index_of() {
  constexpr std::array<bool, sizeof...(Tags)> match{std::is_same_v<Tag, Tags>...};
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i]) return static_cast<int>(i);
  }
  return -1;
}

template <class Tag, class... Tags>
constexpr int offset_of() {
  constexpr std::array<bool, sizeof...(Tags)> match{std::is_same_v<Tag, Tags>...};
  constexpr std::array<int, sizeof...(Tags)> dofs{Tags::Manifold::kDof...};
  int offset = 0;
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i]) return offset;
    offset += dofs[i];
  }
  return -1;
}

template <class Tag, class = void>
struct has_name : std::false_type {};
template <class Tag>
struct has_name<Tag, std::void_t<decltype(Tag::kName)>> : std::true_type {};

template <class... Tags>
constexpr bool all_distinct() {
  constexpr std::size_t n = sizeof...(Tags);
  if constexpr (n == 0) {
    return true;
  } else {
    constexpr std::array<int, n> first{index_of<Tags, Tags...>()...};
    for (std::size_t i = 0; i < n; ++i) {
      if (first[i] != static_cast<int>(i)) return false;
    }
    return true;
  }
}

}  // namespace detail

/// Composite manifold state over the component tags `Tags...`, values of scalar type `ScalarT`
/// (double in the filter, ceres::Jet in autodiff tests).
template <typename ScalarT, class... Tags>
class ManifoldState {
  static_assert(sizeof...(Tags) > 0, "a state needs at least one component");
  static_assert(detail::all_distinct<Tags...>(), "each component tag may appear only once");

 public:
  using Scalar = ScalarT;
  using Components = ComponentList<Tags...>;
  static constexpr int kNumComponents = static_cast<int>(sizeof...(Tags));
  static constexpr int kDof = (0 + ... + Tags::Manifold::kDof);
  using Tangent = Eigen::Matrix<Scalar, kDof, 1>;
  using Covariance = Eigen::Matrix<Scalar, kDof, kDof>;
  template <typename T>
  using Rebind = ManifoldState<T, Tags...>;

  /// True when `Tag` is one of the components.
  template <class Tag>
  static constexpr bool has() {
    return (std::is_same_v<Tag, Tags> || ...);
  }
  /// Position of `Tag` in the component list.
  template <class Tag>
  static constexpr int index() {
    static_assert(has<Tag>(), "component is not part of this state");
    return detail::index_of<Tag, Tags...>();
  }
  /// Offset of `Tag`'s block in the tangent vector (and in the covariance).
  template <class Tag>
  static constexpr int offset() {
    static_assert(has<Tag>(), "component is not part of this state");
    return detail::offset_of<Tag, Tags...>();
  }
  /// Degrees of freedom of `Tag`.
  template <class Tag>
  static constexpr int dof() {
    return Tag::Manifold::kDof;
  }
  /// Tangent offsets of the components, in order.
  static constexpr std::array<int, kNumComponents> offsets() {
    return {detail::offset_of<Tags, Tags...>()...};
  }
  /// Degrees of freedom of the components, in order.
  static constexpr std::array<int, kNumComponents> dofs() { return {Tags::Manifold::kDof...}; }
  /// For each component, whether `List` (a ComponentList) contains it.
  template <class List>
  static constexpr std::array<bool, kNumComponents> in_list() {
    return {List::template contains<Tags>()...};
  }

  /// Name of `Tag` for messages and configuration: its `kName`, else "component<index>".
  template <class Tag>
  static std::string name() {
    if constexpr (detail::has_name<Tag>::value) {
      return Tag::kName;
    } else {
      return "component" + std::to_string(index<Tag>());
    }
  }
  /// Names of the components, in order.
  static std::array<std::string, kNumComponents> names() { return {name<Tags>()...}; }
  /// Index of the component called `n` (see name()), or −1.
  static int index_of_name(const std::string& n) {
    const auto all = names();
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i] == n) return static_cast<int>(i);
    }
    return -1;
  }

  /// Per-DoF convergence scales (convergence_scale<Tag>() repeated over each component's DoF).
  static Eigen::Matrix<double, kDof, 1> convergence_scales() {
    Eigen::Matrix<double, kDof, 1> s;
    ((s.template segment<Tags::Manifold::kDof>(offset<Tags>())
          .setConstant(convergence_scale<Tags>())),
     ...);
    return s;
  }

  /// Every component at its identity (zero vectors, identity rotation).
  ManifoldState() : values_(Tags::Manifold::template identity<Scalar>()...) {}

  /// Named access to a component's value.
  template <class Tag>
  auto& get() {
    return std::get<index<Tag>()>(values_);
  }
  /// Named access to a component's value.
  template <class Tag>
  const auto& get() const {
    return std::get<index<Tag>()>(values_);
  }

  /// x ⊞ δ, component-wise.
  template <class Derived>
  ManifoldState plus(const Eigen::MatrixBase<Derived>& delta) const {
    static_assert(Derived::RowsAtCompileTime == kDof && Derived::ColsAtCompileTime == 1,
                  "delta must be a kDof vector");
    ManifoldState out;
    plus_impl(delta, out, std::index_sequence_for<Tags...>{});
    return out;
  }

  /// x ⊟ y, component-wise, so that y.plus(x.minus(y)) == x.
  Tangent minus(const ManifoldState& y) const {
    Tangent d;
    minus_impl(y, d, std::index_sequence_for<Tags...>{});
    return d;
  }

  /// ∂((x ⊞ δ) ⊟ y)/∂δ at δ = 0: block-diagonal (J_r⁻¹ for SO(3) blocks, I for vectors).
  Covariance d_minus_d_x(const ManifoldState& y) const {
    Covariance J = Covariance::Zero();
    d_minus_impl(y, J, std::index_sequence_for<Tags...>{});
    return J;
  }

  /// Covariance transport to x ⊞ δ: J = ∂((x ⊞ (δ + ε)) ⊟ (x ⊞ δ))/∂ε at ε = 0, block-diagonal
  /// (J_r(δθ) for SO(3) blocks, I for vectors). An error e ~ N(δ, P) in the tangent at x is,
  /// to first order, N(0, J P Jᵀ) in the tangent at x ⊞ δ.
  Covariance transport_jacobian(const Tangent& delta) const {
    Covariance J = Covariance::Zero();
    transport_impl(delta, J, std::index_sequence_for<Tags...>{});
    return J;
  }

  /// P ← J P Jᵀ with J = transport_jacobian(delta), touching only the blocks whose transport is
  /// not the identity (O(k·kDof) per SO(3) block instead of two dense products).
  template <class Derived>
  void transport_covariance(const Tangent& delta, Eigen::MatrixBase<Derived>& P) const {
    static_assert(Derived::RowsAtCompileTime == kDof && Derived::ColsAtCompileTime == kDof,
                  "P must be kDof x kDof");
    transport_cov_impl(delta, P, std::index_sequence_for<Tags...>{});
  }

  /// M ← Aᵀ M A with A = d_minus_d_x(y), block-diagonal: only the blocks of components that are
  /// not vector spaces are touched (the filter's prior information Aᵀ P̂⁻¹ A at O(kDof) cost per
  /// SO(3) block instead of two dense products).
  template <class Derived>
  void d_minus_congruence(const ManifoldState& y, Eigen::MatrixBase<Derived>& M) const {
    static_assert(Derived::RowsAtCompileTime == kDof && Derived::ColsAtCompileTime == kDof,
                  "M must be kDof x kDof");
    d_minus_congruence_impl(y, M, std::index_sequence_for<Tags...>{});
  }
  /// v ← Aᵀ v with A = d_minus_d_x(y) (vector-space blocks untouched).
  template <class Derived>
  void d_minus_transpose_times(const ManifoldState& y, Eigen::MatrixBase<Derived>& v) const {
    static_assert(Derived::RowsAtCompileTime == kDof && Derived::ColsAtCompileTime == 1,
                  "v must be a kDof vector");
    d_minus_transpose_impl(y, v, std::index_sequence_for<Tags...>{});
  }

  /// The same state with another scalar type (e.g. to seed ceres::Jet).
  template <typename T>
  Rebind<T> cast() const {
    Rebind<T> out;
    cast_impl(out, std::index_sequence_for<Tags...>{});
    return out;
  }

  /// True when no component holds NaN or Inf.
  bool all_finite() const { return all_finite_impl(std::index_sequence_for<Tags...>{}); }

  /// Re-projects manifold components (e.g. rotations) that drifted by rounding.
  void normalize() { normalize_impl(std::index_sequence_for<Tags...>{}); }

 private:
  template <class Derived, std::size_t... I>
  void plus_impl(const Eigen::MatrixBase<Derived>& delta, ManifoldState& out,
                 std::index_sequence<I...>) const {
    ((std::get<I>(out.values_) = Tags::Manifold::template plus<Scalar>(
          std::get<I>(values_), delta.template segment<Tags::Manifold::kDof>(offset<Tags>()))),
     ...);
  }
  template <std::size_t... I>
  void minus_impl(const ManifoldState& y, Tangent& d, std::index_sequence<I...>) const {
    ((d.template segment<Tags::Manifold::kDof>(offset<Tags>()) =
          Tags::Manifold::template minus<Scalar>(std::get<I>(values_), std::get<I>(y.values_))),
     ...);
  }
  template <std::size_t... I>
  void d_minus_impl(const ManifoldState& y, Covariance& J, std::index_sequence<I...>) const {
    ((J.template block<Tags::Manifold::kDof, Tags::Manifold::kDof>(offset<Tags>(), offset<Tags>()) =
          Tags::Manifold::template d_minus_d_x<Scalar>(std::get<I>(values_),
                                                       std::get<I>(y.values_))),
     ...);
  }
  template <std::size_t... I>
  void transport_impl(const Tangent& delta, Covariance& J, std::index_sequence<I...>) const {
    ((J.template block<Tags::Manifold::kDof, Tags::Manifold::kDof>(offset<Tags>(), offset<Tags>()) =
          Tags::Manifold::template transport<Scalar>(
              std::get<I>(values_), delta.template segment<Tags::Manifold::kDof>(offset<Tags>()))),
     ...);
  }
  template <class Derived, std::size_t... I>
  void transport_cov_impl(const Tangent& delta, Eigen::MatrixBase<Derived>& P,
                          std::index_sequence<I...>) const {
    (transport_block<Tags, I>(delta, P), ...);
  }
  template <class Tag, std::size_t I, class Derived>
  void transport_block(const Tangent& delta, Eigen::MatrixBase<Derived>& P) const {
    using M = typename Tag::Manifold;
    if constexpr (!detail::is_vector_space<M>::value) {
      constexpr int o = offset<Tag>();
      const Eigen::Matrix<Scalar, M::kDof, M::kDof> J =
          M::template transport<Scalar>(std::get<I>(values_), delta.template segment<M::kDof>(o));
      P.template middleRows<M::kDof>(o) = (J * P.template middleRows<M::kDof>(o)).eval();
      P.template middleCols<M::kDof>(o) =
          (P.template middleCols<M::kDof>(o) * J.transpose()).eval();
    }
  }
  template <class Derived, std::size_t... I>
  void d_minus_congruence_impl(const ManifoldState& y, Eigen::MatrixBase<Derived>& M,
                               std::index_sequence<I...>) const {
    (d_minus_congruence_block<Tags, I>(y, M), ...);
  }
  template <class Tag, std::size_t I, class Derived>
  void d_minus_congruence_block(const ManifoldState& y, Eigen::MatrixBase<Derived>& M) const {
    using Mf = typename Tag::Manifold;
    if constexpr (!detail::is_vector_space<Mf>::value) {
      constexpr int o = offset<Tag>();
      const Eigen::Matrix<Scalar, Mf::kDof, Mf::kDof> A =
          Mf::template d_minus_d_x<Scalar>(std::get<I>(values_), std::get<I>(y.values_));
      M.template middleRows<Mf::kDof>(o) =
          (A.transpose() * M.template middleRows<Mf::kDof>(o)).eval();
      M.template middleCols<Mf::kDof>(o) = (M.template middleCols<Mf::kDof>(o) * A).eval();
    }
  }
  template <class Derived, std::size_t... I>
  void d_minus_transpose_impl(const ManifoldState& y, Eigen::MatrixBase<Derived>& v,
                              std::index_sequence<I...>) const {
    (d_minus_transpose_block<Tags, I>(y, v), ...);
  }
  template <class Tag, std::size_t I, class Derived>
  void d_minus_transpose_block(const ManifoldState& y, Eigen::MatrixBase<Derived>& v) const {
    using Mf = typename Tag::Manifold;
    if constexpr (!detail::is_vector_space<Mf>::value) {
      constexpr int o = offset<Tag>();
      const Eigen::Matrix<Scalar, Mf::kDof, Mf::kDof> A =
          Mf::template d_minus_d_x<Scalar>(std::get<I>(values_), std::get<I>(y.values_));
      v.template segment<Mf::kDof>(o) = (A.transpose() * v.template segment<Mf::kDof>(o)).eval();
    }
  }
  template <typename T, std::size_t... I>
  void cast_impl(Rebind<T>& out, std::index_sequence<I...>) const {
    ((out.template get<Tags>() = std::get<I>(values_).template cast<T>()), ...);
  }
  template <std::size_t... I>
  bool all_finite_impl(std::index_sequence<I...>) const {
    return (Tags::Manifold::template all_finite<Scalar>(std::get<I>(values_)) && ...);
  }
  template <std::size_t... I>
  void normalize_impl(std::index_sequence<I...>) {
    ((std::get<I>(values_) = Tags::Manifold::template normalized<Scalar>(std::get<I>(values_))),
     ...);
  }

  std::tuple<typename Tags::Manifold::template Value<Scalar>...> values_;
};

namespace detail {
template <class State, class... More>
struct ExtendStateImpl;
template <typename S, class... A, class... B>
struct ExtendStateImpl<ManifoldState<S, A...>, B...> {
  using type = ManifoldState<S, A..., B...>;
};
}  // namespace detail

/// `State` with the components `More...` appended (augmented states: lever arm, exposure, ...).
template <class State, class... More>
using ExtendState = typename detail::ExtendStateImpl<State, More...>::type;

}  // namespace fire_livwo
