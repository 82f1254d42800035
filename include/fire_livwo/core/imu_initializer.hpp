#pragma once
/// @file Static IMU initialisation: gravity direction and magnitude, gyro bias, accelerometer units,
/// from a window of samples taken while the platform stands still (FAST-LIO2 averages 10–30).

#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/so3.hpp>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <deque>
#include <stdexcept>
#include <string>

namespace fire_livwo {

/// Options of ImuInitializer (units in the names).
struct ImuInitializerOptions {
  int window_samples = 100;          ///< samples averaged (0.5 s at 200 Hz)
  double max_gyro_std_rad_s = 0.02;  ///< per-axis std above which the window is "moving"
  double max_acc_std_m_s2 = 0.15;    ///< per-axis std (after unit scaling) above which "moving"
  double gravity_m_s2 = 9.81;        ///< nominal gravity used for g_G and for the unit check
  /// Accept accelerometers that report in g (Livox AVIA): |ā| ≈ 1 is scaled by gravity_m_s2.
  bool accept_g_units = true;

  /// Throws std::invalid_argument naming the key and the value.
  void validate() const {
    if (window_samples < 2) {
      throw std::invalid_argument("ImuInitializerOptions.window_samples must be >= 2, got " +
                                  std::to_string(window_samples));
    }
    if (!(max_gyro_std_rad_s > 0.0)) {
      throw std::invalid_argument("ImuInitializerOptions.max_gyro_std_rad_s must be > 0, got " +
                                  std::to_string(max_gyro_std_rad_s));
    }
    if (!(max_acc_std_m_s2 > 0.0)) {
      throw std::invalid_argument("ImuInitializerOptions.max_acc_std_m_s2 must be > 0, got " +
                                  std::to_string(max_acc_std_m_s2));
    }
    if (!(gravity_m_s2 > 0.0)) {
      throw std::invalid_argument("ImuInitializerOptions.gravity_m_s2 must be > 0, got " +
                                  std::to_string(gravity_m_s2));
    }
  }
};

/// State of the initialiser after a sample.
enum class ImuInitStatus {
  kCollecting,  ///< window not full yet
  kMoving,      ///< window full but not static; keeps sliding
  kBadUnits,    ///< |ā| matches neither m/s² nor g units
  kReady,       ///< result() is valid
};

/// What the static initialisation found.
struct ImuInitialization {
  double t = 0.0;                                  ///< stamp of the last sample of the window [s]
  Mat3d R_G_I = Mat3d::Identity();                 ///< gravity-aligned attitude, yaw = 0
  Vec3d gyro_bias = Vec3d::Zero();                 ///< mean ω [rad/s]
  Vec3d gravity_G = Vec3d(0.0, 0.0, -9.81);        ///< g_G [m/s²]
  double acc_unit_scale = 1.0;                     ///< multiply raw acc by this to get m/s²
  double measured_gravity_m_s2 = 0.0;              ///< |ā| after unit scaling
  Vec3d gyro_std = Vec3d::Zero();                  ///< per-axis std in the window [rad/s]
  Vec3d acc_std = Vec3d::Zero();                   ///< per-axis std in the window [m/s²]

  /// The navigation state at rest at the origin.
  NavState state() const {
    NavState x;
    x.get<nav::R_G_I>() = R_G_I;
    x.get<nav::b_g>() = gyro_bias;
    x.get<nav::g_G>() = gravity_G;
    return x;
  }
};

/// Rotation R with R·a/|a| = b/|b| of least angle (axis a × b); antiparallel vectors turn about an
/// axis perpendicular to a.
inline Mat3d rotation_between(const Vec3d& a, const Vec3d& b) {
  const Vec3d ua = a.normalized();
  const Vec3d ub = b.normalized();
  const Vec3d axis = ua.cross(ub);
  const double s = axis.norm();
  const double c = ua.dot(ub);
  if (s < 1e-12) {
    if (c > 0.0) return Mat3d::Identity();
    Vec3d perp = ua.cross(Vec3d::UnitX());
    if (perp.norm() < 1e-6) perp = ua.cross(Vec3d::UnitY());
    return so3::Exp(so3::kPi * perp.normalized());
  }
  return so3::Exp(std::atan2(s, c) / s * axis);
}

/// Sliding-window static initialiser. Feed samples until add() returns kReady.
class ImuInitializer {
 public:
  /// Validates the options (throws std::invalid_argument).
  explicit ImuInitializer(const ImuInitializerOptions& options = ImuInitializerOptions{})
      : options_(options) {
    options_.validate();
  }

  /// Adds one sample. Non-finite samples and stamps that do not increase are skipped and
  /// counted (skipped_samples()); they never enter the averages.
  ImuInitStatus add(const ImuSample& s) {
    if (!std::isfinite(s.t) || !s.gyro.allFinite() || !s.acc.allFinite() ||
        (!window_.empty() && !(s.t > window_.back().t))) {
      ++skipped_;
      return status_;
    }
    window_.push_back(s);
    if (window_.size() > static_cast<std::size_t>(options_.window_samples)) window_.pop_front();
    if (window_.size() < static_cast<std::size_t>(options_.window_samples)) {
      return status_ = ImuInitStatus::kCollecting;
    }
    return status_ = evaluate();
  }

  /// Latest status.
  ImuInitStatus status() const { return status_; }
  /// The initialisation; meaningful when status() == kReady.
  const ImuInitialization& result() const { return result_; }
  /// Samples rejected as non-finite or out of order.
  int skipped_samples() const { return skipped_; }

 private:
  ImuInitStatus evaluate() {
    const double n = static_cast<double>(window_.size());
    Vec3d mg = Vec3d::Zero(), ma = Vec3d::Zero();
    for (const ImuSample& s : window_) {
      mg += s.gyro;
      ma += s.acc;
    }
    mg /= n;
    ma /= n;
    Vec3d vg = Vec3d::Zero(), va = Vec3d::Zero();
    for (const ImuSample& s : window_) {
      vg += (s.gyro - mg).cwiseAbs2();
      va += (s.acc - ma).cwiseAbs2();
    }
    const double norm = ma.norm();
    double scale = 1.0;
    const double g = options_.gravity_m_s2;
    if (std::abs(norm - g) < 0.15 * g) {
      scale = 1.0;
    } else if (options_.accept_g_units && std::abs(norm - 1.0) < 0.15) {
      scale = g;
    } else {
      return ImuInitStatus::kBadUnits;
    }
    result_.gyro_std = (vg / (n - 1.0)).cwiseSqrt();
    result_.acc_std = (va / (n - 1.0)).cwiseSqrt() * scale;
    if (result_.gyro_std.maxCoeff() > options_.max_gyro_std_rad_s ||
        result_.acc_std.maxCoeff() > options_.max_acc_std_m_s2) {
      return ImuInitStatus::kMoving;
    }
    result_.t = window_.back().t;
    result_.acc_unit_scale = scale;
    result_.measured_gravity_m_s2 = norm * scale;
    result_.gyro_bias = mg;
    // At rest the accelerometer measures −g in the body frame: it points "up" (+z of G).
    result_.R_G_I = rotation_between(ma, Vec3d::UnitZ());
    result_.gravity_G = Vec3d(0.0, 0.0, -g);
    return ImuInitStatus::kReady;
  }

  ImuInitializerOptions options_;
  std::deque<ImuSample> window_;
  ImuInitialization result_;
  ImuInitStatus status_ = ImuInitStatus::kCollecting;
  int skipped_ = 0;
};

}  // namespace fire_livwo
