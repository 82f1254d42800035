// The radar–inertial odometry's single template instance (see radar_odometry.hpp).
#include <fire_livwo/fusion/radar_odometry.hpp>

namespace fire_livwo {

template class Odometry<NavState, RadarPointChannel<NavState>, DopplerChannel<NavState>>;

namespace {
LioConfig rio_config(LioConfig c) {
  c.tracking.velocity_only_usable = true;
  c.validate();  // names the key before the front end is built from it
  return c;
}
}  // namespace

RioOdometry::RioOdometry(const LioConfig& config, const RadarMounting& mount)
    : RioOdometry(rio_config(config), mount,
                  std::make_shared<RadarFrameProcessor>(rio_config(config).radar)) {}

RioOdometry::RioOdometry(const LioConfig& config, const RadarMounting& mount,
                         const std::shared_ptr<RadarFrameProcessor>& front_end)
    : Base(config, RadarPointChannel<NavState>(front_end, mount),
           DopplerChannel<NavState>(front_end, mount)) {}

}  // namespace fire_livwo
