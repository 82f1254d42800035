#pragma once
/// @file Geometric degeneracy detector (paper §V-C-2, eqs. (21)–(23)).
///
/// From the pose block of the geometric Hessian H_G = J_Gᵀ W_G J_G (geometric_hessian.hpp, or the
/// filter's UpdateResult::information):
///   H_pose = [H_rr H_rp; H_pr H_pp],  H_pp = V_p Λ_p V_pᵀ,  H_rr = V_r Λ_r V_rᵀ   (eq. 21)
///   λ1 ≥ λ2 ≥ λ3,  s_p = |λ_p1 / (λ_p3 + ε)|,  s_r = |λ_r1 / (λ_r3 + ε)|       (eq. 21)
///   O_G = max(s_p, s_r),  D_G = 1 iff O_G ≥ max(s_p^th, s_r^th)                 (eq. 23)
/// and v_p3, v_r3 (eigenvectors of the smallest eigenvalues) are the degenerate directions.
///
/// Readings chosen where the paper is not explicit (also in docs/detect.md):
///  - H_rr and H_pp are the raw diagonal blocks of H_pose, as the paper writes (not Schur
///    complements); the cross block H_rp is returned but does not enter the scores.
///  - λ3 is clamped at 0 before the ratio: H is positive semi-definite, a negative λ3 is round-off,
///    and |λ1/(λ3 + ε)| would otherwise explode for λ3 ≈ −ε.
///  - ε is absolute, in the unit of the block's eigenvalues (1/m² for H_pp, 1/rad² for H_rr with
///    whitened rows); the default 1e-9 is far below any real constraint.
///  - A block without information (λ1 ≤ ε, e.g. no rows at all) is fully unconstrained: its score
///    is +∞ (the formula would give 0, i.e. "perfectly conditioned", the opposite of the truth).
///  - D_G compares the single score O_G with max(s_p^th, s_r^th) (eq. 23); the per-block flags
///    s_p ≥ s_p^th and s_r ≥ s_r^th are returned as well, for per-direction handling.
///  - Eigenvectors are unit and sign-normalised (largest-magnitude component positive), so the
///    direction reported frame to frame does not flip at random.

#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/detect/geometric_hessian.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fire_livwo/core/detail/require.hpp>

namespace fire_livwo {

/// Thresholds of the geometric degeneracy detector.
struct GeometricDegeneracyConfig {
  /// s_p^th: translation score threshold (dimensionless eigenvalue ratio). The paper's 40 is for
  /// its data; in tunnels seen by a 70° Livox-class LiDAR s_p is 13–120 where the geometry holds
  /// the pose and 200–10⁴ along a smooth corridor, and s_r is 50–120 everywhere (roll is held by
  /// the 4–5 m section, pitch and yaw by the tunnel's length): 130 separates them (docs/detect.md).
  double s_p_threshold = 130.0;
  /// s_r^th: rotation score threshold (130, see s_p_threshold; paper: 40). Equal thresholds make
  /// eq. (23) the same as "s_p ≥ s_p^th or s_r ≥ s_r^th".
  double s_r_threshold = 130.0;
  /// ε of eq. (21), in the unit of the block eigenvalues (see the file comment).
  double epsilon = 1e-9;

  /// Throws std::invalid_argument naming the key and the value when a setting is impossible.
  void validate() const {
    constexpr const char* kOwner = "GeometricDegeneracyConfig";
    detail::require(std::isfinite(s_p_threshold) && s_p_threshold >= 1.0, kOwner, "s_p_threshold",
                    s_p_threshold, "must be finite and >= 1 (an eigenvalue ratio)");
    detail::require(std::isfinite(s_r_threshold) && s_r_threshold >= 1.0, kOwner, "s_r_threshold",
                    s_r_threshold, "must be finite and >= 1 (an eigenvalue ratio)");
    detail::require(std::isfinite(epsilon) && epsilon > 0.0, kOwner, "epsilon", epsilon,
                    "must be finite and > 0");
  }
};

/// Eigen-analysis of one 3×3 block (H_pp or H_rr).
struct BlockAnalysis {
  /// λ1 ≥ λ2 ≥ λ3 (the block's unit: 1/m² for H_pp, 1/rad² for H_rr).
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  /// Columns v1, v2, v3: unit eigenvectors in the order of `eigenvalues` (frame G for H_pp; the
  /// body frame I for H_rr, the right perturbation lives there).
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();
  /// s = |λ1 / (λ3 + ε)| (eq. 21), +∞ when the block holds no information.
  double score = std::numeric_limits<double>::infinity();
  /// s ≥ its threshold.
  bool degenerate = true;
  /// v3, the least constrained direction.
  Eigen::Vector3d weakest_direction() const { return eigenvectors.col(2); }
};

/// What the detector returns every frame.
struct GeometricDegeneracyResult {
  PoseHessian hessian = PoseHessian::Zero();                       ///< H_pose over (δθ, δp)
  BlockAnalysis translation;                                       ///< H_pp: Λ_p, V_p, s_p
  BlockAnalysis rotation;                                          ///< H_rr: Λ_r, V_r, s_r
  double observability = std::numeric_limits<double>::infinity();  ///< O_G = max(s_p, s_r)
  double threshold = 40.0;       ///< max(s_p^th, s_r^th) that O_G was compared with
  bool degenerate = true;        ///< D_G (eq. 23)
  std::size_t rows_used = 0;     ///< residual rows in H (when known)
  std::size_t rows_skipped = 0;  ///< rows skipped as NaN/Inf/invalid (when known)
  bool finite = true;            ///< false if H held NaN/Inf (then nothing else is meaningful)

