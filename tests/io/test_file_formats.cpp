// TUM, control-point CSV, conditions CSV and calibration YAML: round trips and error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>

#include "io_test_utils.hpp"

namespace fire_livwo {
namespace {

using test::error_of;
using test::TempDir;
using test::write_text;

// Values with long binary expansions, so that any loss of precision shows.
StampedTrajectory awkward_trajectory() {
  StampedTrajectory traj;
  for (int i = 0; i < 50; ++i) {
    StampedPose p;
    p.t = 1700000000.0 + i * 0.005 + 1e-7 / 3.0;
    p.p_G_I = Eigen::Vector3d(std::sqrt(2.0) * i, -M_PI / (i + 1), 1e-9 * i + 1.0 / 3.0);
    p.q_G_I =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i + 0.3, Eigen::Vector3d(1, 2, 3).normalized()));
    traj.push_back(p);
  }
  return traj;
}

TEST(Tum, RoundTripIsBitExact) {
  TempDir dir;
  const StampedTrajectory traj = awkward_trajectory();
  write_tum(dir.file("a.tum"), traj);
  const StampedTrajectory back = read_tum(dir.file("a.tum"));
  ASSERT_EQ(back.size(), traj.size());
  for (std::size_t i = 0; i < traj.size(); ++i) {
    EXPECT_EQ(back[i].t, traj[i].t) << i;
    EXPECT_EQ(back[i].p_G_I, traj[i].p_G_I) << i;
    EXPECT_EQ(back[i].q_G_I.coeffs(), traj[i].q_G_I.coeffs()) << i;
  }
}

