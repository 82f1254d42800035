#pragma once
/// @file The degeneracy-aware update of a geometric channel (solution remapping, Zhang, Kaess &
/// Singh, ICRA 2016; X-ICP, Tuna et al. 2023), in information form and per direction.
///
/// A geometric channel (LiDAR, radar point-to-plane) reduces its rows to a 6×6 pose block
/// H = [H_rr H_rp; H_pr H_pp] over (δθ, δp). What the data says about translation with the
/// rotation free, and about rotation with the translation free, are the Schur complements
///   S_p = H_pp − H_pr H_rr⁺ H_rp = V_p Λ_p V_pᵀ,   S_r = H_rr − H_rp H_pp⁺ H_pr = V_r Λ_r V_rᵀ.
/// Within each block the unit is one (1/m², 1/rad²), so directions with
/// λ ≥ max(λ_abs, λ_max / s_th) are kept (λ_abs for rotation is λ_abs·L²: a rotation error of
/// δθ moves points at the characteristic range L by L·δθ). The dropped translation directions
/// d and rotation axes a are projected out of the rows exactly,
///   P = blkdiag(I − Σ a aᵀ, I − Σ d dᵀ),   H' = P H P,   g' = P g,
/// so a pure translation along d (a corridor's axis) receives no information at all — a 6-D
/// eigenvector with a little rotation in it would leak the strong directions' information into
/// the axis frame after frame. The dropped directions keep the IMU-propagated uncertainty of the
/// prior (so a later constraint, wheel NHC for instance, has an honest σ to shrink). The subspace
/// is chosen once per frame, at the predicted state, so the iterations of one update solve one
/// consistent problem.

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
  /// s_th: directions whose eigenvalue is below λ_max / s_th of their block (translation or
  /// rotation) are dropped (dimensionless).
  double max_eigenvalue_ratio = 1000.0;
  /// λ_abs (1/m²): translation directions with less information are dropped whatever λ_max is
  /// (one frame pins them down worse than 1/√λ_abs metres; default 0.1 m); rotation axes with
  /// less than λ_abs·L² (1/rad²).
  double min_eigenvalue = 100.0;
  /// Hysteresis of a dropped translation direction: it stays dropped (followed frame to frame)
  /// until the information along it exceeds release_ratio × the keep threshold for
  /// release_frames frames in a row — a corridor's axis must not flicker in and out, each
  /// flicker handing the filter a burst of information from a map built while it drifted.
  double release_ratio = 4.0;
  int release_frames = 10;  ///< see release_ratio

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
    detail::require(std::isfinite(release_ratio) && release_ratio >= 1.0, kOwner, "release_ratio",
                    release_ratio, "must be finite and >= 1");
    detail::require(release_frames >= 0, kOwner, "release_frames", release_frames, "must be >= 0");
  }
};

/// The projection of one frame's geometric information; see the file comment.
class DegeneracyProjection {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  /// Eigen-analysis of one Schur complement (translation or rotation).
  struct Block {
    Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();       ///< descending (1/m² or 1/rad²)
    Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();  ///< columns, same order
    int dropped = 0;                                             ///< directions projected out
    /// The weakest direction (unit, largest component positive).
    Eigen::Vector3d weakest() const {
      Eigen::Vector3d v = eigenvectors.col(2);
      Eigen::Index i = 0;
      v.cwiseAbs().maxCoeff(&i);
      return v(i) < 0.0 ? Eigen::Vector3d(-v) : v;
    }
  };

  /// The identity projection (nothing dropped).
  DegeneracyProjection() = default;

  /// Chooses the dropped directions from the pose information H (order δθ [rad], δp [m]);
  /// `range_m` (> 0) is L when config.characteristic_range_m is 0. With `config.enabled` false,
  /// or a non-finite H, the projection is the identity (the analysis is still reported when H
  /// is finite).
  static DegeneracyProjection from_information(const Matrix6& H,
                                               const DegeneracyAwareConfig& config,
                                               double range_m = 10.0) {
    DegeneracyProjection p;
    const double L = config.characteristic_range_m > 0.0 ? config.characteristic_range_m
                                                         : (range_m > 0.0 ? range_m : 10.0);
    p.range_m_ = L;
    if (!H.allFinite()) return p;
    const Matrix6 Hs = 0.5 * (H + H.transpose());
    const Eigen::Matrix3d H_rr = Hs.topLeftCorner<3, 3>(), H_pp = Hs.bottomRightCorner<3, 3>();
    const Eigen::Matrix3d H_rp = Hs.topRightCorner<3, 3>();
    const Eigen::Matrix3d S_p = H_pp - H_rp.transpose() * pseudo_inverse(H_rr) * H_rp;
    const Eigen::Matrix3d S_r = H_rr - H_rp * pseudo_inverse(H_pp) * H_rp.transpose();
    p.translation_ = analyse(S_p);
    p.rotation_ = analyse(S_r);
    p.analysed_ = true;
    if (!config.enabled) return p;
    p.S_p_ = S_p;
    p.keep_from_p_ = keep_threshold(p.translation_, config.min_eigenvalue, config);
    p.P_p_ = keep(p.translation_, p.keep_from_p_);
    p.P_r_ = keep(p.rotation_, keep_threshold(p.rotation_, config.min_eigenvalue * L * L, config));
    p.assemble();
    return p;
  }

