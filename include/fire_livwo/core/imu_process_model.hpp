#pragma once
/// @file The IMU process model (paper eq. (1), FAST-LIO2's kinematics) for any state that holds
/// the navigation components of eq. (2). Components outside the navigation set are constant
/// (identity rows in F, no process noise).
///
/// The input is the pair of samples bounding the interval. With ω̄ = ½(ω₀ + ω₁) − b_g,
/// fᵢ = aᵢ − b_a and E = Exp(ω̄ Δt):
///   R' = R·E
///   ā  = ½(R f₀ + R' f₁) + g        (trapezoid on the world acceleration)
///   v' = v + ā Δt,   p' = p + v Δt + ½ ā Δt²,   b_g, b_a, g constant.
/// FAST-LIO2 instead rotates the mean specific force with R only, which leaves a first-order
/// error ½(ω × f)Δt (≈ 7 mm/s² at 0.3 rad/s and 200 Hz); the trapezoid is second order.
/// Error state (right perturbation R = R̂·Exp(δθ)), with ∂ā/∂δθ = −½(R[f₀]× + R'[f₁]×Eᵀ),
/// ∂ā/∂δb_g = ½R'[f₁]×J_r(ω̄Δt)Δt, ∂ā/∂δb_a = −½(R + R'):
///   δθ' = Eᵀ δθ − J_r(ω̄Δt) Δt (δb_g + n_g)
///   δv' = δv + Δt (∂ā/∂δθ δθ + ∂ā/∂δb_g (δb_g + n_g) + ∂ā/∂δb_a (δb_a + n_a) + δg)
///   δp' = δp + Δt δv + ½Δt² (same bracket)
///   δb' = δb + Δt n_b
/// The noises are continuous-time white with densities σ (ImuNoise): a held sample of white
/// noise has variance σ²/Δt, a random walk accumulates σ²Δt.

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>

namespace fire_livwo {

/// IMU input over one propagation interval: the samples at its start and its end.
struct ImuInput {
  Eigen::Vector3d gyro0 = Eigen::Vector3d::Zero();  ///< ω_m at the start [rad/s]
  Eigen::Vector3d acc0 = Eigen::Vector3d::Zero();   ///< a_m at the start [m/s²]
  Eigen::Vector3d gyro1 = Eigen::Vector3d::Zero();  ///< ω_m at the end [rad/s]
  Eigen::Vector3d acc1 = Eigen::Vector3d::Zero();   ///< a_m at the end [m/s²]

  /// The same reading at both ends (zero-order hold).
  static ImuInput held(const Eigen::Vector3d& gyro, const Eigen::Vector3d& acc) {
    return ImuInput{gyro, acc, gyro, acc};
  }
  /// The interval between two samples.
  static ImuInput between(const ImuSample& a, const ImuSample& b) {
    return ImuInput{a.gyro, a.acc, b.gyro, b.acc};
  }
  /// True when every reading is finite.
  bool all_finite() const {
    return gyro0.allFinite() && acc0.allFinite() && gyro1.allFinite() && acc1.allFinite();
  }
};

/// Motion over one interval as the model integrates it: rotation rate and world acceleration,
/// both constant over the interval (what PoseTrack stores for undistortion).
struct ImuIntervalMotion {
  Vec3d omega_I = Vec3d::Zero();  ///< ω̄ = ½(ω₀ + ω₁) − b_g [rad/s]
  Vec3d acc_G = Vec3d::Zero();    ///< ā [m/s²]
};

/// The IMU kinematic model as a process model for IteratedEskf::predict().
class ImuProcessModel {
 public:
  /// The components this model propagates; any other component of the state is held constant
  /// (identity rows in F, no noise; AugmentedProcessModel adds random walks to them).
  using Components = NavState::Components;

  /// Noise densities of the IMU (see ImuNoise for units).
  explicit ImuProcessModel(const ImuNoise& noise = ImuNoise{}) : noise_(noise) {}

  /// The noise figures in use.
  const ImuNoise& noise() const { return noise_; }

  /// The motion the model integrates over dt from state x with input u.
  template <class State>
  static ImuIntervalMotion motion(const State& x, const ImuInput& u, double dt) {
    const Mat3d& R = x.template get<nav::R_G_I>();
    const Vec3d& bg = x.template get<nav::b_g>();
    const Vec3d& ba = x.template get<nav::b_a>();
    ImuIntervalMotion m;
    m.omega_I = 0.5 * (u.gyro0 + u.gyro1) - bg;
    const Mat3d R1 = R * so3::Exp(Vec3d(m.omega_I * dt));
    m.acc_G = 0.5 * (R * (u.acc0 - ba) + R1 * (u.acc1 - ba)) + x.template get<nav::g_G>();
    return m;
  }

