// The full system's single template instance (see full_odometry.hpp).
#include <fire_livwo/fusion/full_odometry.hpp>

#include <stdexcept>

namespace fire_livwo {

template class Odometry<FullState, LidarChannel<FullState>, RadarPointChannel<FullState>,
                        DopplerChannel<FullState>, WheelChannel<FullState>,
                        CameraChannel<FullState>>;

namespace {
const LioConfig& checked(const LioConfig& c) {
  c.validate();  // names the key before the radar front end is built from it
  return c;
}
const Pose& checked_extrinsic(const Pose& T_I_L) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("FullOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
  return T_I_L;
}
}  // namespace

FullOdometry::FullOdometry(const LioConfig& config, const CameraChannelConfig& camera,
                           const FullRig& rig)
    : FullOdometry(config, camera, rig,
                   std::make_shared<RadarFrameProcessor>(checked(config).radar)) {}

FullOdometry::FullOdometry(const LioConfig& config, const CameraChannelConfig& camera,
                           const FullRig& rig,
                           const std::shared_ptr<RadarFrameProcessor>& front_end)
    : Base(config, LidarChannel<FullState>(config.lidar, checked_extrinsic(rig.camera.T_I_L)),
           RadarPointChannel<FullState>(front_end, rig.radar),
           DopplerChannel<FullState>(front_end, rig.radar),
           WheelChannel<FullState>(config.wheel, rig.wheel),
           CameraChannel<FullState>(camera, rig.camera)) {}

}  // namespace fire_livwo
