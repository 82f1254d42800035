#pragma once
/// @file The map's error in a channel's information: a channel that measures the pose against a
/// map this filter built (LiDAR planes, visual map points) measures it relative to the poses the
/// map was built from, whose errors the current pose still carries. Two models, shared by the
/// LiDAR channel (lidar_channel.hpp) and the camera channel (camera_channel.hpp), over any block
/// of N state coordinates (the pose, or the pose and the exposure τ):
///
/// - **independent** (an error the prior does not know about): all rows share an error
///   e ~ N(0, P_e); marginalising it replaces R by R + J P_e Jᵀ, i.e. (Woodbury)
///   H ← (I + H P_e)⁻¹ H, g ← (I + H P_e)⁻¹ g — the rows pin the pose to the map, never below P_e.
///   Right for what the filter can know better than the map (the tilt: gravity observes it).
/// - **inherited** (an error the prior already carries): e = e_m + δ, e_m ~ N(0, P_m) the map's,
///   δ what accumulated since (P_δ = P − P_m, clamped to PSD: P_m is a mean over parts of the map
///   built at different times), and the rows measure δ only: δ's posterior is
///   A = (P_δ⁻¹ + Λ)⁻¹ and the pose's P_t = P_m + A, so σ never falls below the map's and grows
///   like an odometry's drift. In the filter's information form that is a measurement with
///   Λ_eff = P_t⁻¹ − P⁻¹ (clamped to PSD) and, at the prior x̂, g_eff = P_t⁻¹ A g (its step
///   −P_t g_eff is δ's, −A g); across iterations g_eff(x) = g_eff(x̂) + Λ_eff d with d = x ⊟ x̂ and
///   g(x̂) = g(x) − Λ d.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace fire_livwo {

/// The independent model: H ← (I + H P_e)⁻¹ H (symmetrised), g ← (I + H P_e)⁻¹ g.
template <int N>
void marginalise_independent_map_error(const Eigen::Matrix<double, N, N>& P_e,
                                       Eigen::Matrix<double, N, N>& H,
                                       Eigen::Matrix<double, N, 1>& g) {
  using Mat = Eigen::Matrix<double, N, N>;
  const Eigen::PartialPivLU<Mat> lu(Mat::Identity() + H * P_e);
  H = lu.solve(H);
  H = 0.5 * (H + H.transpose()).eval();
  g = lu.solve(g);
}

/// The inherited model for one update: prepared once at the prior (x̂, P), applied at every
/// iterate.
template <int N>
class InheritedMapError {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  /// From the prior covariance P of the coordinates and the inherited part P_m of the map's error
  /// (same coordinates). False (and ready() false) when P is not positive definite.
  bool prepare(const Mat& P, const Mat& P_m) {
    ready_ = false;
    const Eigen::LDLT<Mat> ldlt(P);
    if (ldlt.info() != Eigen::Success || !(P.diagonal().minCoeff() > 0.0)) return false;
    P_prior_inv_ = ldlt.solve(Mat::Identity());
    P_inherited_ = P_m;
    const Eigen::SelfAdjointEigenSolver<Mat> es(P - P_m);
    if (es.info() != Eigen::Success) return false;
    P_delta_ = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
               es.eigenvectors().transpose();
    ready_ = P_prior_inv_.allFinite() && P_delta_.allFinite();
    return ready_;
  }

  /// True after a successful prepare().
  bool ready() const { return ready_; }

  /// (H, g) at the iterate, d = x ⊟ x̂, become (Λ_eff, g_eff). Without a positive definite P_t
  /// the rows carry nothing (H = 0, g = 0).
  void apply(const Vec& d, Mat& H, Vec& g) const {
    const Vec g0 = g - H * d;  // the gradient at the prior (linear model)
    Mat A = (Mat::Identity() + P_delta_ * H).partialPivLu().solve(P_delta_);
    A = 0.5 * (A + A.transpose()).eval();
    const Mat P_t = P_inherited_ + A;
    const Eigen::LDLT<Mat> lt(P_t);
    if (lt.info() != Eigen::Success) {
      H.setZero();
      g.setZero();
      return;
    }
    const Mat P_t_inv = lt.solve(Mat::Identity());
    const Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (P_t_inv + P_t_inv.transpose()) -
                                                P_prior_inv_);
    H = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
        es.eigenvectors().transpose();
    g = P_t_inv * (A * g0) + H * d;
  }

  /// P_δ = P − P_m (clamped to PSD).
  const Mat& growth() const { return P_delta_; }

 private:
  Mat P_prior_inv_ = Mat::Zero();
  Mat P_inherited_ = Mat::Zero();
  Mat P_delta_ = Mat::Zero();
  bool ready_ = false;
};

}  // namespace fire_livwo
