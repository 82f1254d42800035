#pragma once
/// @file The iterated error-state Kalman filter, templated on the manifold state.
///
/// predict(): x ← f(x, u, Δt) with the model's Jacobians, P ← F P Fᵀ + Q (paper eq. (1)).
/// update(): Gauss–Newton on the MAP problem of paper eq. (4),
///   min_δ ‖(x_j ⊞ δ) ⊟ x̂‖²_P̂ + Σ ‖r_i(x_j ⊞ δ)‖²,
/// solved in information form around the current iterate x_j:
///   (Σ JᵢᵀJᵢ + Aᵀ P̂⁻¹ A) δ = −(Σ Jᵢᵀ rᵢ + Aᵀ P̂⁻¹ (x_j ⊟ x̂)),   A = ∂((x_j ⊞ δ) ⊟ x̂)/∂δ,
/// which is the prior term handled on the manifold across iterations (FAST-LIO2's J⁻¹ P J⁻ᵀ).
/// The system is kDof×kDof whatever the number of residuals.
///
/// Convergence: the step δ is compared per component, in each component's own unit scaled by
/// convergence_scale<Tag>() (manifold.hpp): converged when max_i |δ_i|/s_i < threshold. For
/// NavState that is |δθ| [rad] and |δp| [m] (navigation_state.hpp); augmented components take part
/// in their own unit unless their tag says otherwise.
///
/// Posterior covariance: the inverse N⁻¹ of the normal matrix at the last linearization point x_j
/// is the covariance of the error in the tangent at x_j, whose mean is the last step δ. The
/// estimate is x_j ⊞ δ, so the covariance is moved to that tangent (IKFoM does the same):
///   P⁺ = J N⁻¹ Jᵀ,   J = ∂((x_j ⊞ (δ + ε)) ⊟ (x_j ⊞ δ))/∂ε = blockdiag(J_r(δθ), I, ...).

#include <fire_livwo/core/covariance.hpp>
#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/core/information_accumulator.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace fire_livwo {

/// Options of the iterated update (aggregate: `IeskfOptions{4, 1e-3}`).
struct IeskfOptions {
  int max_iterations = 5;  ///< cap on linearizations per update
  /// Converged when every component's step, divided by its convergence scale, is below this:
  /// for NavState |δθ| < threshold [rad] and |δp| < threshold [m] (FAST-LIO2 uses 1e-3); see
  /// convergence_scale() for augmented components.
  double convergence_threshold = 1e-4;

  /// Throws std::invalid_argument naming the key and the value when an option is impossible.
  void validate() const {
    if (max_iterations < 1) {
      throw std::invalid_argument("IeskfOptions.max_iterations must be >= 1, got " +
                                  std::to_string(max_iterations));
    }
    if (!(convergence_threshold > 0.0) || !std::isfinite(convergence_threshold)) {
      throw std::invalid_argument("IeskfOptions.convergence_threshold must be > 0, got " +
                                  std::to_string(convergence_threshold));
    }
  }
};

/// Why a prediction was not applied.
enum class PredictStatus {
  kApplied,          ///< state and covariance propagated
  kNonPositiveDt,    ///< Δt ≤ 0 or not finite (e.g. a time stamp that went backwards)
  kRejectedInput,    ///< the model refused the input (non-finite sample)
  kNonFiniteResult,  ///< propagation produced NaN/Inf; state kept as it was
};

/// Outcome of IteratedEskf::predict().
struct PredictResult {
  PredictStatus status = PredictStatus::kApplied;  ///< what happened
  CovarianceHealth covariance;                     ///< what the covariance repair found
  /// True when the state was propagated.
  bool applied() const { return status == PredictStatus::kApplied; }
};

/// Outcome of IteratedEskf::update().
template <int Dof>
struct UpdateResult {
  bool updated = false;         ///< the state changed (at least one residual was used)
  bool converged = false;       ///< the last step was below the convergence threshold
  int iterations = 0;           ///< linearizations performed
  double initial_cost = 0.0;    ///< χ² of measurements + prior at the predicted state
  double final_cost = 0.0;      ///< χ² at the last linearization point
  AccumulationCounts counts;    ///< what the last iteration used and skipped
  bool solver_failed = false;   ///< the normal equations were singular/non-finite; state restored
  CovarianceHealth covariance;  ///< what the posterior covariance repair found
  /// max_i |δ_i| / s_i of the last step (the quantity compared with convergence_threshold).
  double last_step = 0.0;
  /// Measurement information HᵀR⁻¹H at the final linearization (input of the degeneracy
  /// detectors: its rotation and translation blocks are the paper's H_rr and H_pp).
  Eigen::Matrix<double, Dof, Dof> information = Eigen::Matrix<double, Dof, Dof>::Zero();
};

