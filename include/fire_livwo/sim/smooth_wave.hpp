#pragma once
/// @file A smooth random function of the path position: a sum of sinusoids with seeded phases and
/// analytic derivatives, for motion that a simulated IMU must integrate back exactly (heading
/// wander, floor-following roll and pitch, a skid-steer base's effective track).

#include <array>
#include <cmath>
#include <cstdint>

#include <fire_livwo/sim/random.hpp>

namespace fire_livwo {

/// f(s) = Σ aᵢ·sin(kᵢ s + φᵢ) over three components with wavelengths λ·{1, 0.61, 1.53} and
/// amplitude shares {0.5, 0.2, 0.3} of `amplitude` (so |f| ≤ amplitude).
class SmoothWave {
 public:
  /// Zero everywhere.
  SmoothWave() = default;
  /// Draws the phases from (seed, stream).
  SmoothWave(double amplitude, double wavelength_m, std::uint64_t seed, std::uint64_t stream) {
    Random rng(seed, stream);
    constexpr std::array<double, 3> kLambda{1.0, 0.61, 1.53}, kShare{0.5, 0.2, 0.3};
    for (std::size_t i = 0; i < 3; ++i) {
      a_[i] = amplitude * kShare[i];
      k_[i] = wavelength_m > 0.0 ? 2.0 * M_PI / (wavelength_m * kLambda[i]) : 0.0;
      phi_[i] = 2.0 * M_PI * rng.uniform();
    }
  }
  /// The n-th derivative at s (n = 0..3).
  [[nodiscard]] double d(double s, int n = 0) const {
    double f = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double x = k_[i] * s + phi_[i];
      const double kn = std::pow(k_[i], n);
      // d^n/ds^n sin(x) = sin(x + nπ/2)
      f += a_[i] * kn * std::sin(x + 0.5 * M_PI * n);
    }
    return f;
  }

 private:
  std::array<double, 3> a_{}, k_{}, phi_{};
};

}  // namespace fire_livwo
