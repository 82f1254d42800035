#pragma once
/// @file Camera intrinsics from an OpenCV calibration file (YAML or XML, read by cv::FileStorage
/// in a compiled source): the keys `image_width`, `image_height`, `camera_matrix` (3×3) and
/// `distortion_coefficients` (plumb-bob k1 k2 p1 p2 [k3]), as cv::calibrateCamera's samples and
/// ROS camera_calibration write them. A matrix is either an `!!opencv-matrix` or a plain map with
/// `rows`, `cols` and `data`.

#include <fire_livwo/sensors/calibration.hpp>

#include <string>

namespace fire_livwo {

/// Loads the intrinsics of `path`.
/// @throws std::runtime_error naming the file when it cannot be opened or parsed;
///         std::invalid_argument naming the file and the key on a missing key, a matrix of the
///         wrong shape, a non-finite or impossible value (size ≤ 0, focal length ≤ 0, skew ≠ 0),
///         or a distortion model this camera does not have (k3 ≠ 0, more than 5 coefficients).
CameraIntrinsics load_opencv_camera_intrinsics(const std::string& path);

}  // namespace fire_livwo
