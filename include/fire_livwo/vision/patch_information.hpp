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

/// One patch's linearisation reduced to what its information needs
/// (PhotometricPatchFactor::linearize_gram). Every column of J and of N is a linear map of four
/// per-pixel basis columns B = [(τ/σ) g_u, (τ/σ) g_v, I_l/σ, 1] (g the level-l image gradient):
/// J = B·T_J and N = B·diag(t_N), with t_N = (2^−l, 2^−l, τ, τ/σ). So the 64-row products of
/// add_patch_information reduce to the 5×5 Gram matrix of [B | r] (15 products a pixel instead of
/// the ≈ 100 of forming J, N and their products).
template <int K>
struct PatchGram {
  Eigen::Matrix<double, 5, 5> G = Eigen::Matrix<double, 5, 5>::Zero();    ///< [B | r]ᵀ [B | r]
  Eigen::Matrix<double, 4, K> T_J = Eigen::Matrix<double, 4, K>::Zero();  ///< J = B·T_J
  Eigen::Vector4d t_N = Eigen::Vector4d::Zero();                          ///< N = B·diag(t_N)
};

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

/// The same from a patch's Gram matrix (PatchGram), with the residual first moved to
/// r + J·shift when `shift` is given (a linearisation carried from x* to x). Equal to the 64-row
/// version up to rounding (tests/vision/test_photometric_factor.cpp).
template <int K, class MatH, class VecG>
void add_patch_information(const PatchGram<K>& pg, const PatchNuisanceSigmas& sigma, double ns,
                           Eigen::MatrixBase<MatH>& H, Eigen::MatrixBase<VecG>& g, double& cost,
                           const Eigen::Matrix<double, K, 1>* shift = nullptr) {
  const Eigen::Matrix4d BB = pg.G.template topLeftCorner<4, 4>();
  Eigen::Vector4d Br = pg.G.template topRightCorner<4, 1>();
  double rr = pg.G(4, 4);
  if (shift != nullptr) {  // r' = r + B v, v = T_J·shift
    const Eigen::Vector4d v = pg.T_J * *shift;
    const Eigen::Vector4d BBv = BB * v;
    rr += 2.0 * v.dot(Br) + v.dot(BBv);
    Br += BBv;
  }
  const Eigen::Matrix<double, K, 4> JB = pg.T_J.transpose() * BB;  // Jᵀ B
  H.noalias() += (JB * pg.T_J) / ns;
  g.noalias() += (pg.T_J.transpose() * Br) / ns;
  cost += rr / ns;
  // The nuisance columns kept (σ > 0): Na = B·D, D the kept columns of diag(t_N).
  std::array<int, 4> cols{};
  std::array<double, 4> inv_var{};
  int m = 0;
  for (int c = 0; c < 4; ++c) {
    const double s = sigma[static_cast<std::size_t>(c)];
    if (!(s > 0.0)) continue;
    cols[static_cast<std::size_t>(m)] = c;
    inv_var[static_cast<std::size_t>(m)] = 1.0 / (s * s);
    ++m;
  }
  if (m == 0) return;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4> S(m, m);
  Eigen::Matrix<double, K, Eigen::Dynamic, 0, K, 4> JN(K, m);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> Nr(m);
  for (int i = 0; i < m; ++i) {
    const int ci = cols[static_cast<std::size_t>(i)];
    const double di = pg.t_N(ci);
    for (int j = 0; j < m; ++j) {
      const int cj = cols[static_cast<std::size_t>(j)];
      S(i, j) = di * BB(ci, cj) * pg.t_N(cj);
    }
    S(i, i) += ns * inv_var[static_cast<std::size_t>(i)];
    JN.col(i) = JB.col(ci) * di;
    Nr(i) = di * Br(ci);
  }
  const Eigen::LDLT<decltype(S)> ldlt(S);
  H.noalias() -= (JN * ldlt.solve(JN.transpose())) / ns;
  g.noalias() -= (JN * ldlt.solve(Nr)) / ns;
  cost -= Nr.dot(ldlt.solve(Nr)) / ns;
}

}  // namespace fire_livwo
