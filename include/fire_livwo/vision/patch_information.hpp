#pragma once
/// @file One photometric patch's information with its nuisances marginalised (beyond eq. (11)).
///
/// The 64 residuals of a patch (photometric_factor.hpp, whitened by σ_grey) are not independent
/// measurements of the pose:
///  - the map point's depth and plane, the affine warp and blur shift the whole patch at once: a
///    position error δu ~ N(0, σ_u² I₂) [level-0 px];
///  - a lamp on the robot lights a point more as the robot approaches (∝ 1/d²), and smoke
///    attenuates its texture and adds a veil: a gain γ ~ N(0, σ_γ²) and an offset
///    b ~ N(0, σ_b²) [grey levels] of the current patch that the one global exposure τ does not
///    explain.
/// With N = ∂r/∂(δu, γ, b) (64×4, PhotometricPatchFactor::linearize), Σ = diag(σ_u², σ_u², σ_γ²,
/// σ_b²) and white pixel noise of variance ns (σ_grey² units; the channel's noise scale), the
/// residual covariance is R = ns·I₆₄ + N Σ Nᵀ, and by Woodbury
///   R⁻¹ = (I − N (ns Σ⁻¹ + NᵀN)⁻¹ Nᵀ) / ns.
/// The pose columns of J are N₀₁·M (M = ∂u/∂(δθ, δp)), so a patch informs the pose at most as an
/// image point with σ_u does (Jᵀ R⁻¹ J ≤ Mᵀ M / σ_u²), and a brightness change of the patch is
/// not read as motion. Counted as 64 independent pixels (every σ = 0, FAST-LIVO2), the lamp-lit
/// patches pulled the velocity and 10–20 of them outweighed the LiDAR (docs/vision.md).

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <array>

#include <fire_livwo/vision/patch.hpp>

namespace fire_livwo {

/// ∂r/∂(u_x, u_y, γ, b) of one patch (PhotometricPatchFactor::linearize).
using PatchNuisanceJacobian = Eigen::Matrix<double, kPatchArea, 4>;

/// σ of the nuisances in PatchNuisanceJacobian's column order: position [level-0 px] twice,
/// relative gain [-], offset [grey levels]. A σ of 0 leaves that nuisance out.
using PatchNuisanceSigmas = std::array<double, 4>;

/// Adds one patch's JᵀR⁻¹J, JᵀR⁻¹r and rᵀR⁻¹r to H, g and cost (R above). J: 64×K, r: 64,
/// ns > 0.
template <class MatJ, class VecR, class MatH, class VecG>
void add_patch_information(const Eigen::MatrixBase<MatJ>& J, const Eigen::MatrixBase<VecR>& r,
                           const PatchNuisanceJacobian& N, const PatchNuisanceSigmas& sigma,
                           double ns, Eigen::MatrixBase<MatH>& H, Eigen::MatrixBase<VecG>& g,
                           double& cost) {
  // Coefficient-based products (lazyProduct): at 64 × 7 Eigen's GEMM path packs its operands
  // into buffers first, which at these small fixed sizes costs about what the arithmetic does.
  H.noalias() += J.transpose().lazyProduct(J) / ns;
  g.noalias() += J.transpose().lazyProduct(r) / ns;
  cost += r.squaredNorm() / ns;
  Eigen::Matrix<double, kPatchArea, Eigen::Dynamic, 0, kPatchArea, 4> Na(kPatchArea, 0);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> inv_var(0);
  for (int c = 0; c < 4; ++c) {
    const double s = sigma[static_cast<std::size_t>(c)];
    if (!(s > 0.0)) continue;
    Na.conservativeResize(Eigen::NoChange, Na.cols() + 1);
    Na.col(Na.cols() - 1) = N.col(c);
    inv_var.conservativeResize(inv_var.size() + 1);
    inv_var(inv_var.size() - 1) = 1.0 / (s * s);
  }
  if (Na.cols() == 0) return;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4> S = Na.transpose().lazyProduct(Na);
  S.diagonal() += ns * inv_var;
  const Eigen::LDLT<decltype(S)> ldlt(S);
  const Eigen::Matrix<double, MatJ::ColsAtCompileTime, Eigen::Dynamic, 0, MatJ::ColsAtCompileTime,
                      4>
      JN = J.transpose().lazyProduct(Na);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> Nr = Na.transpose().lazyProduct(r);
  H.noalias() -= (JN * ldlt.solve(JN.transpose())) / ns;
  g.noalias() -= (JN * ldlt.solve(Nr)) / ns;
  cost -= Nr.dot(ldlt.solve(Nr)) / ns;
}

}  // namespace fire_livwo