  /// Moves x over dt with input u, fills F (error-state transition) and Q (discrete noise).
  /// Returns false (x untouched) when the input is not finite.
  template <class State>
  bool propagate(State& x, const ImuInput& u, double dt,
                 Eigen::Matrix<double, State::kDof, State::kDof>& F,
                 Eigen::Matrix<double, State::kDof, State::kDof>& Q) const {
    if (!u.all_finite()) return false;
    constexpr int kR = State::template offset<nav::R_G_I>();
    constexpr int kP = State::template offset<nav::p_G_I>();
    constexpr int kV = State::template offset<nav::v_G>();
    constexpr int kBg = State::template offset<nav::b_g>();
    constexpr int kBa = State::template offset<nav::b_a>();
    constexpr int kG = State::template offset<nav::g_G>();

    Mat3d& R = x.template get<nav::R_G_I>();
    Vec3d& p = x.template get<nav::p_G_I>();
    Vec3d& v = x.template get<nav::v_G>();
    const Vec3d& bg = x.template get<nav::b_g>();
    const Vec3d& ba = x.template get<nav::b_a>();

    const Vec3d omega = 0.5 * (u.gyro0 + u.gyro1) - bg;
    const Vec3d phi = omega * dt;
    const Mat3d E = so3::Exp(phi);
    const Mat3d R0 = R;
    const Mat3d R1 = R0 * E;
    const Vec3d f0 = u.acc0 - ba;
    const Vec3d f1 = u.acc1 - ba;
    const Vec3d acc_G = 0.5 * (R0 * f0 + R1 * f1) + x.template get<nav::g_G>();
    const double dt2 = dt * dt;

    // Partial derivatives of ā at the prior linearization point.
    const Mat3d Jr = so3::right_jacobian(phi);
    const Mat3d I3 = Mat3d::Identity();
    const Mat3d dA_dtheta = -0.5 * (R0 * so3::hat(f0) + R1 * so3::hat(f1) * E.transpose());
    const Mat3d dA_dbg = 0.5 * R1 * so3::hat(f1) * Jr * dt;
    const Mat3d dA_dba = -0.5 * (R0 + R1);

    F.setIdentity();
    F.template block<3, 3>(kR, kR) = E.transpose();
    F.template block<3, 3>(kR, kBg) = -Jr * dt;
    F.template block<3, 3>(kV, kR) = dA_dtheta * dt;
    F.template block<3, 3>(kV, kBg) = dA_dbg * dt;
    F.template block<3, 3>(kV, kBa) = dA_dba * dt;
    F.template block<3, 3>(kV, kG) = I3 * dt;
    F.template block<3, 3>(kP, kV) = I3 * dt;
    F.template block<3, 3>(kP, kR) = 0.5 * dt2 * dA_dtheta;
    F.template block<3, 3>(kP, kBg) = 0.5 * dt2 * dA_dbg;
    F.template block<3, 3>(kP, kBa) = 0.5 * dt2 * dA_dba;
    F.template block<3, 3>(kP, kG) = 0.5 * dt2 * I3;

    // Noise Jacobian G over w = (n_g, n_a, n_bg, n_ba) and Q = G·diag(var)·Gᵀ.
    Eigen::Matrix<double, State::kDof, 12> G = Eigen::Matrix<double, State::kDof, 12>::Zero();
    G.template block<3, 3>(kR, 0) = -Jr * dt;
    G.template block<3, 3>(kV, 0) = dA_dbg * dt;
    G.template block<3, 3>(kP, 0) = 0.5 * dt2 * dA_dbg;
    G.template block<3, 3>(kV, 3) = dA_dba * dt;
    G.template block<3, 3>(kP, 3) = 0.5 * dt2 * dA_dba;
    G.template block<3, 3>(kBg, 6) = I3;
    G.template block<3, 3>(kBa, 9) = I3;
    Eigen::Matrix<double, 12, 1> var;
    var.template segment<3>(0).setConstant(noise_.gyro_noise_density * noise_.gyro_noise_density /
                                           dt);
    var.template segment<3>(3).setConstant(noise_.acc_noise_density * noise_.acc_noise_density /
                                           dt);
    var.template segment<3>(6).setConstant(noise_.gyro_bias_random_walk *
                                           noise_.gyro_bias_random_walk * dt);
    var.template segment<3>(9).setConstant(noise_.acc_bias_random_walk *
                                           noise_.acc_bias_random_walk * dt);
    Q.noalias() = G * var.asDiagonal() * G.transpose();

    // State.
    p += v * dt + 0.5 * dt2 * acc_G;
    v += acc_G * dt;
    R = R1;
    return true;
  }

 private:
  ImuNoise noise_;
};

}  // namespace fire_livwo
