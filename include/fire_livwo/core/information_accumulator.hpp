#pragma once
/// @file Accumulates the information form Σ JᵀJ and Σ Jᵀr of whitened factors over the full state.
/// A batch of factors of one type is accumulated into a k×k block (k = DoF the factor touches)
/// and scattered into place once, so N residuals cost O(N·k²) and nothing is allocated.

#include <fire_livwo/core/factor.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>

namespace fire_livwo {

/// Counts of what an accumulation used and skipped.
struct AccumulationCounts {
  int factors_used = 0;       ///< factors whose residual entered the system
  int residual_rows = 0;      ///< scalar residual rows that entered the system
  int rejected = 0;           ///< factors whose linearize() said "not usable here"
  int skipped_nonfinite = 0;  ///< factors with a NaN/Inf residual or Jacobian (never used)
};

/// Information-form accumulator for the filter update over states of type State.
template <class State>
class InformationAccumulator {
 public:
  static constexpr int kDof = State::kDof;
  using Matrix = Eigen::Matrix<double, kDof, kDof>;
  using Vector = Eigen::Matrix<double, kDof, 1>;

  InformationAccumulator() { reset(); }

  /// Clears the sums and counters (called by the filter before every iteration).
  void reset() {
    H_.setZero();
    g_.setZero();
    cost_ = 0.0;
    counts_ = AccumulationCounts{};
  }

  /// Linearizes one factor at x and adds it. Returns true when it was used.
  template <class F>
  bool add(const F& factor, const State& x) {
    static_assert(is_factor_v<F, State>, "F does not satisfy the factor concept (see factor.hpp)");
    constexpr int K = F::Components::kDof;
    Eigen::Matrix<double, K, K> H_local;
    Eigen::Matrix<double, K, 1> g_local;
    H_local.setZero();
    g_local.setZero();
    double cost = 0.0;
    const bool used = linearize_into(factor, x, H_local, g_local, cost);
    if (used) scatter<F>(H_local, g_local, cost);
    return used;
  }

  /// Linearizes and adds every factor of a range (all of one type) through one local block.
  template <class Range>
  void add_all(const Range& factors, const State& x) {
    using F = std::decay_t<decltype(*std::begin(factors))>;
    static_assert(is_factor_v<F, State>, "F does not satisfy the factor concept (see factor.hpp)");
    constexpr int K = F::Components::kDof;
    Eigen::Matrix<double, K, K> H_local;
    Eigen::Matrix<double, K, 1> g_local;
    H_local.setZero();
    g_local.setZero();
    double cost = 0.0;
    bool any = false;
    for (const F& f : factors) any |= linearize_into(f, x, H_local, g_local, cost);
    if (any) scatter<F>(H_local, g_local, cost);
  }

  /// Adds an information block already reduced over `Components` (H = Σ JᵀJ, g = Σ Jᵀr of
  /// whitened rows, cost = Σ rᵀr, from `factors` factors with `rows` scalar rows in all), for
  /// measurement channels that shape their own information before it enters the filter — e.g. the
  /// degeneracy-aware update, which projects out the directions the geometry does not constrain
  /// (fusion/degeneracy_projection.hpp). A block holding NaN/Inf is skipped and counted, never
  /// used.
  template <class Components>
  void add_information(const Eigen::Matrix<double, Components::kDof, Components::kDof>& H,
                       const Eigen::Matrix<double, Components::kDof, 1>& g, double cost,
                       int factors, int rows) {
    if (!std::isfinite(H.sum() + g.sum() + cost)) {
      ++counts_.skipped_nonfinite;
      return;
    }
    counts_.factors_used += factors;
    counts_.residual_rows += rows;
    scatter_block<Components>(H, g, cost);
  }

  /// Σ JᵀJ over the full tangent (whitened: the measurement information HᵀR⁻¹H).
  const Matrix& information() const { return H_; }
  /// Σ Jᵀr over the full tangent (HᵀR⁻¹r).
  const Vector& gradient() const { return g_; }
  /// Σ rᵀr (the measurements' χ² at the linearization point).
  double cost() const { return cost_; }
  /// What was used and skipped.
  const AccumulationCounts& counts() const { return counts_; }

 private:
  template <class F, int K>
  bool linearize_into(const F& f, const State& x, Eigen::Matrix<double, K, K>& H_local,
                      Eigen::Matrix<double, K, 1>& g_local, double& cost) {
    FactorResidual<F> r;
    FactorJacobian<F> J;
    if (!f.linearize(x, r, &J)) {
      ++counts_.rejected;
      return false;
    }
    // One sum catches every NaN/Inf (NaN and Inf propagate through addition).
    if (!std::isfinite(r.sum() + J.sum())) {
      ++counts_.skipped_nonfinite;
      return false;
    }
    H_local.noalias() += J.transpose() * J;
    g_local.noalias() += J.transpose() * r;
    cost += r.squaredNorm();
    ++counts_.factors_used;
    counts_.residual_rows += F::kResidualDim;
    return true;
  }

  template <class F, int K>
  void scatter(const Eigen::Matrix<double, K, K>& H_local,
               const Eigen::Matrix<double, K, 1>& g_local, double cost) {
    scatter_block<typename F::Components>(H_local, g_local, cost);
  }

  template <class Components, int K>
  void scatter_block(const Eigen::Matrix<double, K, K>& H_local,
                     const Eigen::Matrix<double, K, 1>& g_local, double cost) {
    using Layout = detail::ComponentLayout<State, Components>;
    if constexpr (Layout::contiguous()) {
      constexpr int g0 = Layout::kGlobal[0];
      H_.template block<K, K>(g0, g0) += H_local;
      g_.template segment<K>(g0) += g_local;
    } else {
      for (int a = 0; a < Layout::kCount; ++a) {
        g_.segment(Layout::kGlobal[a], Layout::kDof[a]) +=
            g_local.segment(Layout::kLocal[a], Layout::kDof[a]);
        for (int b = 0; b < Layout::kCount; ++b) {
          H_.block(Layout::kGlobal[a], Layout::kGlobal[b], Layout::kDof[a], Layout::kDof[b]) +=
              H_local.block(Layout::kLocal[a], Layout::kLocal[b], Layout::kDof[a], Layout::kDof[b]);
        }
      }
    }
    cost_ += cost;
  }

  Matrix H_;
  Vector g_;
  double cost_ = 0.0;
  AccumulationCounts counts_;
};

}  // namespace fire_livwo
