// Radar preprocessing: a driver's cloud through the per-sensor field mapping (TI layout, the
// other Doppler sign, missing fields, broken layouts), the scan filter's counts, and the front end.
#include <fire_livwo/radar/radar_front_end.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace fire_livwo {
namespace {

/// A one-row cloud stamped `t`: `point_step` bytes a point, zero but for each point's float32
/// values written at `offsets` (little endian, the host's order here).
template <std::size_t N>
PointCloudMessage float_cloud(double t, std::vector<PointFieldInfo> fields,
                              std::uint32_t point_step, const std::array<std::uint32_t, N>& offsets,
                              const std::vector<std::array<float, N>>& pts) {
  PointCloudMessage c;
  c.t = t;
  c.width = static_cast<std::uint32_t>(pts.size());
  c.point_step = point_step;
  c.row_step = c.width * c.point_step;
  c.fields = std::move(fields);
  c.data.assign(c.row_step, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    for (std::size_t k = 0; k < N; ++k) {
      std::memcpy(c.data.data() + i * point_step + offsets[k], &pts[i][k], 4);
    }
  }
  return c;
}

/// A TI mmWave cloud: float32 x y z at 0, 4, 8, intensity at 16, velocity at 20; point_step 32.
PointCloudMessage ti_cloud(const std::vector<std::array<float, 5>>& pts) {
  return float_cloud<5>(5.0,
                        {{"x", 0, 7, 1},
                         {"y", 4, 7, 1},
                         {"z", 8, 7, 1},
                         {"intensity", 16, 7, 1},
                         {"velocity", 20, 7, 1}},
                        32, {0, 4, 8, 16, 20}, pts);
}

RadarFieldMapping ti_mapping() {
  RadarFieldMapping m;
  m.doppler = "velocity";
  m.power = "intensity";
  return m;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(RadarPreprocessing, TiLayoutIsDecodedByFieldNameAndSign) {
  const PointCloudMessage c =
      ti_cloud({{3.0f, 1.0f, 0.5f, 20.0f, -0.7f}, {5.0f, -2.0f, 0.0f, 9.0f, 0.3f}});
  RadarScan s;
  decode_radar_cloud(c, ti_mapping(), s);
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.t, 5.0);
  EXPECT_EQ(s.points[0].p_R, Eigen::Vector3f(3.0f, 1.0f, 0.5f));
  EXPECT_EQ(s.points[0].doppler, -0.7f);
  EXPECT_EQ(s.points[0].power, 20.0f);
  // A driver with the paper's sign (positive approaching) is flipped to the range rate.
  RadarFieldMapping flipped = ti_mapping();
  flipped.doppler_sign = DopplerSign::kNegativeRangeRate;
  decode_radar_cloud(c, flipped, s);
  EXPECT_EQ(s.points[0].doppler, 0.7f);
  EXPECT_EQ(s.points[1].doppler, -0.3f);
  // Big-endian values are swapped.
  PointCloudMessage be = c;
  be.is_bigendian = true;
  for (std::size_t i = 0; i + 4 <= be.data.size(); i += 4)
    std::reverse(&be.data[i], &be.data[i + 4]);
  decode_radar_cloud(be, ti_mapping(), s);
  EXPECT_EQ(s.points[1].p_R, Eigen::Vector3f(5.0f, -2.0f, 0.0f));
}

/// A Continental ARS548 driver's cloud: float32 azimuth, azimuthSTD, elevation, elevationSTD,
/// range, rangeSTD, velocity, velocitySTD at 0, 4, …, 28 and int8 rcs at 32; point_step 33
/// (packed), no x y z. Each point: {azimuth, elevation, range, velocity} in the given angle unit,
/// rcs 7.
PointCloudMessage ars548_cloud(const std::vector<std::array<float, 4>>& pts) {
  PointCloudMessage c = float_cloud<4>(2.0,
                                       {{"azimuth", 0, 7, 1},
                                        {"azimuthSTD", 4, 7, 1},
                                        {"elevation", 8, 7, 1},
                                        {"elevationSTD", 12, 7, 1},
                                        {"range", 16, 7, 1},
                                        {"rangeSTD", 20, 7, 1},
                                        {"velocity", 24, 7, 1},
                                        {"velocitySTD", 28, 7, 1},
                                        {"rcs", 32, 1, 1}},
                                       33, {0, 8, 16, 24}, pts);
  for (std::size_t i = 0; i < pts.size(); ++i) c.data[i * 33 + 32] = 7;  // int8 rcs
  return c;
}

TEST(RadarPreprocessing, SphericalLayoutIsConvertedToThePositionInR) {
  RadarFieldMapping m;
  m.range = "range";  // azimuth, elevation: the default names
  m.doppler = "velocity";
  m.power = "rcs";
  const float az = 0.3f, el = -0.1f, r = 10.0f;
  RadarScan s;
  decode_radar_cloud(ars548_cloud({{az, el, r, -1.25f}, {0.0f, 0.0f, 4.0f, 0.5f}}), m, s);
  ASSERT_EQ(s.points.size(), 2u);
  const Eigen::Vector3f expected(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az),
                                 r * std::sin(el));
  EXPECT_LT((s.points[0].p_R - expected).norm(), 1e-5f) << s.points[0].p_R.transpose();
  EXPECT_GT(s.points[0].p_R.y(), 0.0f);  // positive azimuth: to the left (y)
  EXPECT_LT(s.points[0].p_R.z(), 0.0f);  // negative elevation: below
  EXPECT_NEAR(s.points[0].p_R.norm(), r, 1e-5f);
  EXPECT_EQ(s.points[1].p_R, Eigen::Vector3f(4.0f, 0.0f, 0.0f));
  EXPECT_EQ(s.points[0].doppler, -1.25f);
  EXPECT_EQ(s.points[0].power, 7.0f);
  // Degrees.
  m.angle_unit = AngleUnit::kDegree;
  decode_radar_cloud(ars548_cloud({{90.0f, 0.0f, 2.0f, 0.0f}, {0.0f, 30.0f, 2.0f, 0.0f}}), m, s);
  EXPECT_LT((s.points[0].p_R - Eigen::Vector3f(0.0f, 2.0f, 0.0f)).norm(), 1e-5f);
  EXPECT_LT((s.points[1].p_R - Eigen::Vector3f(std::sqrt(3.0f), 0.0f, 1.0f)).norm(), 1e-5f);
  // A NaN range stays NaN (the filter drops and counts it).
  decode_radar_cloud(ars548_cloud({{0.1f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f}}), m,
                     s);
  EXPECT_FALSE(s.points[0].p_R.allFinite());
  // A missing spherical field is named with the fields the cloud has; a Cartesian mapping on
  // this cloud names x.
  m.range = "r";
  const std::string e = error_of([&] { decode_radar_cloud(ars548_cloud({}), m, s, "'/ars548'"); });
  EXPECT_NE(e.find("'/ars548': no range field 'r' (the cloud has: azimuth azimuthSTD elevation "
                   "elevationSTD range rangeSTD velocity velocitySTD rcs)"),
            std::string::npos)
      << e;
  RadarFieldMapping cart;
  cart.doppler = "velocity";
  EXPECT_NE(error_of([&] { decode_radar_cloud(ars548_cloud({}), cart, s); }).find("no x field 'x'"),
            std::string::npos);
}

