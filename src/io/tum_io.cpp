// TUM trajectory files (see tum_io.hpp).
#include <fire_livwo/io/tum_io.hpp>

#include <cmath>
#include <stdexcept>

#include "text_util.hpp"

namespace fire_livwo {

StampedTrajectory read_tum(const std::string& path) {
  using namespace io_detail;
  std::ifstream in = open_in(path, "TUM trajectory");
  StampedTrajectory out;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    const auto fields = split(text, ' ', true);
    if (fields.size() != 8) {
      throw std::runtime_error(line_error(path, line_no, line,
                                          "expected 8 numbers 't x y z qx qy qz qw', found " +
                                              std::to_string(fields.size()) + " fields"));
    }
    double v[8];
    for (std::size_t i = 0; i < 8; ++i) {
      if (!parse_double(fields[i], v[i]) || !std::isfinite(v[i])) {
        throw std::runtime_error(line_error(path, line_no, line,
                                            "field " + std::to_string(i + 1) + " ('" +
                                                std::string(fields[i]) +
                                                "') is not a finite number"));
      }
    }
    StampedPose pose;
    pose.t = v[0];
    pose.p_G_I = Eigen::Vector3d(v[1], v[2], v[3]);
    pose.q_G_I = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);  // (w, x, y, z)
    const double n = pose.q_G_I.norm();
    if (!(n > 1e-6)) {
      throw std::runtime_error(line_error(path, line_no, line, "the quaternion is zero"));
    }
    if (std::abs(n - 1.0) > 1e-12) pose.q_G_I.normalize();
    if (!out.empty() && !(pose.t > out.back().t)) {
      throw std::runtime_error(
          line_error(path, line_no, line,
                     "stamp " + format_double(pose.t) + " is not after the previous stamp " +
                         format_double(out.back().t) + " (stamps must increase)"));
    }
    out.push_back(pose);
  }
  if (in.bad()) throw std::runtime_error("reading TUM trajectory '" + path + "' failed");
  return out;
}

void write_tum(const std::string& path, const StampedTrajectory& trajectory) {
  using namespace io_detail;
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& p = trajectory[i];
    if (!std::isfinite(p.t) || !p.p_G_I.allFinite() || !p.q_G_I.coeffs().allFinite()) {
      throw std::runtime_error("write_tum '" + path + "': pose " + std::to_string(i) +
                               " has a non-finite value");
    }
    if (i > 0 && !(trajectory[i].t > trajectory[i - 1].t)) {
      throw std::runtime_error("write_tum '" + path + "': pose " + std::to_string(i) +
                               " has stamp " + format_double(trajectory[i].t) +
                               ", not after the previous stamp " +
                               format_double(trajectory[i - 1].t));
    }
  }
  std::ofstream out = open_out(path, "TUM trajectory");
  out << "# t x y z qx qy qz qw  (pose of I in G; stamp [s], position [m], quaternion R_G_I)\n";
  std::string line;
  for (const StampedPose& p : trajectory) {
    const Eigen::Quaterniond& q = p.q_G_I;
    const double v[8] = {p.t, p.p_G_I.x(), p.p_G_I.y(), p.p_G_I.z(), q.x(), q.y(), q.z(), q.w()};
    line.clear();
    for (int i = 0; i < 8; ++i) {
      if (i) line += ' ';
      line += format_double(v[i]);
    }
    line += '\n';
    out << line;
  }
  close_out(out, path);
}

}  // namespace fire_livwo
