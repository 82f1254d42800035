#pragma once
/// @file The pose error a scan inherits from the fitting error of the map planes it matched.
///
/// A plane's fit (n, q) has an error ε ~ N(0, Σ_nq) (map/plane.hpp) that is the SAME for every
/// point matched with that plane, in this frame and in every later frame until the plane is
/// refitted. Weighting each point with σ² = J_nq Σ_nq J_nqᵀ + σ²_sensor as if the plane term were
/// independent lets k points on one plane (and the next frames on the same plane) average that
/// error down, so the attitude and position σ fall far below what the map can tell. Here the
/// plane errors are propagated to the pose instead: a point's residual moves by
/// δr_i = a_iᵀ ε_j, a_i = [p_i − q_j; −n_j] (the J of point_to_plane_variance), the least-squares
/// pose step by Λ⁻¹ Σ_i w_i J_i a_iᵀ ε_j, so
///   C_plane = Λ⁺ (Σ_j B_j Σ_nq,j B_jᵀ) Λ⁺,   B_j = Σ_{i ∈ plane j} w_i J_i a_iᵀ,  Λ = Σ_i w_i J_i
///   J_iᵀ,
/// a 6×6 covariance over the filter's pose error (δθ, δp) that joins the map's common error
/// (fusion/lidar_channel.hpp: inherited for position, Woodbury-marginalised for the tilt).
/// Λ⁺ is the pseudo-inverse over the directions the scan constrains (eigenvalues above
/// `relative_floor` × the largest): a direction the geometry does not see gets no plane error,
/// the degeneracy projection already keeps its prior there.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <vector>

namespace fire_livwo {

/// Accumulates per-plane B_j over one frame's matches, then gives C_plane.
class PlaneFitError {
 public:
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Vector6 = Eigen::Matrix<double, 6, 1>;

  /// Forgets the previous frame.
  void clear() {
    index_.clear();
    planes_.clear();
  }

  /// One match: the row J (6, over δθ, δp, unwhitened), its weight w = 1/σ², the point p_G and
  /// the plane (n, q, Σ_nq). Planes are told apart by their centre (a fitted centre is unique).
  void add(const Vector6& J, double w, const Eigen::Vector3d& p_G, const Eigen::Vector3d& n,
           const Eigen::Vector3d& q, const Matrix6& cov_nq) {
    Vector6 a;
    a.head<3>() = p_G - q;
    a.tail<3>() = -n;
    const Key key = key_of(q);
    auto it = index_.find(key);
    if (it == index_.end()) {
      it = index_.emplace(key, planes_.size()).first;
      planes_.push_back(PlaneTerm{Matrix6::Zero(), cov_nq});
    }
    planes_[it->second].B.noalias() += (w * J) * a.transpose();
  }

  /// Planes seen since clear().
  std::size_t planes() const { return planes_.size(); }

  /// C_plane for the information Λ = Σ w J Jᵀ of the same matches (see the file comment).
  Matrix6 covariance(const Matrix6& information, double relative_floor = 1e-6) const {
    Matrix6 M = Matrix6::Zero();
    for (const PlaneTerm& p : planes_) M.noalias() += p.B * p.cov * p.B.transpose();
    const Eigen::SelfAdjointEigenSolver<Matrix6> es(0.5 * (information + information.transpose()));
    if (es.info() != Eigen::Success) return Matrix6::Zero();
    const double floor = relative_floor * es.eigenvalues().maxCoeff();
    Vector6 inv = Vector6::Zero();
    for (int k = 0; k < 6; ++k) {
      if (es.eigenvalues()(k) > floor && floor > 0.0) inv(k) = 1.0 / es.eigenvalues()(k);
    }
    const Matrix6 L_pinv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    const Matrix6 C = L_pinv * M * L_pinv;
    return 0.5 * (C + C.transpose());
  }

 private:
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ull ^
                                      (k.y + 0x7F4A7C159E3779B9ull) * 31u ^
                                      k.z * 0xC2B2AE3D27D4EB4Full);
    }
  };
  struct PlaneTerm {
    Matrix6 B;
    Matrix6 cov;
  };
  static Key key_of(const Eigen::Vector3d& q) {
    Key k{};
    std::memcpy(&k.x, &q.x(), sizeof(double));
    std::memcpy(&k.y, &q.y(), sizeof(double));
    std::memcpy(&k.z, &q.z(), sizeof(double));
    return k;
  }

  std::unordered_map<Key, std::size_t, KeyHash> index_;
  std::vector<PlaneTerm> planes_;
};

}  // namespace fire_livwo