  /// Information (1/m²) the translation Schur complement holds along the unit direction d.
  double translation_information(const Eigen::Vector3d& d) const { return d.dot(S_p_ * d); }
  /// The keep threshold of the translation block, max(λ_abs, λ_max / s_th) (1/m²).
  double translation_threshold() const { return keep_from_p_; }
  /// True when the unit direction d lies (within ~25°) in the dropped translation subspace.
  bool drops_translation(const Eigen::Vector3d& d) const {
    return translation_.dropped > 0 && (d - P_p_ * d).norm() > 0.9;
  }
  /// Drops the unit translation direction d as well (hysteresis of a held direction).
  void force_drop_translation(const Eigen::Vector3d& d) {
    const Eigen::Vector3d k = P_p_ * d;
    if (!(k.norm() > 1e-9)) return;
    P_p_ -= (k / k.norm()) * (k / k.norm()).transpose();
    ++translation_.dropped;
    translation_.eigenvectors.col(2) = d;  // report the held direction as the weakest
    assemble();
  }

  /// H' = P H P.
  Matrix6 project_information(const Matrix6& H) const {
    return identity_ ? H : Matrix6(P_ * H * P_);
  }
  /// g' = P g.
  Vector6 project_gradient(const Vector6& g) const { return identity_ ? g : Vector6(P_ * g); }

  /// Directions dropped (translation + rotation).
  int dropped() const { return translation_.dropped + rotation_.dropped; }
  /// Directions kept (6: nothing dropped).
  int kept() const { return 6 - dropped(); }
  /// True when at least one direction was dropped.
  bool degenerate() const { return dropped() > 0; }
  /// Translation analysis (S_p, frame G).
  const Block& translation() const { return translation_; }
  /// Rotation analysis (S_r, body frame).
  const Block& rotation() const { return rotation_; }
  /// (weakest rotation axis, weakest translation direction), each unit.
  Vector6 weakest_direction() const {
    Vector6 v;
    v << rotation_.weakest(), translation_.weakest();
    return v;
  }
  /// λ_max / λ_min of the translation block (+∞ without information).
  double condition() const {
    const double lmin = std::max(translation_.eigenvalues(2), 0.0);
    return lmin > 0.0 ? translation_.eigenvalues(0) / lmin
                      : std::numeric_limits<double>::infinity();
  }
  /// The projector P (identity when nothing is dropped).
  const Matrix6& projector() const { return P_; }
  /// The characteristic range L used (m).
  double range_m() const { return range_m_; }
  /// Writes the decision into a channel's report (ChannelReport: dropped_directions,
  /// weakest_direction, condition, eigenvalues, range_m).
  template <class Report>
  void describe(Report& report) const {
    report.dropped_directions = dropped();
    report.weakest_direction = weakest_direction();
    report.condition = condition();
    report.eigenvalues << rotation().eigenvalues, translation().eigenvalues;
    report.range_m = range_m();
  }
  /// True when H was finite and analysed.
  bool analysed() const { return analysed_; }

 private:
  static Eigen::Matrix3d pseudo_inverse(const Eigen::Matrix3d& A) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
    const double tol = 1e-12 * std::max(es.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
    Eigen::Vector3d inv = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      if (es.eigenvalues()(k) > tol) inv(k) = 1.0 / es.eigenvalues()(k);
    }
    return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
  }
  static Block analyse(const Eigen::Matrix3d& S) {
    Block b;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (S + S.transpose()));
    for (int k = 0; k < 3; ++k) {  // descending
      b.eigenvalues(k) = es.eigenvalues()(2 - k);
      b.eigenvectors.col(k) = es.eigenvectors().col(2 - k);
    }
    return b;
  }
  void assemble() {
    identity_ = translation_.dropped + rotation_.dropped == 0;
    if (identity_) {
      P_.setIdentity();
      return;
    }
    P_.setZero();
    P_.topLeftCorner<3, 3>() = P_r_;
    P_.bottomRightCorner<3, 3>() = P_p_;
  }
  static double keep_threshold(const Block& b, double lambda_abs,
                               const DegeneracyAwareConfig& config) {
    return std::max(lambda_abs, std::max(b.eigenvalues(0), 0.0) / config.max_eigenvalue_ratio);
  }
  static Eigen::Matrix3d keep(Block& b, double keep_from) {
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    b.dropped = 0;
    for (int k = 0; k < 3; ++k) {
      if (!(b.eigenvalues(k) >= keep_from && b.eigenvalues(k) > 0.0)) {
        P -= b.eigenvectors.col(k) * b.eigenvectors.col(k).transpose();
        ++b.dropped;
      }
    }
    return P;
  }

  Block translation_, rotation_;
  Eigen::Matrix3d S_p_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d P_p_ = Eigen::Matrix3d::Identity(), P_r_ = Eigen::Matrix3d::Identity();
  double keep_from_p_ = 0.0;
  Matrix6 P_ = Matrix6::Identity();
  double range_m_ = 0.0;
  bool identity_ = true;
  bool analysed_ = false;
};

}  // namespace fire_livwo
