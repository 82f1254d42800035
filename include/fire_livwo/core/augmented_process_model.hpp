#pragma once
/// @file A process model for augmented states (ExtendState<NavState, p_I_W, inv_exposure, ...>):
/// the base components are propagated by the base model (the IMU kinematics of paper eq. (1),
/// ImuProcessModel), every extra component c follows a random walk
///   c' = c ⊞ w_c,   w_c ~ N(0, σ_rw,c² Δt),
/// so F is the base model's (identity on the extra rows, which the base model holds constant) and
///   Q = Q_base + diag(0, ..., σ_rw,c² Δt, ...).
/// σ_rw,c is a continuous-time density [unit/√s] (rad/√s for SO(3) components): the variance an
/// extra component gains in t seconds without measurements is σ_rw,c² t. A zero density keeps the
/// component constant (the old behaviour: a calibration that must never move).
///
///   AugmentedProcessModel<Aug> model(ImuProcessModel(noise),
///                                    ComponentSigmas<Aug>().set<p_I_W>(1e-3));
///   filter.predict(model, ImuInput::between(a, b), dt);     // or ImuPropagator::propagate_to
///   propagator.propagate_to(filter, model, t_end, &track);

#include <fire_livwo/core/component_sigmas.hpp>
#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/manifold_state.hpp>

#include <Eigen/Core>
#include <cstddef>

namespace fire_livwo {

/// Base model for State's base components plus a random walk on each extra component.
/// BaseModel must name the components it propagates (`using Components = ComponentList<...>`,
/// ImuProcessModel: the NavState components) and provide
/// `bool propagate(State&, const Input&, double dt, Covariance& F, Covariance& Q) const`.
template <class State, class BaseModel = ImuProcessModel>
class AugmentedProcessModel {
 public:
  /// Error-state transition / process noise over State's tangent.
  using Covariance = Eigen::Matrix<double, State::kDof, State::kDof>;
  /// Components propagated by the base model.
  using BaseComponents = typename BaseModel::Components;

  /// @param base         the model of the base components
  /// @param random_walk  σ_rw per extra component [unit/√s]. Entries of base components must be
  ///                     0 (their noise is the base model's); otherwise std::invalid_argument
  ///                     names the component and the value.
  explicit AugmentedProcessModel(
      const BaseModel& base = BaseModel{},
      const ComponentSigmas<State>& random_walk = ComponentSigmas<State>())
      : base_(base), random_walk_(random_walk) {
    constexpr auto in_base = State::template in_list<BaseComponents>();
    static_assert(count(in_base) == BaseComponents::kSize,
                  "the state lacks a component that the base model propagates");
    const auto offsets = State::offsets();
    const auto dofs = State::dofs();
    for (std::size_t c = 0; c < in_base.size(); ++c) {
      if (!in_base[c]) continue;
      const double largest = random_walk.values().segment(offsets[c], dofs[c]).maxCoeff();
      detail::require(largest == 0.0, "AugmentedProcessModel.random_walk",
                      State::names()[c].c_str(), largest,
                      "this component is propagated by the base model; set its noise there");
    }
    rate_ = random_walk.values().cwiseAbs2();
  }

  /// The base model.
  const BaseModel& base() const { return base_; }
  /// The random-walk densities σ_rw per DoF (0 on base components).
  const ComponentSigmas<State>& random_walk() const { return random_walk_; }

  /// Moves x over dt with input u: the base model's step, then Q += diag(σ_rw²)·Δt on the extra
  /// components. Returns false (x untouched) when the base model refuses the input.
  template <class Input>
  bool propagate(State& x, const Input& u, double dt, Covariance& F, Covariance& Q) const {
    if (!base_.propagate(x, u, dt, F, Q)) return false;
    Q.diagonal() += rate_ * dt;
    return true;
  }

  /// The base model's interval motion (what ImuPropagator records in the PoseTrack).
  template <class Input>
  auto motion(const State& x, const Input& u, double dt) const {
    return base_.motion(x, u, dt);
  }

 private:
  template <std::size_t N>
  static constexpr int count(const std::array<bool, N>& flags) {
    int n = 0;
    for (bool f : flags) n += f ? 1 : 0;
    return n;
  }

  BaseModel base_;
  ComponentSigmas<State> random_walk_;
  Eigen::Matrix<double, State::kDof, 1> rate_;  // σ_rw² per DoF [unit²/s]
};

}  // namespace fire_livwo
