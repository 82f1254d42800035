#pragma once
/// @file A 3×3 symmetric covariance stored in six floats (24 bytes instead of 72), for map points.

#include <Eigen/Core>
#include <array>

namespace fire_livwo {
namespace detail {

/// Upper triangle (xx, xy, xz, yy, yz, zz) of a symmetric 3×3 matrix in single precision. Float is
/// ample for a covariance (7 significant digits against σ known to a few percent).
struct CompactCovariance {
  std::array<float, 6> v{};  ///< xx, xy, xz, yy, yz, zz

  /// Packs the upper triangle of `m` (assumed symmetric).
  static CompactCovariance from(const Eigen::Matrix3d& m) {
    CompactCovariance c;
    c.v = {static_cast<float>(m(0, 0)), static_cast<float>(m(0, 1)), static_cast<float>(m(0, 2)),
           static_cast<float>(m(1, 1)), static_cast<float>(m(1, 2)), static_cast<float>(m(2, 2))};
    return c;
  }
  /// The full symmetric matrix in double precision.
  Eigen::Matrix3d matrix() const {
    Eigen::Matrix3d m;
    m << v[0], v[1], v[2],  //
        v[1], v[3], v[4],   //
        v[2], v[4], v[5];
    return m;
  }
};

/// Covariance as a double matrix: identity for Eigen::Matrix3d, unpacking for CompactCovariance.
inline const Eigen::Matrix3d& as_matrix(const Eigen::Matrix3d& m) { return m; }
/// Covariance as a double matrix: identity for Eigen::Matrix3d, unpacking for CompactCovariance.
inline Eigen::Matrix3d as_matrix(const CompactCovariance& c) { return c.matrix(); }

}  // namespace detail
}  // namespace fire_livwo
