// The LiDAR–inertial–visual odometry's single template instance (see liv_odometry.hpp).
#include <fire_livwo/fusion/liv_odometry.hpp>

#include <stdexcept>

namespace fire_livwo {

template class Odometry<LivState, LidarChannel<LivState>, CameraChannel<LivState>>;

namespace {
const Pose& checked_extrinsic(const Pose& T_I_L) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("LivOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
  return T_I_L;
}
}  // namespace

LivOdometry::LivOdometry(const LioConfig& config, const CameraChannelConfig& camera,
                         const CameraRig& rig)
    : Base(config, LidarChannel<LivState>(config.lidar, checked_extrinsic(rig.T_I_L)),
           CameraChannel<LivState>(camera, rig)) {}

}  // namespace fire_livwo
