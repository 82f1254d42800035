// The LiDAR–inertial–wheel odometry's single template instance (see liw_odometry.hpp).
#include <fire_livwo/fusion/liw_odometry.hpp>

#include <stdexcept>

namespace fire_livwo {

template class Odometry<LiwState, LidarChannel<LiwState>, WheelChannel<LiwState>>;

namespace {
const Pose& checked_extrinsic(const Pose& T_I_L) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("LiwOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
  return T_I_L;
}
}  // namespace

LiwOdometry::LiwOdometry(const LioConfig& config, const Pose& T_I_L, const WheelMounting& mount)
    : Base(config, LidarChannel<LiwState>(config.lidar, checked_extrinsic(T_I_L)),
           WheelChannel<LiwState>(config.wheel, mount)) {}

}  // namespace fire_livwo
