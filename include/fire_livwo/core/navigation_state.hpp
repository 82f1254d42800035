#pragma once
/// @file The navigation state of the paper, eq. (2): x = [R_G_I, p_G_I, v_G, b_g, b_a, g_G], 18
/// DoF. Augmented states append components with ExtendState<NavState, ...> (see
/// manifold_state.hpp).
///
/// Convergence of the iterated update (convergence_scale()) is judged on the pose: R_G_I in rad
/// and p_G_I in m (scale 1). v_G, b_g, b_a and g_G are left out: the residuals of eq. (4) are
/// linear in them once the pose is fixed (v_G in eqs. (8) and (12), b_g through ω̂ = ω_m − b_g,
/// b_a and g_G only through the prior), so their Gauss–Newton step is exact as soon as the pose
/// step is, and their steps, driven by the pose through the prior correlations (δv ≈ δp/Δt),
/// would only add iterations. IteratedEskf::set_convergence_scale<nav::v_G>(1.0) puts the
/// velocity back in (m/s).

#include <fire_livwo/core/manifold_state.hpp>

namespace fire_livwo {
namespace nav {

/// Attitude: rotation mapping IMU-frame vectors into G.
struct R_G_I : Component<SO3Manifold> {
  static constexpr const char* kName = "R_G_I";
};
/// Position of the IMU origin in G [m].
struct p_G_I : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "p_G_I";
};
/// Velocity of the IMU origin in G [m/s].
struct v_G : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "v_G";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
/// Gyroscope bias [rad/s].
struct b_g : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "b_g";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
/// Accelerometer bias [m/s²].
struct b_a : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "b_a";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};
/// Gravity in G [m/s²] (≈ (0, 0, −9.81)).
struct g_G : Component<EuclideanManifold<3>> {
  static constexpr const char* kName = "g_G";
  static constexpr double kConvergenceScale = kNotInConvergenceTest;
};

}  // namespace nav

/// Navigation state templated on the scalar (double in the filter, Jet in autodiff tests).
template <typename T>
using NavStateT = ManifoldState<T, nav::R_G_I, nav::p_G_I, nav::v_G, nav::b_g, nav::b_a, nav::g_G>;
/// The 18-DoF navigation state of eq. (2).
using NavState = NavStateT<double>;

/// A pose-only state SO(3) × R³ (registration, pose graphs).
using PoseState = ManifoldState<double, nav::R_G_I, nav::p_G_I>;

}  // namespace fire_livwo