  /// s_p of eq. (21).
  double s_p() const { return translation.score; }
  /// s_r of eq. (21).
  double s_r() const { return rotation.score; }
  /// v_p3: least constrained translation direction (unit, frame G).
  Eigen::Vector3d v_p3() const { return translation.weakest_direction(); }
  /// v_r3: least constrained rotation axis (unit, body frame).
  Eigen::Vector3d v_r3() const { return rotation.weakest_direction(); }
};

/// Geometric degeneracy detector of paper §V-C-2; stateless apart from its configuration.
class GeometricDegeneracyDetector {
 public:
  /// Throws std::invalid_argument (naming the key) on a bad configuration.
  explicit GeometricDegeneracyDetector(const GeometricDegeneracyConfig& config = {})
      : config_(config) {
    config_.validate();
  }

  /// The configuration in use.
  const GeometricDegeneracyConfig& config() const { return config_; }

  /// Scores a 6×6 pose Hessian over (δθ, δp).
  GeometricDegeneracyResult evaluate(const PoseHessian& H) const {
    GeometricDegeneracyResult r;
    r.hessian = H;
    r.threshold = std::max(config_.s_p_threshold, config_.s_r_threshold);
    if (!H.allFinite()) {
      r.finite = false;
      return r;  // degenerate, scores +∞: nothing trustworthy
    }
    // Symmetrise: accumulated sums carry round-off asymmetry.
    const Eigen::Matrix3d H_rr =
        0.5 * (H.topLeftCorner<3, 3>() + H.topLeftCorner<3, 3>().transpose());
    const Eigen::Matrix3d H_pp =
        0.5 * (H.bottomRightCorner<3, 3>() + H.bottomRightCorner<3, 3>().transpose());
    r.rotation = analyze_block(H_rr, config_.s_r_threshold);
    r.translation = analyze_block(H_pp, config_.s_p_threshold);
    r.observability = std::max(r.translation.score, r.rotation.score);
    r.degenerate = r.observability >= r.threshold;
    return r;
  }

  /// Scores an accumulated geometric Hessian (carries its row counts into the result).
  GeometricDegeneracyResult evaluate(const GeometricHessianAccumulator& acc) const {
    GeometricDegeneracyResult r = evaluate(acc.hessian());
    r.rows_used = acc.rows_used();
    r.rows_skipped = acc.rows_skipped();
    return r;
  }

  /// Scores the measurement information of a filter update over any state holding R_G_I and
  /// p_G_I (UpdateResult::information; only the point-to-plane factors should have entered it).
  template <class State>
  GeometricDegeneracyResult evaluate_information(
      const Eigen::Matrix<double, State::kDof, State::kDof>& information) const {
    constexpr int r0 = State::template offset<nav::R_G_I>();
    constexpr int p0 = State::template offset<nav::p_G_I>();
    PoseHessian H;
    H.topLeftCorner<3, 3>() = information.template block<3, 3>(r0, r0);
    H.topRightCorner<3, 3>() = information.template block<3, 3>(r0, p0);
    H.bottomLeftCorner<3, 3>() = information.template block<3, 3>(p0, r0);
    H.bottomRightCorner<3, 3>() = information.template block<3, 3>(p0, p0);
    return evaluate(H);
  }

  /// Scores stacked Jacobian rows J (N×6 over (δθ, δp)) with per-row weights w (N, 1/σ²).
  /// Rows with NaN/Inf or a negative weight are skipped and counted. Throws
  /// std::invalid_argument if the sizes differ.
  template <class DerivedJ, class DerivedW>
  GeometricDegeneracyResult evaluate_jacobians(const Eigen::MatrixBase<DerivedJ>& J,
                                               const Eigen::MatrixBase<DerivedW>& w) const {
    static_assert(DerivedJ::ColsAtCompileTime == 6 || DerivedJ::ColsAtCompileTime == Eigen::Dynamic,
                  "J must have 6 columns (δθ, δp)");
    detail::require(J.cols() == 6, "GeometricDegeneracyDetector", "J.cols()", J.cols(),
                    "must be 6 (δθ, δp)");
    detail::require(w.size() == J.rows(), "GeometricDegeneracyDetector", "w.size()", w.size(),
                    "must equal J.rows()");
    GeometricHessianAccumulator acc;
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      acc.add_row(J.row(i), static_cast<double>(w(i)));
    }
    return evaluate(acc);
  }

 private:
  BlockAnalysis analyze_block(const Eigen::Matrix3d& B, double threshold) const {
    BlockAnalysis a;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(B);
    // Eigen sorts ascending; the paper orders λ1 ≥ λ2 ≥ λ3.
    for (int k = 0; k < 3; ++k) {
      a.eigenvalues(k) = es.eigenvalues()(2 - k);
      Eigen::Vector3d v = es.eigenvectors().col(2 - k);
      Eigen::Index imax = 0;
      v.cwiseAbs().maxCoeff(&imax);
      if (v(imax) < 0.0) v = -v;
      a.eigenvectors.col(k) = v;
    }
    const double l1 = a.eigenvalues(0);
    const double l3 = std::max(a.eigenvalues(2), 0.0);
    a.score = l1 > config_.epsilon ? std::abs(l1 / (l3 + config_.epsilon))
                                   : std::numeric_limits<double>::infinity();
    a.degenerate = a.score >= threshold;
    return a;
  }

  GeometricDegeneracyConfig config_;
};

}  // namespace fire_livwo