namespace detail {
template <class M, class State, class = void>
struct is_measurement_model : std::false_type {};
template <class M, class State>
struct is_measurement_model<
    M, State,
    std::void_t<decltype(std::declval<M&>().accumulate(
        std::declval<const State&>(), 0, std::declval<InformationAccumulator<State>&>()))>>
    : std::true_type {};

template <class R, class = void>
struct is_range : std::false_type {};
template <class R>
struct is_range<R, std::void_t<decltype(std::begin(std::declval<const R&>())),
                               decltype(std::end(std::declval<const R&>()))>> : std::true_type {};
}  // namespace detail

/// Iterated error-state Kalman filter over a ManifoldState.
template <class State>
class IteratedEskf {
 public:
  static constexpr int kDof = State::kDof;
  using Covariance = Eigen::Matrix<double, kDof, kDof>;
  using Tangent = Eigen::Matrix<double, kDof, 1>;
  using Result = UpdateResult<kDof>;

  /// Starts from x0 with covariance P0. Throws std::invalid_argument when x0 or P0 holds NaN/Inf
  /// or P0 is not a covariance that can be repaired.
  IteratedEskf(const State& x0, const Covariance& P0)
      : scales_(State::convergence_scales()), inv_scales_(scales_.cwiseInverse()) {
    reset(x0, P0);
  }

  /// Overrides the convergence scale of component `Tag` (default convergence_scale<Tag>()): the
  /// step in Tag's unit that counts as 1 in the convergence test, e.g.
  /// `set_convergence_scale<nav::v_G>(1.0)` to also wait for the velocity [m/s];
  /// kNotInConvergenceTest leaves the component out. Throws std::invalid_argument naming the
  /// component unless scale > 0 (+inf allowed).
  template <class Tag>
  void set_convergence_scale(double scale) {
    detail::require(scale > 0.0, "IteratedEskf.convergence_scale",
                    State::template name<Tag>().c_str(), scale,
                    "must be > 0 (use kNotInConvergenceTest to leave a component out)");
    constexpr int o = State::template offset<Tag>();
    constexpr int n = Tag::Manifold::kDof;
    scales_.template segment<n>(o).setConstant(scale);
    inv_scales_.template segment<n>(o).setConstant(1.0 / scale);
  }
  /// Per-DoF convergence scales in use.
  const Tangent& convergence_scales() const { return scales_; }

  /// Replaces state and covariance (same checks as the constructor).
  void reset(const State& x0, const Covariance& P0) {
    if (!x0.all_finite()) throw std::invalid_argument("IteratedEskf: initial state is not finite");
    Covariance P = P0;
    const CovarianceHealth h = repair_covariance(P);
    if (h.non_finite) throw std::invalid_argument("IteratedEskf: initial covariance is not finite");
    x_ = x0;
    P_ = P;
  }

  /// Current estimate.
  const State& state() const { return x_; }
  /// Current error-state covariance (tangent at state()).
  const Covariance& covariance() const { return P_; }

  /// Propagates with a process model: `bool model.propagate(State& x, const Input& u, double dt,
  /// Covariance& F, Covariance& Q)` moves x and fills the error-state transition F and the
  /// discrete process noise Q. Bad Δt or input leaves the filter untouched and says why.
  template <class Model, class Input>
  PredictResult predict(const Model& model, const Input& u, double dt) {
    PredictResult result;
    if (!(dt > 0.0) || !std::isfinite(dt)) {
      result.status = PredictStatus::kNonPositiveDt;
      return result;
    }
    State x = x_;
    Covariance F, Q;
    if (!model.propagate(x, u, dt, F, Q)) {
      result.status = PredictStatus::kRejectedInput;
      return result;
    }
    Covariance P = F * P_ * F.transpose() + Q;
    result.covariance = repair_covariance(P);
    if (!x.all_finite() || result.covariance.non_finite) {
      result.status = PredictStatus::kNonFiniteResult;
      return result;
    }
    x_ = x;
    P_ = P;
    return result;
  }

