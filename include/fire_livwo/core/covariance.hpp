#pragma once
/// @file Keeping a covariance matrix a covariance: symmetric and positive definite.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace fire_livwo {

/// What repair_covariance() found and did.
struct CovarianceHealth {
  bool non_finite = false;          ///< NaN/Inf entries: the matrix cannot be repaired
  bool asymmetric = false;          ///< |P − Pᵀ| exceeded the tolerance (it was symmetrised)
  bool not_positive_definite = false;  ///< Cholesky failed (eigenvalues were clamped)
  double min_eigenvalue = 0.0;      ///< smallest eigenvalue before clamping (when computed)

  /// True when the matrix was changed beyond the always-applied symmetrisation or is unusable.
  bool repaired() const { return asymmetric || not_positive_definite; }
};

/// Symmetrises P and, when it is not positive definite, clamps its eigenvalues to
/// max(λ, floor) with floor = relative_floor · max(λ_max, 1e-300). Cost: one Cholesky; an
/// eigen-decomposition only when the Cholesky fails. A matrix with NaN/Inf is left untouched
/// and reported (the caller must fall back to its last good covariance).
template <typename Derived>
CovarianceHealth repair_covariance(Eigen::MatrixBase<Derived>& P, double symmetry_tolerance = 1e-9,
                                   double relative_floor = 1e-12) {
  using MatrixType = typename Derived::PlainObject;
  CovarianceHealth health;
  if (!P.allFinite()) {
    health.non_finite = true;
    return health;
  }
  const double scale = std::max(P.cwiseAbs().maxCoeff(), 1e-300);
  const double asym = (P - P.transpose()).cwiseAbs().maxCoeff();
  health.asymmetric = asym > symmetry_tolerance * scale;
  MatrixType S = 0.5 * (P + P.transpose());
  Eigen::LLT<MatrixType> llt(S);
  if (llt.info() == Eigen::Success) {
    P = S;
    return health;
  }
  health.not_positive_definite = true;
  Eigen::SelfAdjointEigenSolver<MatrixType> eig(S);
  auto lambda = eig.eigenvalues().eval();
  health.min_eigenvalue = lambda.minCoeff();
  const double floor = relative_floor * std::max(lambda.maxCoeff(), 1e-300);
  for (int i = 0; i < lambda.size(); ++i) lambda(i) = std::max(lambda(i), floor);
  S = eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
  P = 0.5 * (S + S.transpose());
  return health;
}

}  // namespace fire_livwo
