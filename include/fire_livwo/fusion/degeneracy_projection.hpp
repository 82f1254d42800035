#pragma once
/// @file The degeneracy-aware update of a geometric channel (solution remapping, Zhang, Kaess &
/// Singh, ICRA 2016; X-ICP, Tuna et al. 2023), in information form.
///
/// A geometric channel (LiDAR, radar point-to-plane) reduces its rows to a 6×6 pose block
/// H = Σ JᵀJ, g = Σ Jᵀr over (δθ, δp). Rotation is put in metres at a characteristic range L,
/// y = S x with S = diag(L·I₃, I₃), so that both halves have one unit: H_y = S⁻¹ H S⁻¹ = V Λ Vᵀ.
/// Directions with λ ≥ max(λ_abs, λ_max / s_th) are kept; the rest are projected out:
///   Π = V_k V_kᵀ (in y),  M = S Π S⁻¹,  H' = M H Mᵀ,  g' = M g,
/// i.e. the Jacobian rows become J Mᵀ and carry nothing along the dropped directions, which keep
/// the IMU-propagated uncertainty of the prior (so a later constraint, wheel NHC for instance, has
/// an honest σ to shrink). The subspace is chosen once per frame, at the predicted state, so the
/// iterations of one update solve one consistent problem.

#include <fire_livwo/core/detail/require.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace fire_livwo {

/// Settings of the degeneracy-aware update (keys under `degeneracy.` in docs/lio.md).
struct DegeneracyAwareConfig {
  /// false: the channel's information enters the update unchanged (the plain update).
  bool enabled = true;
  /// L (m): a rotation of 1 rad counts as a displacement of L metres when rotation and
  /// translation eigenvalues are compared. 0: the RMS range of the frame's matched points (the
  /// lever arm at which this frame's rotation error shows up as displacement).
  double characteristic_range_m = 0.0;
  /// Decide on the information minus what the map planes' normal uncertainty alone would put
  /// there: a row's Jacobian uses the estimated normal n̂ = n + δn, so E[JᵀJ] = (true) +
  /// Aᵀ Σ_nn A / σ², A = [−R[ᴵp]×, I]. A smooth corridor's random normal tilts thus invent
  /// information along its axis; subtracting their expectation leaves the real constraint.
  bool debias_normal_noise = true;
  /// s_th: directions whose eigenvalue is below λ_max / s_th are dropped (dimensionless).
  double max_eigenvalue_ratio = 1000.0;
  /// λ_abs (1/m², in the scaled coordinates): directions with less information are dropped
  /// whatever λ_max is (a frame constraining a direction worse than 1/√λ_abs metres; the
  /// default drops what one frame pins down worse than 0.1 m).
  double min_eigenvalue = 100.0;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    constexpr const char* kOwner = "DegeneracyAwareConfig";
    detail::require(std::isfinite(characteristic_range_m) && characteristic_range_m >= 0.0, kOwner,
                    "characteristic_range_m", characteristic_range_m,
                    "must be finite and >= 0 (0: automatic)");
    detail::require(std::isfinite(max_eigenvalue_ratio) && max_eigenvalue_ratio >= 1.0, kOwner,
                    "max_eigenvalue_ratio", max_eigenvalue_ratio, "must be finite and >= 1");
    detail::require(std::isfinite(min_eigenvalue) && min_eigenvalue >= 0.0, kOwner,
                    "min_eigenvalue", min_eigenvalue, "must be finite and >= 0");
  }
};

/// The projection of one frame's geometric information; see the file comment.
class DegeneracyProjection {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  /// The identity projection (nothing dropped).
  DegeneracyProjection() = default;

