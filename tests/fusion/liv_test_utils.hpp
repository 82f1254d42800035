#pragma once
// Helpers for the LIV tests (camera channel over the simulator): the camera rig of a scenario.
#include <fire_livwo/fusion/camera_channel.hpp>
#include <fire_livwo/sim/scenario.hpp>

#include "fusion/lio_test_utils.hpp"

namespace fire_livwo::test {

/// The scenario's camera, camera → IMU and LiDAR → IMU extrinsics (no radar).
inline CameraRig camera_rig_of(const Scenario& sc) {
  CameraRig rig;
  rig.intrinsics = sc.calibration.camera;
  rig.T_I_C = pose_of(sc.calibration.T_I_C);
  rig.T_I_L = pose_of(sc.calibration.T_I_L);
  return rig;
}

}  // namespace fire_livwo::test
