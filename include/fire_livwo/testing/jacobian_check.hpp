#pragma once
/// @file Checks a factor's analytic Jacobian against Ceres Jet autodiff of its templated residual
/// and against central differences on the manifold: r(x ⊞ h·eᵢ) − r(x ⊞ −h·eᵢ) over 2h, with
/// eᵢ running over the tangents of the components the factor touches. Shipped so that users test
/// their own factors the same way (see gtest_helpers.hpp for the assertion).

#include <fire_livwo/core/factor.hpp>

#include <ceres/jet.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace fire_livwo::testing {

/// Step and tolerances of check_factor_jacobians() (relative Frobenius errors).
struct JacobianCheckOptions {
  double numeric_step = 1e-6;         ///< h of the central differences
  double autodiff_tolerance = 1e-9;   ///< ‖J − J_autodiff‖ / ‖J_autodiff‖
  double numeric_tolerance = 1e-6;    ///< ‖J − J_numeric‖ / ‖J_numeric‖
};

/// Everything the check computed, so a failing test can print it.
template <class F>
struct JacobianCheckResult {
  bool usable = false;                 ///< linearize() and residual() accepted the state
  bool finite = false;                 ///< residual and all three Jacobians are finite
  double residual_error = 0.0;         ///< |r_analytic − r_templated| (max abs)
  double autodiff_error = 0.0;         ///< relative error vs Ceres Jet autodiff
  double numeric_error = 0.0;          ///< relative error vs central differences
  FactorResidual<F> residual = FactorResidual<F>::Zero();
  FactorJacobian<F> analytic = FactorJacobian<F>::Zero();
  FactorJacobian<F> autodiff = FactorJacobian<F>::Zero();
  FactorJacobian<F> numeric = FactorJacobian<F>::Zero();

  /// True when everything is finite and within the tolerances.
  bool ok(const JacobianCheckOptions& o = JacobianCheckOptions{}) const {
    return usable && finite && residual_error <= 1e-9 * std::max(1.0, residual.cwiseAbs().maxCoeff()) &&
           autodiff_error <= o.autodiff_tolerance && numeric_error <= o.numeric_tolerance;
  }
};

namespace detail {
template <class M>
double relative_error(const M& a, const M& reference) {
  return (a - reference).norm() / std::max(reference.norm(), 1e-12);
}
}  // namespace detail

/// Runs the three evaluations of factor f at state x.
template <class F, class State>
JacobianCheckResult<F> check_factor_jacobians(const F& f, const State& x,
                                              const JacobianCheckOptions& o = JacobianCheckOptions{}) {
  using Layout = fire_livwo::detail::ComponentLayout<State, typename F::Components>;
  constexpr int K = F::Components::kDof;
  constexpr int M = F::kResidualDim;
  JacobianCheckResult<F> out;

  FactorJacobian<F> J;
  if (!f.linearize(x, out.residual, &J)) return out;
  out.analytic = J;

  // Ceres Jet autodiff: seed one dual part per touched tangent coordinate, at δ = 0.
  using Jet = ceres::Jet<double, K>;
  using JetState = typename State::template Rebind<Jet>;
  Eigen::Matrix<Jet, State::kDof, 1> delta;
  for (int i = 0; i < State::kDof; ++i) delta(i) = Jet(0.0);
  for (int a = 0; a < Layout::kCount; ++a) {
    for (int j = 0; j < Layout::kDof[a]; ++j) {
      delta(Layout::kGlobal[a] + j) = Jet(0.0, Layout::kLocal[a] + j);
    }
  }
  const JetState x_jet = x.template cast<Jet>().plus(delta);
  Eigen::Matrix<Jet, M, 1> r_jet;
  if (!f.residual(x_jet, r_jet)) return out;
  out.usable = true;
  FactorResidual<F> r_templated;
  for (int i = 0; i < M; ++i) {
    r_templated(i) = r_jet(i).a;
    for (int c = 0; c < K; ++c) out.autodiff(i, c) = r_jet(i).v(c);
  }

  // Central differences on the manifold.
  for (int a = 0; a < Layout::kCount; ++a) {
    for (int j = 0; j < Layout::kDof[a]; ++j) {
      typename State::Tangent d = State::Tangent::Zero();
      d(Layout::kGlobal[a] + j) = o.numeric_step;
      FactorResidual<F> rp, rm;
      const bool okp = f.linearize(x.plus(d), rp, nullptr);
      const bool okm = f.linearize(x.plus(-d), rm, nullptr);
      if (!okp || !okm) {
        out.usable = false;
        return out;
      }
      out.numeric.col(Layout::kLocal[a] + j) = (rp - rm) / (2.0 * o.numeric_step);
    }
  }

  out.finite = out.residual.allFinite() && out.analytic.allFinite() && out.autodiff.allFinite() &&
               out.numeric.allFinite();
  out.residual_error = (out.residual - r_templated).cwiseAbs().maxCoeff();
  out.autodiff_error = detail::relative_error(out.analytic, out.autodiff);
  out.numeric_error = detail::relative_error(out.analytic, out.numeric);
  return out;
}

}  // namespace fire_livwo::testing
