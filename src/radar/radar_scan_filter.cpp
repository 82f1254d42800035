// Radar scan preprocessing (radar_scan_filter.hpp).
#include <fire_livwo/radar/radar_scan_filter.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace fire_livwo {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

[[noreturn]] void bad(const char* field, double value, const char* why) {
  throw std::invalid_argument(std::string("RadarFilterConfig: ") + field + " = " +
                              std::to_string(value) + ": " + why);
}

}  // namespace

void validate(const RadarFilterConfig& c) {
  if (!std::isfinite(c.min_range_m) || c.min_range_m < 0.0) {
    bad("min_range_m", c.min_range_m, "must be >= 0");
  }
  if (!(c.max_range_m > c.min_range_m)) {
    bad("max_range_m", c.max_range_m, "must be > min_range_m");
  }
  if (!(c.max_azimuth_deg > 0.0 && c.max_azimuth_deg <= 180.0)) {
    bad("max_azimuth_deg", c.max_azimuth_deg, "must be in (0, 180]");
  }
  if (!(c.max_elevation_deg > 0.0 && c.max_elevation_deg <= 90.0)) {
    bad("max_elevation_deg", c.max_elevation_deg, "must be in (0, 90]");
  }
  if (std::isnan(c.min_power_db)) bad("min_power_db", c.min_power_db, "must be a number");
}

RadarFilterCounts filter_radar_scan(const RadarScan& in, const RadarFilterConfig& c, bool use_power,
                                    RadarScan& out) {
  RadarFilterCounts n;
  n.input = in.points.size();
  out.t = in.t;
  out.points.clear();
  out.points.reserve(in.points.size());
  const double min_r2 = c.min_range_m * c.min_range_m;
  const double max_r2 = c.max_range_m * c.max_range_m;
  const double max_az = c.max_azimuth_deg * kDegToRad;
  const double max_el = c.max_elevation_deg * kDegToRad;
  for (const RadarPoint& q : in.points) {
    if (!q.p_R.allFinite() || !std::isfinite(q.doppler) || (use_power && !std::isfinite(q.power))) {
      ++n.non_finite;
      continue;
    }
    const Eigen::Vector3d p = q.p_R.cast<double>();
    const double r2 = p.squaredNorm();
    if (r2 < min_r2 || r2 > max_r2 || r2 == 0.0) {
      ++n.range;
      continue;
    }
    const double az = std::atan2(p.y(), p.x());
    const double el = std::atan2(p.z(), std::hypot(p.x(), p.y()));
    if (std::abs(az) > max_az || std::abs(el) > max_el) {
      ++n.fov;
      continue;
    }
    if (use_power && static_cast<double>(q.power) < c.min_power_db) {
      ++n.power;
      continue;
    }
    out.points.push_back(q);
  }
  n.kept = out.points.size();
  return n;
}

}  // namespace fire_livwo
