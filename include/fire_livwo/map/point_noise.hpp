#pragma once
/// @file Measurement covariance of LiDAR and radar points, and its propagation into the world
/// frame.
///
/// A sensor measures a point p_S = r·u (range r, unit bearing u). Its covariance in the sensor
/// frame comes from the sensor's range and angle noise (paper §V-A-1; VoxelMap's `calcBodyCov`);
/// the world point p_G = R_G_I (R_I_S p_S + p_I_S) + p_G_I adds the uncertainty of the body pose
/// (right perturbation R_G_I ⊞ δθ = R_G_I·Exp(δθ), docs/conventions.md):
///   Σ_G = R_G_S Σ_S R_G_Sᵀ + J Σ_pose Jᵀ,  J = [−R_G_I [p_I]×,  I₃]   (pose error order (δθ, δp)).
/// to_world() keeps the two terms apart (MapPoint::cov_G, MapPoint::cov_pose_G): the first is
/// independent between points, the second common to every point of the scan. The scan's attitude
/// error also tilts or turns whatever is built from it: MapPoint::cov_rot_G (Σ_φφ of δφ = R_G_I δθ)
/// and MapPoint::cov_rot_pos_G (Cov(δφ, J δx)) carry it, so that a later scan matched against the
/// map knows the map's rotation error as well as its offset (fusion/lidar_channel.hpp).

#include <Eigen/Core>
#include <cmath>

#include <fire_livwo/core/detail/require.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/map/map_point.hpp>

namespace fire_livwo {

namespace detail {
/// Degrees to radians.
inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}  // namespace detail

/// LiDAR noise: independent range noise and isotropic bearing (beam direction) noise.
/// Defaults after FAST-LIVO2's avia.yaml (range 0.02 m, bearing 0.05°).
struct LidarNoiseModel {
  /// Source tag written into the map points this model produces.
  static constexpr PointSource kSource = PointSource::kLidar;
  double range_sigma_m = 0.02;      ///< 1σ range noise (m)
  double bearing_sigma_deg = 0.05;  ///< 1σ beam-direction noise, each of the two axes (deg)

  /// Throws std::invalid_argument naming the key and value if a σ is negative or not finite.
  void validate() const {
    detail::require(std::isfinite(range_sigma_m) && range_sigma_m >= 0.0, "LidarNoiseModel",
                    "range_sigma_m", range_sigma_m, "must be finite and >= 0");
    detail::require(std::isfinite(bearing_sigma_deg) && bearing_sigma_deg >= 0.0, "LidarNoiseModel",
                    "bearing_sigma_deg", bearing_sigma_deg, "must be finite and >= 0");
  }

  /// Covariance (m²) of the sensor-frame point `p_S` (r = |p_S| > 0):
  /// σ_r² u uᵀ + r² σ_b² (I − u uᵀ), u = p_S / r.
  Eigen::Matrix3d covariance(const Eigen::Vector3d& p_S) const {
    const double r = p_S.norm();
    const Eigen::Vector3d u = p_S / r;
    const double sb = bearing_sigma_deg * detail::kDegToRad * r;
    const Eigen::Matrix3d uu = u * u.transpose();
    return range_sigma_m * range_sigma_m * uu + sb * sb * (Eigen::Matrix3d::Identity() - uu);
  }
};

/// 4D radar noise: range, azimuth and elevation noise in the sensor's spherical coordinates
/// (x forward, y left, z up; azimuth about z, elevation from the x–y plane). Radar angles are
/// one to two orders of magnitude worse than LiDAR bearings; the defaults are typical of an
/// automotive 4D imaging radar (Oculii Eagle class: ~1° azimuth, ~2° elevation, ~0.1 m range).
struct RadarNoiseModel {
  /// Source tag written into the map points this model produces.
  static constexpr PointSource kSource = PointSource::kRadar;
  double range_sigma_m = 0.1;        ///< 1σ range noise (m)
  double azimuth_sigma_deg = 1.0;    ///< 1σ azimuth noise (deg)
  double elevation_sigma_deg = 2.0;  ///< 1σ elevation noise (deg)

  /// Throws std::invalid_argument naming the key and value if a σ is negative or not finite.
  void validate() const {
    detail::require(std::isfinite(range_sigma_m) && range_sigma_m >= 0.0, "RadarNoiseModel",
                    "range_sigma_m", range_sigma_m, "must be finite and >= 0");
    detail::require(std::isfinite(azimuth_sigma_deg) && azimuth_sigma_deg >= 0.0, "RadarNoiseModel",
                    "azimuth_sigma_deg", azimuth_sigma_deg, "must be finite and >= 0");
    detail::require(std::isfinite(elevation_sigma_deg) && elevation_sigma_deg >= 0.0,
                    "RadarNoiseModel", "elevation_sigma_deg", elevation_sigma_deg,
                    "must be finite and >= 0");
  }