TEST(RadarPreprocessing, MalformedCloudsGiveErrorsNamingMessageFieldAndValue) {
  const PointCloudMessage c = ti_cloud({{3.0f, 1.0f, 0.5f, 20.0f, -0.7f}});
  RadarScan s;
  RadarFieldMapping m = ti_mapping();
  m.doppler = "doppler";  // this library's own name: absent from a TI cloud
  const std::string e1 =
      error_of([&] { decode_radar_cloud(c, m, s, "topic '/ti' record time 7 s"); });
  EXPECT_NE(e1.find("topic '/ti' record time 7 s: no Doppler field 'doppler'"), std::string::npos)
      << e1;
  EXPECT_NE(e1.find("(the cloud has: x y z intensity velocity)"), std::string::npos) << e1;
  m = ti_mapping();
  m.power = "snr_db";
  EXPECT_NE(error_of([&] { decode_radar_cloud(c, m, s); }).find("no power field 'snr_db'"),
            std::string::npos);
  PointCloudMessage shorter = c;
  shorter.data.resize(20);
  EXPECT_NE(error_of([&] {
              decode_radar_cloud(shorter, ti_mapping(), s);
            }).find("data holds 20 bytes, but row_step 32 x height 1 = 32"),
            std::string::npos);
  PointCloudMessage bad_type = c;
  bad_type.fields[4].datatype = 42;
  EXPECT_NE(error_of([&] {
              decode_radar_cloud(bad_type, ti_mapping(), s);
            }).find("field 'velocity' has unknown datatype 42"),
            std::string::npos);
  PointCloudMessage overflow = c;
  overflow.fields[4].offset = 30;
  EXPECT_NE(error_of([&] {
              decode_radar_cloud(overflow, ti_mapping(), s);
            }).find("field 'velocity' (offset 30, 4 bytes) does not fit in point_step 32"),
            std::string::npos);
  // An empty cloud decodes to an empty scan.
  decode_radar_cloud(ti_cloud({}), ti_mapping(), s);
  EXPECT_TRUE(s.points.empty());
}