TEST(Tum, ReadsCommentsBlankLinesTabsAndNormalisesQuaternions) {
  TempDir dir;
  write_text(dir.file("b.tum"),
             "# header\n\n1.0 1 2 3 0 0 0 2\n  2.5\t4 5 6   0 0 1 1  \r\n# end\n");
  const StampedTrajectory t = read_tum(dir.file("b.tum"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].t, 1.0);
  EXPECT_EQ(t[0].p_G_I, Eigen::Vector3d(1, 2, 3));
  EXPECT_NEAR(t[0].q_G_I.w(), 1.0, 1e-15);
  EXPECT_NEAR(t[1].q_G_I.z(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(t[1].q_G_I.w(), std::sqrt(0.5), 1e-15);
}

TEST(Tum, MalformedLineNamesFileLineAndText) {
  TempDir dir;
  const std::string path = dir.file("bad.tum");
  write_text(path, "# c\n0 0 0 0 0 0 0 1\n1 2 3 oops 0 0 0 1\n");
  const std::string e = error_of<std::runtime_error>([&] { read_tum(path); });
  EXPECT_NE(e.find(path + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("1 2 3 oops 0 0 0 1"), std::string::npos) << e;

  write_text(path, "0 0 0 0 0 0 0 1\n1 2 3 4 0 0 0\n");
  const std::string e2 = error_of<std::runtime_error>([&] { read_tum(path); });
  EXPECT_NE(e2.find(path + ":2"), std::string::npos) << e2;
  EXPECT_NE(e2.find("found 7"), std::string::npos) << e2;

  write_text(path, "0 0 0 0 0 0 0 0\n");
  EXPECT_NE(error_of<std::runtime_error>([&] { read_tum(path); }).find("quaternion"),
            std::string::npos);
  write_text(path, "0 nan 0 0 0 0 0 1\n");
  EXPECT_NE(error_of<std::runtime_error>([&] { read_tum(path); }).find("not a finite"),
            std::string::npos);
}

TEST(Tum, BackwardsStampsRejectedWithDetail) {
  TempDir dir;
  const std::string path = dir.file("back.tum");
  write_text(path, "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 0 1\n1.5 0 0 0 0 0 0 1\n");
  const std::string e = error_of<std::runtime_error>([&] { read_tum(path); });
  EXPECT_NE(e.find(path + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("1.5 0 0 0 0 0 0 1"), std::string::npos) << e;
  EXPECT_NE(e.find("not after the previous stamp 2"), std::string::npos) << e;

  StampedTrajectory traj(2);
  traj[0].t = 3.0;
  traj[1].t = 3.0;
  EXPECT_NE(error_of<std::runtime_error>([&] { write_tum(path, traj); }).find("pose 1"),
            std::string::npos);
}

TEST(Tum, UnopenableFilesNameThePath) {
  const std::string missing = "/nonexistent_dir_fire_livwo/x.tum";
  EXPECT_NE(error_of<std::runtime_error>([&] { read_tum(missing); }).find(missing),
            std::string::npos);
  EXPECT_NE(error_of<std::runtime_error>([&] { write_tum(missing, {}); }).find(missing),
            std::string::npos);
}

TEST(ControlPoints, RoundTripWithAndWithoutPathPosition) {
  TempDir dir;
  std::vector<ControlPointRef> pts;
  std::vector<double> s;
  for (int i = 0; i < 20; ++i) {
    ControlPointRef c;
    c.id = i;
    c.t = 2.0 + i * 47.123456789;
    c.p_G = Eigen::Vector3d(i / 7.0, -i / 3.0, 0.1 * i + 1e-12);
    pts.push_back(c);
    s.push_back(i * 14.7368421052631579);
  }
  write_control_points(dir.file("cp.csv"), pts, s);
  EXPECT_EQ(test::read_bytes(dir.file("cp.csv")).substr(0, 13), "id,t,s,x,y,z\n");
  std::vector<double> s_back;
  const auto back = read_control_points(dir.file("cp.csv"), &s_back);
  ASSERT_EQ(back.size(), pts.size());
  ASSERT_EQ(s_back.size(), s.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(back[i].id, pts[i].id);
    EXPECT_EQ(back[i].t, pts[i].t);
    EXPECT_EQ(back[i].p_G, pts[i].p_G);
    EXPECT_EQ(s_back[i], s[i]);
  }
  write_control_points(dir.file("cp2.csv"), pts);
  const auto back2 = read_control_points(dir.file("cp2.csv"), &s_back);
  ASSERT_EQ(back2.size(), pts.size());
  EXPECT_TRUE(std::isnan(s_back[3]));
  EXPECT_THROW(write_control_points(dir.file("cp3.csv"), pts, {1.0}), std::invalid_argument);
}

TEST(ControlPoints, ErrorsNameFileLineAndText) {
  TempDir dir;
  const std::string path = dir.file("cp.csv");
  write_text(path, "id,t,x,y,z\n0,1,2,3,4\n");
  EXPECT_NE(error_of<std::runtime_error>([&] { read_control_points(path); }).find("header"),
            std::string::npos);
  write_text(path, "id,t,s,x,y,z\n0,1,0,2,3,4\n1.5,2,0,2,3,4\n");
  std::string e = error_of<std::runtime_error>([&] { read_control_points(path); });
  EXPECT_NE(e.find(path + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("'id'"), std::string::npos) << e;
  EXPECT_NE(e.find("1.5,2,0,2,3,4"), std::string::npos) << e;
  write_text(path, "id,t,s,x,y,z\n0,1,0,2,3\n");
  e = error_of<std::runtime_error>([&] { read_control_points(path); });
  EXPECT_NE(e.find("found 5"), std::string::npos) << e;
  write_text(path, "id,t,s,x,y,z\n0,5,0,2,3,4\n1,4,0,2,3,4\n");
  e = error_of<std::runtime_error>([&] { read_control_points(path); });
  EXPECT_NE(e.find(path + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("time order"), std::string::npos) << e;
  write_text(path, "");
  EXPECT_NE(error_of<std::runtime_error>([&] { read_control_points(path); }).find("no header"),
            std::string::npos);
}

TEST(Conditions, RoundTrip) {
  TempDir dir;
  std::vector<ConditionSample> cs;
  for (int i = 0; i < 30; ++i) {
    ConditionSample c;
    c.t = 0.1 * i;
    c.s = 0.03 * i * i;
    c.section = i / 10;
    c.beta_per_m = std::exp(-i / 7.0);
    c.camera_mean_transmittance = 1.0 / (1 + i);
    c.clutter_10m = i % 4;
    c.lidar_wall_returns = 9000 - 17 * i;
    c.lidar_smoke_returns = 3 * i;
    c.wheel_slip = i > 20 ? 0.15 : 0.0;
    c.ideal_s_p = i == 3 ? std::numeric_limits<double>::infinity() : 10.0 + 7.25 * i;
    c.ideal_s_r = i == 4 ? std::numeric_limits<double>::quiet_NaN() : 40.0 / (1 + i);
    cs.push_back(c);
  }
  write_conditions(dir.file("c.csv"), cs);
  const auto back = read_conditions(dir.file("c.csv"));
  ASSERT_EQ(back.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    EXPECT_EQ(back[i].t, cs[i].t);
    EXPECT_EQ(back[i].s, cs[i].s);
    EXPECT_EQ(back[i].section, cs[i].section);
    EXPECT_EQ(back[i].beta_per_m, cs[i].beta_per_m);
    EXPECT_EQ(back[i].camera_mean_transmittance, cs[i].camera_mean_transmittance);
    EXPECT_EQ(back[i].clutter_10m, cs[i].clutter_10m);
    EXPECT_EQ(back[i].lidar_wall_returns, cs[i].lidar_wall_returns);
    EXPECT_EQ(back[i].lidar_smoke_returns, cs[i].lidar_smoke_returns);
    EXPECT_EQ(back[i].wheel_slip, cs[i].wheel_slip);
    EXPECT_EQ(back[i].ideal_s_p, cs[i].ideal_s_p);
    if (std::isnan(cs[i].ideal_s_r)) {
      EXPECT_TRUE(std::isnan(back[i].ideal_s_r));
    } else {
      EXPECT_EQ(back[i].ideal_s_r, cs[i].ideal_s_r);
    }
  }
}

TEST(Conditions, ReadsTheFormerNineColumnFileWithoutIdealScores) {
  TempDir dir;
  {
    std::ofstream f(dir.file("old.csv"));
    f << kConditionsCsvHeaderV1 << "\n0.5,1.25,2,0.1,0.8,3,9000,12,0\n";
  }
  const auto back = read_conditions(dir.file("old.csv"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].lidar_smoke_returns, 12);
  EXPECT_TRUE(std::isnan(back[0].ideal_s_p));
  EXPECT_TRUE(std::isnan(back[0].ideal_s_r));
  // The current header with a row one column short is an error naming the file.
  {
    std::ofstream f(dir.file("short.csv"));
    f << kConditionsCsvHeader << "\n0.5,1.25,2,0.1,0.8,3,9000,12,0,40\n";
  }
  try {
    read_conditions(dir.file("short.csv"));
    FAIL() << "a short row was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("short.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("expected 11"), std::string::npos) << e.what();
  }
}

Calibration awkward_calibration() {
  Calibration c;
  c.camera.width = 320;
  c.camera.height = 256;
  c.camera.fx = 256.123456789;
  c.camera.fy = 255.987654321;
  c.camera.cx = 160.1 / 3.0 * 3.0;
  c.camera.cy = 128.0 / 3.0;
  c.camera.k1 = -0.05;
  c.camera.k2 = 0.01;
  c.camera.p1 = 1e-4 / 3.0;
  c.camera.p2 = -2e-4;
  c.T_I_L.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.T_I_L.translation() = Eigen::Vector3d(0.05, 1.0 / 3.0, 0.08);
  c.T_I_R.linear() =
      Eigen::AngleAxisd(-0.2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  c.T_I_R.translation() = Eigen::Vector3d(0.15, 0, -0.05);
  Eigen::Matrix3d R_body_optical;
  R_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.T_I_C.linear() = R_body_optical;
  c.T_I_C.translation() = Eigen::Vector3d(0.1, 0, 0.02);
  c.R_I_W = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c.p_I_W = Eigen::Vector3d(0, 0, -0.35);
  c.imu.gyro_noise_density = 2.4e-4;
  c.imu.acc_noise_density = 1.8e-3;
  c.imu.gyro_bias_random_walk = 2e-5;
  c.imu.acc_bias_random_walk = 3e-4;
  c.noise.radar_azimuth_rad = 0.5 * M_PI / 180.0;
  c.gravity_mps2 = 9.80665;
  c.wheel_scale = 1.02;
  c.doppler_sign = DopplerSign::kNegativeRangeRate;
  c.radar_rate_hz = 12.5;
  c.camera_rate_hz = 15.0;
  return c;
}

TEST(CalibrationYaml, RoundTripIsBitExact) {
  TempDir dir;
  const Calibration c = awkward_calibration();
  save_calibration(dir.file("cal.yaml"), c);
  const Calibration b = load_calibration(dir.file("cal.yaml"));
  EXPECT_EQ(b.camera.width, c.camera.width);
  EXPECT_EQ(b.camera.height, c.camera.height);
  EXPECT_EQ(b.camera.fx, c.camera.fx);
  EXPECT_EQ(b.camera.fy, c.camera.fy);
  EXPECT_EQ(b.camera.cx, c.camera.cx);
  EXPECT_EQ(b.camera.cy, c.camera.cy);
  EXPECT_EQ(b.camera.k1, c.camera.k1);
  EXPECT_EQ(b.camera.k2, c.camera.k2);
  EXPECT_EQ(b.camera.p1, c.camera.p1);
  EXPECT_EQ(b.camera.p2, c.camera.p2);
  EXPECT_EQ(b.T_I_L.matrix(), c.T_I_L.matrix());
  EXPECT_EQ(b.T_I_R.matrix(), c.T_I_R.matrix());
  EXPECT_EQ(b.T_I_C.matrix(), c.T_I_C.matrix());
  EXPECT_EQ(b.R_I_W, c.R_I_W);
  EXPECT_EQ(b.p_I_W, c.p_I_W);
  EXPECT_EQ(b.imu.gyro_noise_density, c.imu.gyro_noise_density);
  EXPECT_EQ(b.imu.acc_noise_density, c.imu.acc_noise_density);
  EXPECT_EQ(b.imu.gyro_bias_random_walk, c.imu.gyro_bias_random_walk);
  EXPECT_EQ(b.imu.acc_bias_random_walk, c.imu.acc_bias_random_walk);
  EXPECT_EQ(b.noise.lidar_range_m, c.noise.lidar_range_m);
  EXPECT_EQ(b.noise.lidar_bearing_rad, c.noise.lidar_bearing_rad);
  EXPECT_EQ(b.noise.radar_range_m, c.noise.radar_range_m);
  EXPECT_EQ(b.noise.radar_azimuth_rad, c.noise.radar_azimuth_rad);
  EXPECT_EQ(b.noise.radar_elevation_rad, c.noise.radar_elevation_rad);
  EXPECT_EQ(b.noise.radar_doppler_mps, c.noise.radar_doppler_mps);
  EXPECT_EQ(b.noise.wheel_speed_mps, c.noise.wheel_speed_mps);
  EXPECT_EQ(b.noise.wheel_yaw_rate_radps, c.noise.wheel_yaw_rate_radps);
  EXPECT_EQ(b.noise.camera_intensity, c.noise.camera_intensity);
  EXPECT_EQ(b.gravity_mps2, c.gravity_mps2);
  EXPECT_EQ(b.wheel_scale, c.wheel_scale);
  EXPECT_EQ(b.doppler_sign, c.doppler_sign);
  EXPECT_EQ(b.lidar_rate_hz, c.lidar_rate_hz);
  EXPECT_EQ(b.radar_rate_hz, c.radar_rate_hz);
  EXPECT_EQ(b.camera_rate_hz, c.camera_rate_hz);
  EXPECT_EQ(b.imu_rate_hz, c.imu_rate_hz);
  EXPECT_EQ(b.wheel_rate_hz, c.wheel_rate_hz);
}

// Edits one line of a saved calibration and returns the load error.
std::string load_error_after(const std::string& from, const std::string& to) {
  TempDir dir;
  save_calibration(dir.file("cal.yaml"), awkward_calibration());
  std::string text = test::read_bytes(dir.file("cal.yaml"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos == std::string::npos) return "";
  text.replace(pos, from.size(), to);
  write_text(dir.file("cal.yaml"), text);
  return error_of<std::invalid_argument>([&] { load_calibration(dir.file("cal.yaml")); });
}

TEST(CalibrationYaml, ErrorsNameKeyAndValue) {
  std::string e = load_error_after("  range_noise_m: 0.02\n", "");
  EXPECT_NE(e.find("'lidar.range_noise_m'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;

  e = load_error_after("  range_noise_m: 0.02\n", "  range_noise_m: 0.02\n  range_noise_cm: 2\n");
  EXPECT_NE(e.find("'lidar.range_noise_cm'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = load_error_after("  rate_hz: 12.5\n", "  rate_hz: -3\n");
  EXPECT_NE(e.find("'radar.rate_hz' = '-3'"), std::string::npos) << e;

  e = load_error_after("doppler_sign: negative_range_rate", "doppler_sign: sideways");
  EXPECT_NE(e.find("'radar.doppler_sign' = 'sideways'"), std::string::npos) << e;

  e = load_error_after("  width_px: 320\n", "  width_px: wide\n");
  EXPECT_NE(e.find("'camera.width_px' = 'wide'"), std::string::npos) << e;

  e = load_error_after("gravity_mps2: 9.80665\n", "");
  EXPECT_NE(e.find("'gravity_mps2'"), std::string::npos) << e;

  // A non-rigid T_I_L (scale 2 on the first diagonal element of the identity-like row).
  TempDir dir;
  Calibration c = awkward_calibration();
  c.T_I_L.linear()(0, 0) *= 2.0;
  save_calibration(dir.file("bad.yaml"), c);
  e = error_of<std::invalid_argument>([&] { load_calibration(dir.file("bad.yaml")); });
  EXPECT_NE(e.find("'lidar.T_I_L'"), std::string::npos) << e;
  EXPECT_NE(e.find("rotation"), std::string::npos) << e;
}

TEST(CalibrationYaml, UnknownKeysAndWrongTypesNameTheKeyPathAndValue) {
  std::string e = load_error_after("gravity_mps2: 9.80665\n", "gravity_mps2: 9.80665\nextra: 1\n");
  EXPECT_NE(e.find("'extra' = '1': unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("cal.yaml"), std::string::npos) << e;  // the file

  e = load_error_after("  width_px: 320\n", "  width_px: [320, 240]\n");
  EXPECT_NE(e.find("'camera.width_px' = '[320, 240]'"), std::string::npos) << e;
  EXPECT_NE(e.find("must be a finite number"), std::string::npos) << e;

  e = load_error_after("  width_px: 320\n", "  width_px: 320.5\n");
  EXPECT_NE(e.find("'camera.width_px' = '320.5': must be an integer"), std::string::npos) << e;

  e = load_error_after("  scale: ", "  scale: [1]  # ");
  EXPECT_NE(e.find("'wheel.scale' = '[1]'"), std::string::npos) << e;

  // The same quantity under another unit is named, with the expected key.
  e = load_error_after("  rate_hz: 12.5\n", "  rate_s: 0.08\n");
  EXPECT_NE(e.find("'radar.rate_s' = '0.08'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 'rate_hz'"), std::string::npos) << e;

  e = load_error_after("doppler_sign: negative_range_rate", "doppler_sign: {a: 1}");
  EXPECT_NE(e.find("'radar.doppler_sign'"), std::string::npos) << e;
  EXPECT_NE(e.find("must be a string"), std::string::npos) << e;
}

TEST(CalibrationYaml, UnreadableOrInvalidFileNamesThePath) {
  TempDir dir;
  const std::string missing = dir.file("none.yaml");
  EXPECT_NE(error_of<std::runtime_error>([&] { load_calibration(missing); }).find(missing),
            std::string::npos);
  write_text(dir.file("broken.yaml"), "imu: [1, 2\n");
  EXPECT_NE(error_of<std::runtime_error>([&] {
              load_calibration(dir.file("broken.yaml"));
            }).find("broken.yaml"),
            std::string::npos);
}

}  // namespace
}  // namespace fire_livwo
