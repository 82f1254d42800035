#pragma once
/// @file Poses typed as text (the `--initial` option of `fire_livwo register`).
///
/// Two forms, numbers separated by spaces and/or commas:
///  - 6 numbers "x y z roll pitch yaw": translation in metres, angles in degrees,
///    R = Rz(yaw)·Ry(pitch)·Rx(roll) (roll about x first, then pitch about y, then yaw about z);
///  - 16 numbers: a 4×4 homogeneous matrix, row-major (as relative.txt files are written). Its
///    last row must be 0 0 0 1 and its rotation block orthonormal to 1e-3; it is
///    re-orthonormalised.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fire_livwo {

/// Parses a pose; throws std::invalid_argument quoting `text` and saying what is wrong.
inline Eigen::Isometry3d parse_pose_text(const std::string& text) {
  std::string t = text;
  for (char& c : t) {
    if (c == ',' || c == ';' || c == '\t' || c == '\n') c = ' ';
  }
  std::istringstream in(t);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double d = 0.0;
    try {
      d = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(d)) {
      throw std::invalid_argument("pose '" + text + "': '" + tok + "' is not a finite number");
    }
    v.push_back(d);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (v.size() == 6) {
    const double deg = M_PI / 180.0;
    T.linear() = (Eigen::AngleAxisd(v[5] * deg, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(v[4] * deg, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(v[3] * deg, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    return T;
  }
  if (v.size() == 16) {
    Eigen::Matrix4d M;
    for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) {
      throw std::invalid_argument("pose '" + text + "': the last row of a 4x4 must be 0 0 0 1");
    }
    const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
        R.determinant() < 0.0) {
      throw std::invalid_argument("pose '" + text + "': the 3x3 block is not a rotation");
    }
    T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
    T.translation() = M.topRightCorner<3, 1>();
    return T;
  }
  throw std::invalid_argument("pose '" + text +
                              "': expected 6 numbers (x y z roll pitch yaw, m and deg)" +
                              " or 16 (a row-major 4x4), got " + std::to_string(v.size()));
}

}  // namespace fire_livwo