TEST(RadarPreprocessing, FilterDropsAndCountsEachReason) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  RadarScan in;
  auto add = [&](float x, float y, float z, float d, float p) {
    RadarPoint q;
    q.p_R = Eigen::Vector3f(x, y, z);
    q.doppler = d;
    q.power = p;
    in.points.push_back(q);
  };
  add(5.0f, 0.0f, 0.0f, -1.0f, 20.0f);    // kept
  add(nan, 0.0f, 0.0f, -1.0f, 20.0f);     // non-finite position
  add(5.0f, 0.0f, 0.0f, nan, 20.0f);      // non-finite Doppler
  add(0.1f, 0.0f, 0.0f, -1.0f, 20.0f);    // too close
  add(150.0f, 0.0f, 0.0f, -1.0f, 20.0f);  // too far
  add(1.0f, 3.0f, 0.0f, 0.0f, 20.0f);     // azimuth 71.6°
  add(-5.0f, 0.0f, 0.0f, 1.0f, 20.0f);    // behind
  add(1.0f, 0.0f, 2.0f, 0.0f, 20.0f);     // elevation 63.4°
  add(5.0f, 1.0f, 0.5f, -1.0f, 3.0f);     // weak
  RadarScan out;
  const RadarFilterConfig cfg;
  RadarFilterCounts n = filter_radar_scan(in, cfg, true, out);
  EXPECT_EQ(n.input, 9u);
  EXPECT_EQ(n.non_finite, 2u);
  EXPECT_EQ(n.range, 2u);
  EXPECT_EQ(n.fov, 3u);
  EXPECT_EQ(n.power, 1u);
  EXPECT_EQ(n.kept, 1u);
  ASSERT_EQ(out.points.size(), 1u);
  // Without a power field the power test is off.
  n = filter_radar_scan(in, cfg, false, out);
  EXPECT_EQ(n.power, 0u);
  EXPECT_EQ(n.kept, 2u);
  RadarFilterConfig bad;
  bad.max_range_m = 0.1;
  EXPECT_NE(error_of([&] { validate(bad); }).find("max_range_m"), std::string::npos);
}

TEST(RadarPreprocessing, FrontEndRunsMappingFilterAndEgoVelocity) {
  // A radar moving at +0.8 m/s along x sees 30 static points: the front end recovers it.
  std::vector<std::array<float, 5>> pts;
  const Eigen::Vector3d v(0.8, 0.0, 0.0);
  for (int i = 0; i < 30; ++i) {
    const double az = -0.9 + 0.06 * i, el = 0.3 * std::sin(1.7 * i);
    const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Eigen::Vector3f p = (8.0 * u).cast<float>();
    pts.push_back({p.x(), p.y(), p.z(), 15.0f, static_cast<float>(-u.dot(v))});
  }
  pts.push_back({std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 15.0f, 0.0f});
  RadarFrontEnd fe(ti_mapping(), RadarFilterConfig{}, EgoVelocityConfig{});
  RadarFrontEndOutput out;
  fe.process(ti_cloud(pts), out);
  EXPECT_EQ(out.counts.non_finite, 1u);
  EXPECT_EQ(out.counts.kept, 30u);
  ASSERT_EQ(out.ego.status, EgoVelocityStatus::kOk);
  EXPECT_LT((out.ego.v_R - v).norm(), 1e-5);
  EXPECT_EQ(out.ego.inliers, 30u);
}

}  // namespace
}  // namespace fire_livwo
