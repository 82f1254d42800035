// Ground-truth motion (see trajectory.hpp). Derivatives are analytic so that the simulated
// IMU integrates back to this trajectory.
#include <fire_livwo/sim/trajectory.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {
namespace {

double bump(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }  // dW/du
// ∫₀ᵘ W(x) dx for the quintic smoothstep W.
double smoothstep5_integral(double u) {
  const double u4 = u * u * u * u;
  return u4 * (2.5 - 3.0 * u + u * u);
}

}  // namespace

Trajectory::Trajectory(const Scenario& scenario) : line_(scenario), model_(scenario.trajectory) {
  const double v = model_.speed_mps;
  cruise_s_ = std::max(0.0, (line_.length() - v * model_.accel_time_s) / v);
  duration_ = model_.still_start_s + 2.0 * model_.accel_time_s + cruise_s_ + model_.still_end_s;
}

void Trajectory::path_position(double t, double& s, double& s_dot, double& s_ddot) const {
  const double v = model_.speed_mps;
  const double Ta = model_.accel_time_s;
  const double t1 = model_.still_start_s;
  const double t2 = t1 + Ta;
  const double t3 = t2 + cruise_s_;
  const double t4 = t3 + Ta;
  const double ramp_s = 0.5 * v * Ta;  // path covered by one ramp
  if (t <= t1) {
    s = 0.0, s_dot = 0.0, s_ddot = 0.0;
  } else if (t < t2) {
    const double u = (t - t1) / Ta;
    s = v * Ta * smoothstep5_integral(u);
    s_dot = v * smoothstep5(u);
    s_ddot = v * bump(u) / Ta;
  } else if (t <= t3) {
    s = ramp_s + v * (t - t2), s_dot = v, s_ddot = 0.0;
  } else if (t < t4) {
    const double u = (t - t3) / Ta;  // mirrored ramp: speed v·(1 − W(u))
    s = ramp_s + v * cruise_s_ + v * Ta * (u - smoothstep5_integral(u));
    s_dot = v * (1.0 - smoothstep5(u));
    s_ddot = -v * bump(u) / Ta;
  } else {
    s = 2.0 * ramp_s + v * cruise_s_, s_dot = 0.0, s_ddot = 0.0;
  }
}

double Trajectory::time_at_s(double s_target) const {
  double lo = 0.0;
  double hi = duration_;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    double s, sd, sdd;
    path_position(mid, s, sd, sdd);
    (s < s_target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TrajectoryState Trajectory::at(double t) const {
  t = std::clamp(t, 0.0, duration_);
  TrajectoryState x;
  x.t = t;
  double s_dot, s_ddot;
  path_position(t, x.s, s_dot, s_ddot);
  const CentreLinePoint c = line_.at(x.s);
  const double d = model_.lateral_offset_m;
  const double h = model_.sensor_height_m;
  const double cp = std::cos(c.heading);
  const double sp = std::sin(c.heading);
  const Eigen::Vector3d tan_h(cp, sp, 0.0);
  const Eigen::Vector3d left(-sp, cp, 0.0);
  const double k = c.curvature;
  // p(s) = c(s) + d·n(s) + h·e_z and its first two derivatives in s.
  x.p_G_I = c.c + d * left + h * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d dp = tan_h + Eigen::Vector3d(0, 0, c.grade) - d * k * tan_h;
  const Eigen::Vector3d ddp =
      k * left + Eigen::Vector3d(0, 0, c.dgrade) - d * (c.dcurvature * tan_h + k * k * left);
  x.v_G = dp * s_dot;
  x.a_G = ddp * s_dot * s_dot + dp * s_ddot;
  // Attitude R = Rz(ψ)·Ry(θ), θ = −atan γ (nose up when climbing).
  const double theta = -std::atan(c.grade);
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  Eigen::Matrix3d Rz, Ry;
  Rz << cp, -sp, 0, sp, cp, 0, 0, 0, 1;
  Ry << ct, 0, st, 0, 1, 0, -st, 0, ct;
  x.R_G_I = Rz * Ry;
  const double psi_dot = k * s_dot;
  const double theta_dot = -c.dgrade * s_dot / (1.0 + c.grade * c.grade);
  // ω_I = Ryᵀ·(0, 0, ψ̇) + (0, θ̇, 0).
  x.omega_I = Eigen::Vector3d(-st * psi_dot, theta_dot, ct * psi_dot);
  return x;
}

}  // namespace fire_livwo