  /// Covariance (m²) of the sensor-frame point `p_S` (r = |p_S| > 0): J diag(σ_r², σ_az², σ_el²) Jᵀ
  /// with J = ∂p/∂(r, az, el) of p = r (cos el cos az, cos el sin az, sin el).
  Eigen::Matrix3d covariance(const Eigen::Vector3d& p_S) const {
    const double r = p_S.norm();
    const double rho = std::hypot(p_S.x(), p_S.y());
    const double az = std::atan2(p_S.y(), p_S.x());
    const double el = std::atan2(p_S.z(), rho);
    const double ca = std::cos(az), sa = std::sin(az), ce = std::cos(el), se = std::sin(el);
    Eigen::Matrix3d J;
    J.col(0) << ce * ca, ce * sa, se;
    J.col(1) << -r * ce * sa, r * ce * ca, 0.0;
    J.col(2) << -r * se * ca, -r * se * sa, r * ce;
    const Eigen::Vector3d var(range_sigma_m * range_sigma_m,
                              std::pow(azimuth_sigma_deg * detail::kDegToRad, 2),
                              std::pow(elevation_sigma_deg * detail::kDegToRad, 2));
    return J * var.asDiagonal() * J.transpose();
  }
};

/// Where a scan was taken: body pose T_G_I with its covariance, and the sensor extrinsic T_I_S.
struct ScanPose {
  Eigen::Matrix3d R_G_I = Eigen::Matrix3d::Identity();  ///< body orientation in G
  Eigen::Vector3d p_G_I = Eigen::Vector3d::Zero();      ///< body position in G (m)
  /// Covariance of the body pose error, order (δθ [rad], δp [m]), right perturbation of R_G_I.
  Eigen::Matrix<double, 6, 6> cov_pose = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix3d R_I_S = Eigen::Matrix3d::Identity();  ///< sensor orientation in the body frame
  Eigen::Vector3d p_I_S = Eigen::Vector3d::Zero();      ///< sensor position in the body frame (m)
};

namespace detail {
/// to_world() with the per-scan products done once (R_G_S, the sensor origin in G, whether the
/// pose covariance is zero): what VoxelMap::insert_scan calls per point.
class ScanToWorld {
 public:
  explicit ScanToWorld(const ScanPose& pose)
      : pose_(&pose),
        R_G_S_(pose.R_G_I * pose.R_I_S),
        p_G_S_(pose.R_G_I * pose.p_I_S + pose.p_G_I),
        has_pose_cov_(!pose.cov_pose.isZero(0.0)) {
    if (has_pose_cov_) {
      // δφ = R δθ: K = Cov(δφ, (δθ, δp)) = R [Σ_θθ Σ_θp]; Σ_φφ = K_θ Rᵀ.
      K_ = pose.R_G_I * pose.cov_pose.topRows<3>();
      cov_rot_G_ = K_.leftCols<3>() * pose.R_G_I.transpose();
      cov_rot_G_ = 0.5 * (cov_rot_G_ + cov_rot_G_.transpose()).eval();
    }
  }

  /// The world point of `p_S` with covariance `cov_S` (see to_world()).
  MapPoint operator()(const Eigen::Vector3d& p_S, const Eigen::Matrix3d& cov_S,
                      PointSource source) const {
    MapPoint m;
    m.p_G = R_G_S_ * p_S + p_G_S_;
    m.source = source;
    m.cov_G.noalias() = R_G_S_ * cov_S * R_G_S_.transpose();
    if (has_pose_cov_) {
      const Eigen::Vector3d p_I = pose_->R_I_S * p_S + pose_->p_I_S;
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = -pose_->R_G_I * so3::hat(p_I);
      J.rightCols<3>().setIdentity();
      m.cov_pose_G.noalias() = J * pose_->cov_pose * J.transpose();
      m.cov_rot_G = cov_rot_G_;
      m.cov_rot_pos_G.noalias() = K_ * J.transpose();  // Cov(δφ, J (δθ, δp))
    }
    return m;
  }

 private:
  const ScanPose* pose_;
  Eigen::Matrix3d R_G_S_;
  Eigen::Vector3d p_G_S_;
  bool has_pose_cov_;
  Eigen::Matrix<double, 3, 6> K_ = Eigen::Matrix<double, 3, 6>::Zero();
  Eigen::Matrix3d cov_rot_G_ = Eigen::Matrix3d::Zero();
};
}  // namespace detail

/// World-frame point and covariance of a sensor-frame point `p_S` with sensor covariance `cov_S`
/// taken at `pose` (see the file comment for the propagation): cov_G = R_G_S Σ_S R_G_Sᵀ (sensor
/// only), cov_pose_G = J Σ_pose Jᵀ.
inline MapPoint to_world(const Eigen::Vector3d& p_S, const Eigen::Matrix3d& cov_S,
                         const ScanPose& pose, PointSource source) {
  return detail::ScanToWorld(pose)(p_S, cov_S, source);
}

}  // namespace fire_livwo
