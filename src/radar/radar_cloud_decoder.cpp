// Radar cloud → RadarScan through the field mapping (radar_cloud_decoder.hpp).
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace fire_livwo {
namespace {

const PointFieldInfo& require_field(const PointCloudMessage& c, const std::string& name,
                                    const char* role, const std::string& what) {
  const PointFieldInfo* f = c.field(name);
  if (f == nullptr) {
    throw std::invalid_argument(what + ": no " + role + " field '" + name +
                                "' (the cloud has: " + c.field_names() + ")");
  }
  if (f->count == 0) {
    throw std::invalid_argument(what + ": field '" + name + "' has count 0");
  }
  return *f;
}

}  // namespace

void decode_radar_cloud(const PointCloudMessage& cloud, const RadarFieldMapping& mapping,
                        RadarScan& scan, const std::string& what) {
  const std::string problem = cloud.layout_problem();
  if (!problem.empty()) throw std::invalid_argument(what + ": " + problem);
  // Cartesian (x, y, z) or spherical (range, azimuth, elevation): the three position fields.
  const bool sph = mapping.spherical();
  const PointFieldInfo& f0 = sph ? require_field(cloud, mapping.range, "range", what)
                                 : require_field(cloud, mapping.x, "x", what);
  const PointFieldInfo& f1 = sph ? require_field(cloud, mapping.azimuth, "azimuth", what)
                                 : require_field(cloud, mapping.y, "y", what);
  const PointFieldInfo& f2 = sph ? require_field(cloud, mapping.elevation, "elevation", what)
                                 : require_field(cloud, mapping.z, "z", what);
  const double to_rad = mapping.angle_unit == AngleUnit::kDegree ? M_PI / 180.0 : 1.0;
  const PointFieldInfo& fd = require_field(cloud, mapping.doppler, "Doppler", what);
  const PointFieldInfo* fp =
      mapping.power.empty() ? nullptr : &require_field(cloud, mapping.power, "power", what);
  const float sign = mapping.doppler_sign == DopplerSign::kRangeRate ? 1.0f : -1.0f;

  scan.t = cloud.t;
  scan.points.clear();
  scan.points.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint8_t* p = cloud.point(i);
    RadarPoint q;
    const double v0 = cloud.value(p, f0), v1 = cloud.value(p, f1), v2 = cloud.value(p, f2);
    if (sph) {
      // Non-finite values stay non-finite (the scan filter drops and counts them).
      const double az = v1 * to_rad, el = v2 * to_rad, c = std::cos(el);
      q.p_R = Eigen::Vector3f(static_cast<float>(v0 * c * std::cos(az)),
                              static_cast<float>(v0 * c * std::sin(az)),
                              static_cast<float>(v0 * std::sin(el)));
    } else {
      q.p_R =
          Eigen::Vector3f(static_cast<float>(v0), static_cast<float>(v1), static_cast<float>(v2));
    }
    q.doppler = sign * static_cast<float>(cloud.value(p, fd));
    if (fp != nullptr) q.power = static_cast<float>(cloud.value(p, *fp));
    scan.points.push_back(q);
  }
}

}  // namespace fire_livwo
