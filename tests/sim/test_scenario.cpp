#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <fire_livwo/sim/scenario.hpp>
#include <fire_livwo/sim/simulator.hpp>

#include <algorithm>
#include <variant>

namespace fire_livwo {
namespace {

const char* kMinimal = R"(
name: t
seed: 3
tunnel: {width_m: 4.0, wall_height_m: 2.0, arch_height_m: 1.0}
sections:
  - {length_m: 20, texture: rich}
trajectory: {speed_mps: 0.3, accel_time_s: 2}
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario_yaml(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, MinimalParsesWithDefaults) {
  const Scenario sc = parse_scenario_yaml(kMinimal);
  EXPECT_EQ(sc.name, "t");
  EXPECT_EQ(sc.seed, 3u);
  ASSERT_EQ(sc.sections.size(), 1u);
  EXPECT_DOUBLE_EQ(sc.path_length_m(), 20.0);
  EXPECT_DOUBLE_EQ(sc.lidar.rate_hz, 10.0);
  EXPECT_NEAR(sc.lidar.fov_horizontal_rad, 70.4 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(sc.calibration.gravity_mps2, 9.81);
}

TEST(Scenario, BuiltinsParse) {
  for (const auto& name : builtin_scenario_names()) {
    SCOPED_TRACE(name);
    const Scenario sc = resolve_scenario(name);
    EXPECT_EQ(sc.name, name);
  }
  const Scenario mine = resolve_scenario("mine");
  EXPECT_NEAR(mine.path_length_m(), 280.0, 10.0);
  ASSERT_FALSE(mine.smoke.empty());
  EXPECT_LT(mine.smoke[0].start_m, 20.0);
  EXPECT_GT(mine.smoke[0].end_m - mine.smoke[0].start_m, 20.0);
}

TEST(Scenario, MissingKeyNamesKey) {
  std::string y = kMinimal;
  y.replace(y.find("seed: 3\n"), 8, "");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("'seed'"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

TEST(Scenario, WrongUnitNamesKeyAndValue) {
  std::string y = kMinimal;
  y.replace(y.find("speed_mps: 0.3"), 14, "speed: 0.3");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("trajectory.speed"), std::string::npos) << e;
  EXPECT_NE(e.find("0.3"), std::string::npos) << e;
  EXPECT_NE(e.find("speed_mps"), std::string::npos) << e;  // the hint
}

TEST(Scenario, ImpossibleValueNamesKeyAndValue) {
  std::string y = kMinimal;
  y.replace(y.find("width_m: 4.0"), 12, "width_m: -2");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("tunnel.width_m"), std::string::npos) << e;
  EXPECT_NE(e.find("-2"), std::string::npos) << e;
}

TEST(Scenario, NonNumberWithUnitTextIsRejected) {
  std::string y = kMinimal;
  y.replace(y.find("length_m: 20"), 12, "length_m: 20 ft");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("sections[0].length_m"), std::string::npos) << e;
  EXPECT_NE(e.find("20 ft"), std::string::npos) << e;
}

TEST(Scenario, TooTightTurnIsRejected) {
  std::string y = kMinimal;
  y.replace(y.find("length_m: 20, texture: rich"), 27, "length_m: 8, texture: rich, turn_deg: 179");
  const std::string e = error_of(y);
  EXPECT_NE(e.find("sections[0].turn_deg"), std::string::npos) << e;
}

TEST(Scenario, UnknownKeyAndWrongTypeNameKeyPathAndValue) {
  std::string y = kMinimal;
  y.replace(y.find("texture: rich"), 13, "texture: rich, colour: red");
  std::string e = error_of(y);
  EXPECT_NE(e.find("test.yaml: key 'sections[0].colour' = 'red': unknown key"), std::string::npos)
      << e;

  y = kMinimal;
  y.replace(y.find("texture: rich"), 13, "texture: rich, pipe: maybe");
  e = error_of(y);
  EXPECT_NE(e.find("'sections[0].pipe' = 'maybe': must be true or false"), std::string::npos) << e;

  y = std::string(kMinimal) + "lidar: {points_per_scan: 10.5}\n";
  e = error_of(y);
  EXPECT_NE(e.find("'lidar.points_per_scan' = '10.5': must be an integer"), std::string::npos) << e;

  y = std::string(kMinimal) + "camera: 5\n";
  e = error_of(y);
  EXPECT_NE(e.find("'camera' = '5': expected a map"), std::string::npos) << e;

  y = kMinimal;
  y.replace(y.find("seed: 3"), 7, "seed: -3");
  e = error_of(y);
  EXPECT_NE(e.find("'seed' = '-3': must be a non-negative integer"), std::string::npos) << e;

  y = kMinimal;
  y.replace(y.find("name: t"), 7, "name: [a, b]");
  e = error_of(y);
  EXPECT_NE(e.find("'name' = '[a, b]': must be a string"), std::string::npos) << e;
}

TEST(Scenario, RenamedKeyNamesTheOldAndTheNewKey) {
  // lidar.false_return_prob changed meaning with issue 8: an error naming both keys, not a
  // silent reinterpretation.
  const std::string e = error_of(std::string(kMinimal) + "lidar: {false_return_prob: 0.5}\n");
  EXPECT_NE(e.find("test.yaml: key 'lidar.false_return_prob' = '0.5'"), std::string::npos) << e;
  EXPECT_NE(e.find("lidar.smoke_echo_report_prob"), std::string::npos) << e;
  const Scenario sc =
      parse_scenario_yaml(std::string(kMinimal) + "lidar: {smoke_echo_report_prob: 0.5}\n");
  EXPECT_DOUBLE_EQ(sc.lidar.smoke_echo_report_prob, 0.5);
}

TEST(Scenario, RemovedRadarKeysNameTheirReplacements) {
  std::string e = error_of(std::string(kMinimal) + "radar: {rays_per_scan: 800}\n");
  EXPECT_NE(e.find("'radar.rays_per_scan' = '800': was removed"), std::string::npos) << e;
  EXPECT_NE(e.find("radar.scatterers_per_m2"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "radar: {multipath_prob: 0.03}\n");
  EXPECT_NE(e.find("radar.multipath_loss_smooth_db"), std::string::npos) << e;
  e = error_of(std::string(kMinimal) + "radar: {detect_prob: 0.15}\n");
  EXPECT_NE(e.find("radar.snr_threshold_db"), std::string::npos) << e;
}

TEST(Scenario, BadTextureAndUnknownBuiltin) {
  std::string y = kMinimal;
  y.replace(y.find("texture: rich"), 13, "texture: shiny");
  EXPECT_NE(error_of(y).find("shiny"), std::string::npos);
  EXPECT_THROW(builtin_scenario_yaml("nope"), std::invalid_argument);
  EXPECT_THROW(resolve_scenario("/nonexistent/file.yaml"), std::invalid_argument);
}

TEST(Scenario, FaultsParseAndBadOnesNameTheKey) {
  const std::string base = std::string(kMinimal) + "faults:\n";
  const Scenario sc =
      parse_scenario_yaml(base +
                          "  - {sensor: lidar, kind: dropout, start_s: 3, end_s: 5}\n"
                          "  - {sensor: camera, kind: blackout, start_s: 4, end_s: 6}\n");
  ASSERT_EQ(sc.faults.size(), 2u);
  EXPECT_EQ(sc.faults[0].sensor, FaultSensor::kLidar);
  EXPECT_EQ(sc.faults[0].kind, FaultKind::kDropout);
  EXPECT_DOUBLE_EQ(sc.faults[1].end_s, 6.0);
  const std::string bad_sensor =
      error_of(base + "  - {sensor: sonar, kind: dropout, start_s: 3, end_s: 5}\n");
  EXPECT_NE(bad_sensor.find("faults[0].sensor"), std::string::npos) << bad_sensor;
  EXPECT_NE(bad_sensor.find("sonar"), std::string::npos) << bad_sensor;
  const std::string bad_kind =
      error_of(base + "  - {sensor: radar, kind: smoke, start_s: 3, end_s: 5}\n");
  EXPECT_NE(bad_kind.find("faults[0].kind"), std::string::npos) << bad_kind;
  const std::string bad_end =
      error_of(base + "  - {sensor: wheel, kind: blackout, start_s: 5, end_s: 5}\n");
  EXPECT_NE(bad_end.find("faults[0].end_s"), std::string::npos) << bad_end;
  const std::string unit =
      error_of(base + "  - {sensor: wheel, kind: blackout, start: 5, end_s: 6}\n");
  EXPECT_NE(unit.find("start"), std::string::npos) << unit;
}

// A dropout omits the sensor's messages in [start_s, end_s), a blackout empties them; the other
// sensors and the times outside are untouched.
TEST(Scenario, FaultsDropAndBlankTheSensorsMessages) {
  const std::string yaml = std::string(kMinimal) +
                           "lidar: {points_per_scan: 200}\n"
                           "camera: {width_px: 64, height_px: 48}\n"
                           "faults:\n"
                           "  - {sensor: lidar, kind: dropout, start_s: 2, end_s: 3}\n"
                           "  - {sensor: camera, kind: blackout, start_s: 2.5, end_s: 3.5}\n"
                           "  - {sensor: radar, kind: dropout, start_s: 1, end_s: 2}\n"
                           "  - {sensor: wheel, kind: blackout, start_s: 3, end_s: 4}\n";
  SimulatorOptions opt;
  opt.max_duration_s = 5.0;
  Simulator sim(parse_scenario_yaml(yaml), opt);
  int lidar_in = 0, lidar_out = 0, radar_in = 0, radar_out = 0, black = 0, lit_in = 0, lit_out = 0,
      wheel_zero = 0, wheel_moving_in = 0, imu = 0;
  Measurement m;
  while (sim.next(m)) {
    if (const auto* s = std::get_if<LidarScan>(&m)) {
      (s->t >= 2.0 && s->t < 3.0 ? lidar_in : lidar_out) += 1;
      if (!(s->t >= 2.0 && s->t < 3.0)) {
        EXPECT_FALSE(s->points.empty()) << s->t;
      }
    } else if (const auto* r = std::get_if<RadarScan>(&m)) {
      (r->t >= 1.0 && r->t < 2.0 ? radar_in : radar_out) += 1;
    } else if (const auto* im = std::get_if<Image>(&m)) {
      const bool all_black =
          std::all_of(im->data.begin(), im->data.end(), [](std::uint8_t v) { return v == 0; });
      if (im->t >= 2.5 && im->t < 3.5) {
        black += all_black ? 1 : 0;
        lit_in += all_black ? 0 : 1;
      } else {
        lit_out += all_black ? 0 : 1;
      }
    } else if (const auto* w = std::get_if<WheelTwist>(&m)) {
      if (w->t >= 3.0 && w->t < 4.0) {
        wheel_zero += w->v_W.isZero() ? 1 : 0;
        wheel_moving_in += w->v_W.isZero() ? 0 : 1;
      }
    } else {
      ++imu;
    }
  }
  EXPECT_EQ(lidar_in, 0);
  EXPECT_GE(lidar_out, 35);  // 10 Hz over 4 of the 5 s (the last scan must finish)
  EXPECT_EQ(radar_in, 0);
  EXPECT_GT(radar_out, 0);
  EXPECT_GT(black, 0);
  EXPECT_EQ(lit_in, 0);
  EXPECT_GT(lit_out, 0);
  EXPECT_GT(wheel_zero, 0);
  EXPECT_EQ(wheel_moving_in, 0);
  EXPECT_GT(imu, 0);
  // The tunnel is still there while the LiDAR is down: one conditions row per scan period.
  EXPECT_EQ(static_cast<int>(sim.conditions().size()), lidar_in + lidar_out + 10);
}

}  // namespace
}  // namespace fire_livwo
