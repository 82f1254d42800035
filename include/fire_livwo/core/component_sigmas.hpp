#pragma once
/// @file Per-component standard deviations over a state's tangent, set by component (tag or
/// name), and the block-diagonal initial covariance they describe:
///
///   using Aug = ExtendState<NavState, p_I_W, inv_exposure>;
///   ComponentSigmas<Aug> s0(1e-3);               // every DoF: 1e-3 in its unit
///   s0.set<p_I_W>(0.05).set("inv_exposure", 0.2);
///   IteratedEskf<Aug> filter(x0, initial_covariance(s0));   // P0 = diag(σ²)
///
/// The same type holds the random-walk densities of AugmentedProcessModel (σ_rw per component,
/// [unit/√s]). Values are one per DoF, in the component's tangent unit (rad for SO(3)).

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/core/manifold_state.hpp>

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace fire_livwo {

/// One standard deviation per tangent DoF of State, settable per component.
template <class State>
class ComponentSigmas {
 public:
  /// Tangent-sized vector of σ.
  using Tangent = Eigen::Matrix<double, State::kDof, 1>;
  /// Covariance over the tangent.
  using Covariance = Eigen::Matrix<double, State::kDof, State::kDof>;

  /// Every DoF at `sigma` (finite, ≥ 0; throws std::invalid_argument naming the value).
  explicit ComponentSigmas(double sigma = 0.0) {
    detail::require(valid(sigma), "ComponentSigmas", "all", sigma, "must be finite and >= 0");
    values_.setConstant(sigma);
  }

  /// Sets every DoF of component `Tag` to `sigma` (finite, ≥ 0; the exception names the
  /// component and the value).
  template <class Tag>
  ComponentSigmas& set(double sigma) {
    detail::require(valid(sigma), "ComponentSigmas", State::template name<Tag>().c_str(), sigma,
                    "must be finite and >= 0");
    values_.template segment<Tag::Manifold::kDof>(State::template offset<Tag>()).setConstant(sigma);
    return *this;
  }

  /// Sets component `Tag` per DoF (e.g. a lever arm known better along one axis).
  template <class Tag>
  ComponentSigmas& set(const Eigen::Matrix<double, Tag::Manifold::kDof, 1>& sigma) {
    for (int i = 0; i < sigma.size(); ++i) {
      detail::require(valid(sigma(i)), "ComponentSigmas", State::template name<Tag>().c_str(),
                      sigma(i), "must be finite and >= 0");
    }
    values_.template segment<Tag::Manifold::kDof>(State::template offset<Tag>()) = sigma;
    return *this;
  }

  /// Sets the component called `name` (its tag's kName, see ManifoldState::name()); throws
  /// std::invalid_argument for a name the state does not have or an invalid σ.
  ComponentSigmas& set(const std::string& name, double sigma) {
    const int i = State::index_of_name(name);
    detail::require(i >= 0, "ComponentSigmas", name.c_str(), sigma,
                    "no component of this state has that name");
    detail::require(valid(sigma), "ComponentSigmas", name.c_str(), sigma,
                    "must be finite and >= 0");
    const auto u = static_cast<std::size_t>(i);
    values_.segment(State::offsets()[u], State::dofs()[u]).setConstant(sigma);
    return *this;
  }

  /// σ of component `Tag`, one per DoF.
  template <class Tag>
  Eigen::Matrix<double, Tag::Manifold::kDof, 1> get() const {
    return values_.template segment<Tag::Manifold::kDof>(State::template offset<Tag>());
  }

  /// σ over the whole tangent.
  const Tangent& values() const { return values_; }

  /// diag(σ²).
  Covariance covariance() const { return values_.cwiseAbs2().asDiagonal(); }

 private:
  static bool valid(double s) { return std::isfinite(s) && s >= 0.0; }
  Tangent values_;
};

/// The block-diagonal initial covariance P0 = diag(σ²) of per-component σ. Every σ must be > 0
/// (the update inverts P; a component known exactly belongs outside the state): throws
/// std::invalid_argument naming the first component with σ = 0.
template <class State>
typename ComponentSigmas<State>::Covariance initial_covariance(
    const ComponentSigmas<State>& sigma) {
  const auto offsets = State::offsets();
  const auto dofs = State::dofs();
  for (std::size_t c = 0; c < offsets.size(); ++c) {
    const double smallest = sigma.values().segment(offsets[c], dofs[c]).minCoeff();
    detail::require(smallest > 0.0, "initial_covariance", State::names()[c].c_str(), smallest,
                    "every sigma must be > 0 (the filter update inverts P)");
  }
  return sigma.covariance();
}

}  // namespace fire_livwo
