// Centre line of the tunnel (see centre_line.hpp for the curvature profile).
#include <fire_livwo/sim/centre_line.hpp>

#include <algorithm>
#include <cmath>

namespace fire_livwo {
namespace {

constexpr double kNodeStep = 1.0;  // spacing of the tabulated floor points [m]

// 8-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr double kGlX[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                            -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                            0.7966664774136267,  0.9602898564975363};
constexpr double kGlW[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                            0.2223810344533745, 0.1012285362903763};

double bump(double u) { return 30.0 * u * u * (1.0 - u) * (1.0 - u); }     // w(u)
double dbump(double u) { return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u); }  // w'(u)

}  // namespace

double smoothstep5(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
}

Eigen::Vector3d CentreLinePoint::tangent() const {
  return {std::cos(heading), std::sin(heading), 0.0};
}
Eigen::Vector3d CentreLinePoint::left() const {
  return {-std::sin(heading), std::cos(heading), 0.0};
}

CentreLine::CentreLine(const Scenario& scenario)
    : sections_(scenario.sections), start_(scenario.trajectory.start_position_m) {
  double s = 0.0;
  double heading = scenario.trajectory.start_heading_rad;
  double grade = 0.0;
  for (const auto& sec : sections_) {
    starts_.push_back(s);
    heading0_.push_back(heading);
    grade0_.push_back(grade);
    s += sec.length_m;
    heading += sec.turn_rad;
    grade = sec.grade_end;
  }
  length_ = s;
  final_heading_ = heading;
  final_grade_ = grade;
  // Tabulate c(s) at integer metres from −kMargin; queries integrate from the nearest node.
  const int n = static_cast<int>(std::ceil(length_ / kNodeStep)) + 1;
  nodes_.resize(static_cast<std::size_t>(n) + 1);
  nodes_[0] = start_;
  for (int k = 1; k <= n; ++k) {
    nodes_[static_cast<std::size_t>(k)] =
        nodes_[static_cast<std::size_t>(k - 1)] + integrate((k - 1) * kNodeStep, k * kNodeStep);
  }
}

CentreLine::Local CentreLine::local(double s) const {
  if (s <= 0.0) return {heading0_.front(), 0.0, 0.0, 0.0, 0.0, 0};
  if (s >= length_) {
    return {final_heading_, 0.0, 0.0, final_grade_, 0.0, static_cast<int>(sections_.size()) - 1};
  }
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), s);
  const auto i = static_cast<std::size_t>(std::distance(starts_.begin(), it) - 1);
  const TunnelSection& sec = sections_[i];
  const double L = sec.length_m;
  const double u = (s - starts_[i]) / L;
  const double dg = sec.grade_end - grade0_[i];
  return {heading0_[i] + sec.turn_rad * smoothstep5(u),
          sec.turn_rad * bump(u) / L,
          sec.turn_rad * dbump(u) / (L * L),
          grade0_[i] + dg * smoothstep5(u),
          dg * bump(u) / L,
          static_cast<int>(i)};
}

Eigen::Vector3d CentreLine::integrate(double s0, double s1) const {
  // ∫ (cos ψ, sin ψ, γ) ds by Gauss–Legendre, split at section boundaries (the integrand is
  // smooth inside a section, so 8 points over ≤ 1 m are exact to rounding).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<double> cuts{s0};
  for (double b : starts_) {
    if (b > s0 && b < s1) cuts.push_back(b);
  }
  if (length_ > s0 && length_ < s1) cuts.push_back(length_);
  cuts.push_back(s1);
  for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
    const double a = cuts[j];
    const double b = cuts[j + 1];
    const double half = 0.5 * (b - a);
    const double mid = 0.5 * (a + b);
    for (int k = 0; k < 8; ++k) {
      const Local l = local(mid + half * kGlX[k]);
      sum += kGlW[k] * half * Eigen::Vector3d(std::cos(l.heading), std::sin(l.heading), l.grade);
    }
  }
  return sum;
}

CentreLinePoint CentreLine::at(double s) const {
  const Local l = local(s);
  CentreLinePoint p;
  p.heading = l.heading;
  p.curvature = l.curvature;
  p.dcurvature = l.dcurvature;
  p.grade = l.grade;
  p.dgrade = l.dgrade;
  p.section = l.section;
  if (s <= 0.0) {
    p.c = start_ + s * Eigen::Vector3d(std::cos(l.heading), std::sin(l.heading), 0.0);
  } else if (s >= length_) {
    const Eigen::Vector3d end =
        nodes_.back() - integrate(length_, static_cast<double>(nodes_.size() - 1) * kNodeStep);
    p.c = end + (s - length_) * Eigen::Vector3d(std::cos(l.heading), std::sin(l.heading), l.grade);
  } else {
    const auto k = static_cast<std::size_t>(std::floor(s / kNodeStep));
    p.c = nodes_[k] + integrate(static_cast<double>(k) * kNodeStep, s);
  }
  return p;
}

double CentreLine::project(const Eigen::Vector3d& p, double hint_s) const {
  // Newton steps on the horizontal distance along the tangent (bends are gentle).
  double s = hint_s;
  for (int i = 0; i < 4; ++i) {
    const CentreLinePoint c = at(s);
    const Eigen::Vector3d d = p - c.c;
    const double step = d.x() * std::cos(c.heading) + d.y() * std::sin(c.heading);
    s += step;
    if (std::abs(step) < 1e-4) break;
  }
  return s;
}

}  // namespace fire_livwo
