#pragma once
/// @file GoogleTest assertions on top of jacobian_check.hpp:
///   EXPECT_TRUE(fire_livwo::testing::factor_jacobians_match(factor, state));
/// or, over the standard sweep of states (identity, near identity, seeded random):
///   EXPECT_TRUE(fire_livwo::testing::factor_jacobians_match_everywhere<State>(factor));

#include <fire_livwo/testing/jacobian_check.hpp>
#include <fire_livwo/testing/random_state.hpp>

#include <gtest/gtest.h>

#include <sstream>

namespace fire_livwo::testing {

/// Passes when the analytic Jacobian matches autodiff and central differences at x; the failure
/// message prints all three matrices.
template <class F, class State>
::testing::AssertionResult factor_jacobians_match(const F& f, const State& x,
                                                  const JacobianCheckOptions& o = JacobianCheckOptions{}) {
  const JacobianCheckResult<F> r = check_factor_jacobians(f, x, o);
  if (r.ok(o)) return ::testing::AssertionSuccess();
  std::ostringstream msg;
  msg << "usable=" << r.usable << " finite=" << r.finite << " residual_error=" << r.residual_error
      << " autodiff_error=" << r.autodiff_error << " (tol " << o.autodiff_tolerance << ")"
      << " numeric_error=" << r.numeric_error << " (tol " << o.numeric_tolerance << ")\n"
      << "residual:\n" << r.residual.transpose() << "\nanalytic:\n" << r.analytic
      << "\nautodiff:\n" << r.autodiff << "\nnumeric:\n" << r.numeric;
  return ::testing::AssertionFailure() << msg.str();
}

/// factor_jacobians_match() at every state of standard_test_states<State>(seed).
template <class State, class F>
::testing::AssertionResult factor_jacobians_match_everywhere(
    const F& f, unsigned seed = 42, const JacobianCheckOptions& o = JacobianCheckOptions{}) {
  const auto states = standard_test_states<State>(seed);
  for (std::size_t i = 0; i < states.size(); ++i) {
    ::testing::AssertionResult r = factor_jacobians_match(f, states[i], o);
    if (!r) return r << "\n(at test state #" << i << ")";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fire_livwo::testing
