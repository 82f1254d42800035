// The LiDAR–radar–inertial odometry's single template instance (see radar_odometry.hpp).
#include <fire_livwo/fusion/radar_odometry.hpp>

#include <stdexcept>

namespace fire_livwo {

template class Odometry<NavState, LidarChannel<NavState>, RadarPointChannel<NavState>,
                        DopplerChannel<NavState>>;

namespace {
const LioConfig& checked(const LioConfig& c) {
  c.validate();  // names the key before the front end is built from it
  return c;
}
const Pose& checked_extrinsic(const Pose& T_I_L) {
  if (!T_I_L.R.allFinite() || !T_I_L.p.allFinite()) {
    throw std::invalid_argument("LivrOdometry: the LiDAR extrinsic T_I_L is not finite");
  }
  return T_I_L;
}
}  // namespace

LivrOdometry::LivrOdometry(const LioConfig& config, const Pose& T_I_L, const RadarMounting& mount)
    : LivrOdometry(config, T_I_L, mount,
                   std::make_shared<RadarFrameProcessor>(checked(config).radar)) {}

LivrOdometry::LivrOdometry(const LioConfig& config, const Pose& T_I_L, const RadarMounting& mount,
                           const std::shared_ptr<RadarFrameProcessor>& front_end)
    : Base(config, LidarChannel<NavState>(config.lidar, checked_extrinsic(T_I_L)),
           RadarPointChannel<NavState>(front_end, mount),
           DopplerChannel<NavState>(front_end, mount)) {}

}  // namespace fire_livwo
