#pragma once
/// @file Statistics for filter-consistency tests: NEES and chi-square bounds.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace fire_livwo::testing {

/// Normalised estimation error squared eᵀP⁻¹e.
template <class Vec, class Mat>
double nees(const Vec& error, const Mat& P) {
  return error.dot(P.ldlt().solve(error));
}

/// Standard normal quantile Φ⁻¹(p), 0 < p < 1 (Acklam's rational approximation refined by one
/// Halley step: |error| < 1e-12).
inline double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p > 1.0 - lo) {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // Halley refinement with the exact CDF.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * 3.14159265358979323846) * std::exp(x * x / 2.0);
  return x - u / (1.0 + x * u / 2.0);
}

/// Chi-square quantile with `dof` degrees of freedom (Wilson–Hilferty; relative error < 1e-3
/// for dof ≥ 10, which is what Monte Carlo NEES tests use).
inline double chi_square_quantile(double dof, double p) {
  if (!(dof > 0.0)) throw std::invalid_argument("chi_square_quantile: dof must be > 0");
  const double z = normal_quantile(p);
  const double h = 2.0 / (9.0 * dof);
  const double t = 1.0 - h + z * std::sqrt(h);
  return dof * t * t * t;
}

/// Two-sided bounds of the average of `runs` NEES values of a `dim`-dimensional error at
/// confidence `confidence` (e.g. 0.95): run·NEES̄ ~ χ²(runs·dim).
struct NeesBounds {
  double lower = 0.0;  ///< lower bound of the average NEES
  double upper = 0.0;  ///< upper bound of the average NEES
};

/// Bounds of the Monte Carlo average NEES (Bar-Shalom, Li, Kirubarajan, §5.4).
inline NeesBounds average_nees_bounds(int dim, int runs, double confidence = 0.95) {
  const double k = static_cast<double>(dim) * static_cast<double>(runs);
  const double tail = 0.5 * (1.0 - confidence);
  return NeesBounds{chi_square_quantile(k, tail) / runs, chi_square_quantile(k, 1.0 - tail) / runs};
}

}  // namespace fire_livwo::testing
