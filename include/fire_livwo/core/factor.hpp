#pragma once
/// @file The factor concept shared by every residual (point-to-plane, Doppler, photometric,
/// wheel NHC, position, ...). A factor is a plain value type:
///
///   struct MyFactor {
///     static constexpr int kResidualDim = 1;                        // rows of r
///     using Components = ComponentList<nav::R_G_I, nav::p_G_I>;     // what it touches, in order
///     // Analytic: whitened residual r = L·(h(x) − z) (LᵀL = R⁻¹) and its Jacobian over the
///     // touched components' tangents (right perturbation), columns in Components order.
///     // Returns false when the measurement is unusable at x (e.g. behind the camera).
///     template <class State>
///     bool linearize(const State& x, FactorResidual<MyFactor>& r,
///                    FactorJacobian<MyFactor>* J = nullptr) const;
///     // The same residual templated on the scalar (State::Scalar may be ceres::Jet), so tests
///     // compare the analytic Jacobian with autodiff (include/fire_livwo/testing/).
///     template <class State>
///     bool residual(const State& x, Eigen::Matrix<typename State::Scalar, kResidualDim, 1>& r)
///     const;
///   };
///
/// Residuals are whitened (unit information) as in Ceres cost functions, so the filter accumulates
/// Jᵀ J and Jᵀ r directly. No virtual call and no allocation per residual.

#include <fire_livwo/core/manifold_state.hpp>

#include <Eigen/Core>
#include <array>
#include <type_traits>
#include <utility>

namespace fire_livwo {

/// Whitened residual vector of factor F.
template <class F>
using FactorResidual = Eigen::Matrix<double, F::kResidualDim, 1>;
/// Jacobian of F's residual over the tangents of F::Components (right perturbation).
template <class F>
using FactorJacobian = Eigen::Matrix<double, F::kResidualDim, F::Components::kDof>;

namespace detail {

template <class F, class State, class = void>
struct is_factor_for : std::false_type {};
template <class F, class State>
struct is_factor_for<
    F, State,
    std::void_t<decltype(F::kResidualDim), typename F::Components,
                decltype(std::declval<const F&>().linearize(
                    std::declval<const State&>(), std::declval<FactorResidual<F>&>(),
                    std::declval<FactorJacobian<F>*>()))>> : std::true_type {};

template <class State, class List>
struct ComponentLayout;

/// Where the blocks of a factor's local Jacobian go in the state's tangent.
template <class State, class... Tags>
struct ComponentLayout<State, ComponentList<Tags...>> {
  static_assert((State::template has<Tags>() && ...),
                "a factor touches a component that this state does not have");
  static constexpr int kCount = static_cast<int>(sizeof...(Tags));
  static constexpr std::array<int, sizeof...(Tags)> kDof{Tags::Manifold::kDof...};
  static constexpr std::array<int, sizeof...(Tags)> kGlobal{State::template offset<Tags>()...};
  static constexpr std::array<int, sizeof...(Tags)> local_offsets() {
    std::array<int, sizeof...(Tags)> out{};
    int o = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i] = o;
      o += kDof[i];
    }
    return out;
  }
  static constexpr std::array<int, sizeof...(Tags)> kLocal = local_offsets();
  /// True when the touched components sit back to back in the state, in the same order: the
  /// scatter is then a single block copy.
  static constexpr bool contiguous() {
    for (std::size_t i = 1; i < kGlobal.size(); ++i) {
      if (kGlobal[i] != kGlobal[i - 1] + kDof[i - 1]) return false;
    }
    return true;
  }
};

}  // namespace detail

/// True when F satisfies the factor concept for states of type State.
template <class F, class State>
inline constexpr bool is_factor_v = detail::is_factor_for<F, State>::value;

}  // namespace fire_livwo
