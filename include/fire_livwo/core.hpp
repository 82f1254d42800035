#pragma once
/// @file Everything of the core module: SO(3), manifold states, the iterated ESKF, the IMU model,
/// initialisation, propagation and undistortion.

#include <fire_livwo/core/covariance.hpp>
#include <fire_livwo/core/factor.hpp>
#include <fire_livwo/core/ieskf.hpp>
#include <fire_livwo/core/imu_initializer.hpp>
#include <fire_livwo/core/imu_process_model.hpp>
#include <fire_livwo/core/imu_propagator.hpp>
#include <fire_livwo/core/imu_sample.hpp>
#include <fire_livwo/core/information_accumulator.hpp>
#include <fire_livwo/core/manifold.hpp>
#include <fire_livwo/core/manifold_state.hpp>
#include <fire_livwo/core/navigation_state.hpp>
#include <fire_livwo/core/pose_track.hpp>
#include <fire_livwo/core/so3.hpp>
#include <fire_livwo/core/undistortion.hpp>
#include <fire_livwo/version.hpp>
