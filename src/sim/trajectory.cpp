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

Trajectory::Trajectory(const Scenario& scenario)
    : line_(scenario),
      model_(scenario.trajectory),
      weave_(scenario.trajectory.wander_offset_m, scenario.trajectory.wander_wavelength_m,
             scenario.seed, 201),
      roll_(scenario.trajectory.floor_roll_rad, scenario.trajectory.floor_wavelength_m,
            scenario.seed, 202),
      pitch_(scenario.trajectory.floor_pitch_rad, scenario.trajectory.floor_wavelength_m * 1.37,
             scenario.seed, 203) {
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
  const double s = x.s;
  const CentreLinePoint c = line_.at(s);
  // Lateral offset d(s) = offset + weave, and its derivatives in s.
  const double d = model_.lateral_offset_m + weave_.d(s);
  const double d1 = weave_.d(s, 1), d2 = weave_.d(s, 2);
  const double h = model_.sensor_height_m;
  const double cp = std::cos(c.heading);
  const double sp = std::sin(c.heading);
  const Eigen::Vector3d tan_h(cp, sp, 0.0);
  const Eigen::Vector3d left(-sp, cp, 0.0);
  const double k = c.curvature;
  const double k1 = c.dcurvature;
  // p(s) = c(s) + d(s)·n(s) + h·e_z and its first two derivatives in s (n' = −κ t, t' = κ n).
  x.p_G_I = c.c + d * left + h * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d dp = (1.0 - k * d) * tan_h + d1 * left + Eigen::Vector3d(0, 0, c.grade);
  const Eigen::Vector3d ddp = (k + d2 - d * k * k) * left - (2.0 * d1 * k + d * k1) * tan_h +
                              Eigen::Vector3d(0, 0, c.dgrade);
  x.v_G = dp * s_dot;
  x.a_G = ddp * s_dot * s_dot + dp * s_ddot;
  // Yaw follows the horizontal velocity (a wheeled base moves where it points):
  // ψ_b = ψ + atan2(d', 1 − κd).
  const double u = 1.0 - k * d, u1 = -k1 * d - k * d1;
  const double psi = c.heading + std::atan2(d1, u);
  const double psi_s = k + (u * d2 - d1 * u1) / (u * u + d1 * d1);
  // Pitch follows the grade (nose up when climbing) plus the floor's undulation; roll the floor.
  const double theta = -std::atan(c.grade) + pitch_.d(s);
  const double theta_s = -c.dgrade / (1.0 + c.grade * c.grade) + pitch_.d(s, 1);
  const double phi = roll_.d(s), phi_s = roll_.d(s, 1);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double cy = std::cos(psi), sy = std::sin(psi);
  Eigen::Matrix3d Rz, Ry, Rx;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  Ry << ct, 0, st, 0, 1, 0, -st, 0, ct;
  Rx << 1, 0, 0, 0, cf, -sf, 0, sf, cf;
  x.R_G_I = Rz * Ry * Rx;
  // Body rates of R = Rz(ψ)·Ry(θ)·Rx(φ): ω = (φ̇ − ψ̇ sθ, θ̇ cφ + ψ̇ cθ sφ, −θ̇ sφ + ψ̇ cθ cφ).
  const double psi_dot = psi_s * s_dot, theta_dot = theta_s * s_dot, phi_dot = phi_s * s_dot;
  x.omega_I = Eigen::Vector3d(phi_dot - psi_dot * st, theta_dot * cf + psi_dot * ct * sf,
                              -theta_dot * sf + psi_dot * ct * cf);
  return x;
}

}  // namespace fire_livwo