  /// Iterated update over any mix of measurements, each one of
  ///  - a measurement model: `void accumulate(const State& x, int iteration,
  ///    InformationAccumulator<State>& acc)`, called at every iteration (re-association happens
  ///    there, e.g. nearest-plane search at the current iterate);
  ///  - a range of factors of one type (std::vector<F>, span, ...);
  ///  - a single factor.
  template <class... Measurements>
  Result update(const IeskfOptions& options, Measurements&&... measurements) {
    options.validate();
    Result result;
    const State x_prior = x_;
    Eigen::LDLT<Covariance> prior_ldlt(P_);
    const Covariance P_prior_inv = prior_ldlt.solve(Covariance::Identity());
    if (prior_ldlt.info() != Eigen::Success || !P_prior_inv.allFinite()) {
      result.solver_failed = true;
      return result;
    }

    State x = x_prior;
    State x_lin = x_prior;  // linearization point of `normal`
    Tangent delta = Tangent::Zero();
    Covariance normal = Covariance::Zero();
    for (int it = 0; it < options.max_iterations; ++it) {
      acc_.reset();
      (accumulate_one(std::forward<Measurements>(measurements), x, it), ...);
      if (it == 0 && acc_.counts().residual_rows == 0) {
        result.counts = acc_.counts();
        return result;  // nothing usable: no update, state and covariance untouched
      }
      // Prior term with A = ∂((x ⊞ δ) ⊟ x̂)/∂δ block-diagonal: Aᵀ P̂⁻¹ A and Aᵀ P̂⁻¹ d, applied
      // blockwise (identity on vector components).
      const Tangent d = x.minus(x_prior);
      Tangent prior_grad = P_prior_inv * d;
      const double cost = acc_.cost() + d.dot(prior_grad);
      normal = P_prior_inv;
      x.d_minus_congruence(x_prior, normal);
      x.d_minus_transpose_times(x_prior, prior_grad);
      normal += acc_.information();
      const Tangent rhs = -(acc_.gradient() + prior_grad);
      if (it == 0) result.initial_cost = cost;
      result.final_cost = cost;
      result.iterations = it + 1;
      result.counts = acc_.counts();
      result.information = acc_.information();

      Eigen::LDLT<Covariance> ldlt(normal);
      delta = ldlt.solve(rhs);
      if (ldlt.info() != Eigen::Success || !delta.allFinite()) {
        result.solver_failed = true;
        return result;  // state and covariance untouched
      }
      x_lin = x;
      x = x_lin.plus(delta);
      // Per-component test in each component's unit (excluded components have 1/s = 0).
      result.last_step = delta.cwiseAbs().cwiseProduct(inv_scales_).maxCoeff();
      if (result.last_step < options.convergence_threshold) {
        result.converged = true;
        break;
      }
    }
    x.normalize();
    Covariance P = Eigen::LDLT<Covariance>(normal).solve(Covariance::Identity());
    x_lin.transport_covariance(delta, P);  // N⁻¹ lives at x_lin; the estimate is x_lin ⊞ δ
    result.covariance = repair_covariance(P);
    if (!x.all_finite() || result.covariance.non_finite) {
      result.solver_failed = true;
      return result;
    }
    x_ = x;
    P_ = P;
    result.updated = true;
    return result;
  }

 private:
  template <class M>
  void accumulate_one(M&& m, const State& x, int iteration) {
    using D = std::decay_t<M>;
    if constexpr (detail::is_measurement_model<D, State>::value) {
      m.accumulate(x, iteration, acc_);
    } else if constexpr (is_factor_v<D, State>) {
      acc_.add(m, x);
    } else if constexpr (detail::is_range<D>::value) {
      acc_.add_all(m, x);
    } else {
      static_assert(sizeof(D) == 0,
                    "update() takes measurement models, factors or ranges of factors");
    }
  }

  Tangent scales_;      // convergence scale per DoF
  Tangent inv_scales_;  // 1 / scales_ (0 for components left out)
  State x_;
  Covariance P_;
  InformationAccumulator<State> acc_;
};

}  // namespace fire_livwo
