#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include <fire_livwo/sim/scenario.hpp>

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

}  // namespace
}  // namespace fire_livwo
