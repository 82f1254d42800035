// The LiDAR-inertial odometry's single template instance (see lio_odometry.hpp).
#include <fire_livwo/fusion/lio_odometry.hpp>

#include <stdexcept>

namespace fire_livwo {

template class Odometry<NavState, LidarChannel<NavState>>;

namespace {
const Pose& checked_extrinsic(const Pose& T_I_L) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("LioOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
  return T_I_L;
}
}  // namespace

LioOdometry::LioOdometry(const LioConfig& config, const Pose& T_I_L)
    : Base(config, LidarChannel<NavState>(config.lidar, checked_extrinsic(T_I_L))) {}

}  // namespace fire_livwo
