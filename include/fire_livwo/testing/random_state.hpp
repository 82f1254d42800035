#pragma once
/// @file Seeded random states for tests: identity, near identity, and spread-out random states.

#include <Eigen/Core>
#include <random>
#include <vector>

namespace fire_livwo::testing {

/// Tangent vector with independent N(0, sigma²) entries from a seeded generator.
template <class State>
typename State::Tangent random_tangent(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  typename State::Tangent d;
  for (int i = 0; i < State::kDof; ++i) d(i) = n(rng);
  return d;
}

/// identity ⊞ N(0, sigma²): rotations of about sigma rad, vectors of about sigma units.
template <class State>
State random_state(std::mt19937& rng, double sigma = 1.0) {
  return State().plus(random_tangent<State>(rng, sigma));
}

/// The states every factor test sweeps: identity, near identity (1e-4) and `count` random ones
/// (σ = 1: rotations up to ~π), from a fixed seed.
template <class State>
std::vector<State> standard_test_states(unsigned seed = 42, int count = 8) {
  std::mt19937 rng(seed);
  std::vector<State> states;
  states.emplace_back();
  states.push_back(random_state<State>(rng, 1e-4));
  for (int i = 0; i < count; ++i) states.push_back(random_state<State>(rng, 1.0));
  return states;
}

}  // namespace fire_livwo::testing
