// Downstream use of the installed package: an 18-DoF filter, one IMU step and one update.
#include <fire_livwo/core.hpp>
#include <fire_livwo/factors/position_factor.hpp>

#include <cstdio>

int main() {
  namespace fl = fire_livwo;
  fl::IteratedEskf<fl::NavState> filter(fl::NavState{}, fl::NavState::Covariance::Identity() * 1e-2);
  const auto pred = filter.predict(fl::ImuProcessModel{},
                                   fl::ImuInput::held(fl::Vec3d::Zero(), fl::Vec3d(0, 0, 9.81)), 0.005);
  const fl::PositionFactor fix(fl::Vec3d(0.1, 0.0, 0.0), Eigen::Matrix3d::Identity() * 1e-4);
  const auto res = filter.update(fl::IeskfOptions{}, fix);
  std::printf("fire_livwo %s: predicted=%d updated=%d iterations=%d x=%.4f\n", fl::kVersionString,
              pred.applied(), res.updated, res.iterations,
              filter.state().get<fl::nav::p_G_I>().x());
  return (pred.applied() && res.updated && filter.state().get<fl::nav::p_G_I>().x() > 0.09) ? 0 : 1;
}