  /// Chooses the kept subspace from the pose information H (order δθ [rad], δp [m]) with the
  /// rotation scaled by `range_m` (> 0; config.characteristic_range_m when that is set). With
  /// `config.enabled` false, or a non-finite H, the projection is the identity (a non-finite H
  /// is refused by the accumulator anyway).
  static DegeneracyProjection from_information(const Matrix6& H,
                                               const DegeneracyAwareConfig& config,
                                               double range_m = 10.0) {
    DegeneracyProjection p;
    const double L = config.characteristic_range_m > 0.0 ? config.characteristic_range_m
                                                         : (range_m > 0.0 ? range_m : 10.0);
    p.range_m_ = L;
    p.scale_ << L, L, L, 1.0, 1.0, 1.0;
    if (!H.allFinite()) return p;
    const Vector6 s_inv = p.scale_.cwiseInverse();
    Matrix6 H_y = s_inv.asDiagonal() * H * s_inv.asDiagonal();
    H_y = 0.5 * (H_y + H_y.transpose());
    const Eigen::SelfAdjointEigenSolver<Matrix6> es(H_y);
    if (es.info() != Eigen::Success) return p;
    for (int k = 0; k < 6; ++k) {  // descending
      p.eigenvalues_(k) = es.eigenvalues()(5 - k);
      p.eigenvectors_.col(k) = es.eigenvectors().col(5 - k);
    }
    p.analysed_ = true;
    if (!config.enabled) return p;
    const double l_max = std::max(p.eigenvalues_(0), 0.0);
    const double keep_from = std::max(config.min_eigenvalue, l_max / config.max_eigenvalue_ratio);
    Matrix6 Pi = Matrix6::Zero();
    p.kept_ = 0;
    for (int k = 0; k < 6; ++k) {
      if (p.eigenvalues_(k) >= keep_from && p.eigenvalues_(k) > 0.0) {
        Pi.noalias() += p.eigenvectors_.col(k) * p.eigenvectors_.col(k).transpose();
        ++p.kept_;
      }
    }
    p.M_ = p.scale_.asDiagonal() * Pi * s_inv.asDiagonal();
    return p;
  }

  /// H' = M H Mᵀ.
  Matrix6 project_information(const Matrix6& H) const {
    return kept_ == 6 ? H : Matrix6(M_ * H * M_.transpose());
  }
  /// g' = M g.
  Vector6 project_gradient(const Vector6& g) const { return kept_ == 6 ? g : Vector6(M_ * g); }

  /// Directions kept (6: nothing dropped).
  int kept() const { return kept_; }
  /// Directions dropped.
  int dropped() const { return 6 - kept_; }
  /// True when at least one direction was dropped.
  bool degenerate() const { return kept_ < 6; }
  /// Eigenvalues of the scaled information, descending (1/m²; zero when not analysed).
  const Vector6& eigenvalues() const { return eigenvalues_; }
  /// The weakest direction (scaled coordinates: rotation part × L, translation part in m),
  /// unit, sign-normalised so that its largest component is positive.
  Vector6 weakest_direction() const {
    Vector6 v = eigenvectors_.col(5);
    Eigen::Index i = 0;
    v.cwiseAbs().maxCoeff(&i);
    return v(i) < 0.0 ? Vector6(-v) : v;
  }
  /// λ_max / λ_min of the scaled information (+∞ without information).
  double condition() const {
    const double lmin = std::max(eigenvalues_(5), 0.0);
    return lmin > 0.0 ? eigenvalues_(0) / lmin : std::numeric_limits<double>::infinity();
  }
  /// The projector M (identity when nothing is dropped).
  const Matrix6& projector() const { return M_; }
  /// The characteristic range L used (m).
  double range_m() const { return range_m_; }

 private:
  Vector6 scale_ = Vector6::Ones();
  double range_m_ = 0.0;
  Vector6 eigenvalues_ = Vector6::Zero();
  Matrix6 eigenvectors_ = Matrix6::Identity();
  Matrix6 M_ = Matrix6::Identity();
  int kept_ = 6;
  bool analysed_ = false;
};

}  // namespace fire_livwo
