// The odometry configuration file: the shipped defaults (config/odometry.yaml) and the key
// reference (docs/configuration.md) are current, reading overrides only the keys present, the
// writer round-trips, and every error names the file, the key path and the value.
//
// With FIRE_LIVWO_UPDATE_CONFIG_DOCS=1 in the environment the test rewrites config/odometry.yaml
// and the key table of docs/configuration.md from the code instead of comparing them.

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fire_livwo/io/odometry_config_io.hpp>
#include <fire_livwo/io/sensor_bag_config.hpp>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

const std::string kSource = FIRE_LIVWO_SOURCE_DIR;
const std::string kShipped = kSource + "/config/odometry.yaml";
const std::string kDocs = kSource + "/docs/configuration.md";
const std::string kTableBegin =
    "<!-- BEGIN odometry keys: generated, see tests/io/test_odometry_config_io.cpp -->";
const std::string kTableEnd = "<!-- END odometry keys -->";

bool updating() { return std::getenv("FIRE_LIVWO_UPDATE_CONFIG_DOCS") != nullptr; }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// The writer's text without comments: equal texts mean equal configurations.
std::string plain(const OdometryFileConfig& c) {
  OdometryYamlStyle style;
  style.comments = false;
  return odometry_config_yaml(c, style);
}

/// The shipped file's text: the defaults with comments, the calibration's keys left to it.
std::string shipped_text() {
  OdometryYamlStyle style;
  style.defer_filled_keys = true;
  return "# The odometry's configuration: every key with its unit, meaning and default "
         "(fire_livwo\n"
         "# run --config FILE.yaml; docs/configuration.md). A key absent or ~ keeps what the "
         "code,\n"
         "# the calibration or the sensor description says; the keys left ~ here are filled from\n"
         "# the calibration or the radar front end, so running with this file equals running\n"
         "# without it. Generated from the code: tests/io/test_odometry_config_io.cpp.\n" +
         odometry_config_yaml(OdometryFileConfig{}, style);
}

/// The Markdown table of every key (docs/configuration.md).
std::string keys_table() {
  const auto cell = [](const std::string& s) {
    std::string out;
    for (char ch : s) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return out;
  };
  std::string t = "| key | unit | default | meaning |\n| --- | --- | --- | --- |\n";
  for (const OdometryConfigKey& k : odometry_config_keys()) {
    std::string meaning = k.meaning;
    if (!k.filled_by.empty()) meaning += " Unless the file sets it: from " + k.filled_by + ".";
    t += "| `" + k.path + "` | " + (k.unit.empty() ? "–" : cell(k.unit)) + " | " + cell(k.value) +
         " | " + cell(meaning) + " |\n";
  }
  return t;
}

/// Every leaf key path of a YAML map (null leaves included).
void leaf_paths(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = (prefix.empty() ? "" : prefix + ".") + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      leaf_paths(kv.second, path, out);
    } else {
      out.insert(path);
    }
  }
}

/// The message of the std::invalid_argument `f` throws ("" when it does not throw).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

OdometryFileConfig parse(const std::string& yaml, const OdometryFileConfig& base = {},
                         bool other_sections = false) {
  return parse_odometry_config(yaml, "test.yaml", base, other_sections);
}

TEST(OdometryConfigFile, ShippedFileIsCurrent) {
  if (updating()) {
    write(kShipped, shipped_text());
    GTEST_SKIP() << "rewrote " << kShipped;
  }
  const std::string expected = shipped_text();
  if (slurp(kShipped) != expected) {
    write("odometry.yaml.expected", expected);
    FAIL() << kShipped << " is not what the code writes (see odometry.yaml.expected in the test's "
           << "working directory, or rerun with FIRE_LIVWO_UPDATE_CONFIG_DOCS=1)";
  }
}

TEST(OdometryConfigFile, ShippedFileChangesNothingOnTheDefaults) {
  std::vector<std::string> set;
  const OdometryFileConfig loaded = load_odometry_config(kShipped, {}, false, &set);
  EXPECT_EQ(plain(loaded), plain(OdometryFileConfig{}));
  EXPECT_FALSE(set.empty());
}

// The shipped camera variant (docs/vision.md) sets what it says and nothing else.
TEST(OdometryConfigFile, ClearCorridorCameraVariantSetsItsKeys) {
  const OdometryFileConfig loaded =
      load_odometry_config(kSource + "/config/camera_clear_corridor.yaml");
  EXPECT_TRUE(loaded.camera.update_covariance);
  EXPECT_TRUE(loaded.camera.map_error);
  EXPECT_TRUE(loaded.camera.map_error_inherited);
  EXPECT_FALSE(loaded.camera.inform_tilt);
  EXPECT_EQ(loaded.camera.patch_gain_sigma, 0.2);
  EXPECT_EQ(loaded.camera.patch_offset_sigma_grey, 5.0);
  OdometryFileConfig expected;
  expected.camera.update_covariance = true;
  expected.camera.map_error_inherited = true;
  expected.camera.inform_tilt = false;
  expected.camera.patch_gain_sigma = 0.2;
  expected.camera.patch_offset_sigma_grey = 5.0;
  EXPECT_EQ(plain(loaded), plain(expected));
}

TEST(OdometryConfigFile, ShippedFileListsExactlyTheWritersKeys) {
  std::set<std::string> shipped, written;
  leaf_paths(YAML::LoadFile(kShipped), "", shipped);
  leaf_paths(YAML::Load(plain(OdometryFileConfig{})), "", written);
  EXPECT_EQ(shipped, written);
  std::set<std::string> listed;
  for (const OdometryConfigKey& k : odometry_config_keys()) {
    EXPECT_TRUE(listed.insert(k.path).second) << "key listed twice: " << k.path;
    EXPECT_FALSE(k.meaning.empty()) << k.path;
  }
  EXPECT_EQ(listed, written);
}

TEST(OdometryConfigFile, ShippedFileLeavesTheCalibrationKeysAlone) {
  // Keys the calibration fills are ~ in the shipped file: a base holding calibration values
  // keeps them, every other key takes the file's (default) value.
  OdometryFileConfig base;
  base.odometry.imu_noise.gyro_noise_density = 0.123;
  base.odometry.lidar.noise.range_sigma_m = 0.07;
  base.odometry.radar.filter.max_range_m = 42.0;
  base.odometry.initializer.gravity_m_s2 = 9.8;
  OdometryFileConfig expected = base;
  base.odometry.lidar.downsample_voxel_m = 0.9;  // not a calibration key: the file resets it
  EXPECT_EQ(plain(load_odometry_config(kShipped, base)), plain(expected));
  std::size_t deferred = 0;
  for (const OdometryConfigKey& k : odometry_config_keys()) deferred += k.filled_by.empty() ? 0 : 1;
  EXPECT_GE(deferred, 10u);
}

TEST(OdometryConfigFile, DocsTableIsCurrent) {
  const std::string docs = slurp(kDocs);
  const auto begin = docs.find(kTableBegin);
  const auto end = docs.find(kTableEnd);
  ASSERT_NE(begin, std::string::npos) << kDocs << " has no line " << kTableBegin;
  ASSERT_NE(end, std::string::npos) << kDocs << " has no line " << kTableEnd;
  const auto from = begin + kTableBegin.size() + 1;
  const std::string expected = keys_table();
  if (updating()) {
    write(kDocs, docs.substr(0, from) + expected + docs.substr(end));
    GTEST_SKIP() << "rewrote the table of " << kDocs;
  }
  if (docs.substr(from, end - from) != expected) {
    write("configuration_keys.md.expected", expected);
    FAIL() << "the key table of " << kDocs << " is not the code's (see "
           << "configuration_keys.md.expected in the test's working directory, or rerun with "
           << "FIRE_LIVWO_UPDATE_CONFIG_DOCS=1)";
  }
}

TEST(OdometryConfigFile, EveryMemberHasAKey) {
  // A member added to a configuration struct needs its key in visit_config()
  // (src/io/odometry_config_io.cpp); the shipped file and the docs then follow (see above). The
  // sizes are those of the structs whose every member has a key (x86-64 Linux): when one
  // changes, add the new member's key, then update the size here. The one member without a key:
  // LidarChannelConfig::shared_echo_verdicts (a run-time cache, 16 bytes).
  if (sizeof(void*) != 8) GTEST_SKIP() << "sizes recorded for 64-bit targets";
  EXPECT_EQ(sizeof(OdometryConfig), 1064u)
      << "OdometryConfig changed: does every member have a key in visit_config()?";
  EXPECT_EQ(sizeof(CameraChannelConfig), 328u)
      << "CameraChannelConfig changed: does every member have a key in visit_config()?";
}

TEST(OdometryConfigFile, KeysPresentOverrideTheBaseOthersKeepIt) {
  OdometryFileConfig base;
  base.odometry.lidar.max_update_points = 77;
  base.odometry.wheel.sigma_lateral_mps = 0.5;
  std::vector<std::string> set;
  const OdometryFileConfig c = parse_odometry_config(
      "odometry:\n"
      "  lidar:\n"
      "    downsample_voxel_m: 0.4\n"
      "    degeneracy: {enabled: false}\n"
      "  wheel: {sigma_lateral_mps: ~}\n"
      "  policy: {mode: full}\n"
      "  camera:\n"
      "    sigma_grey: 7\n"
      "    detector: {threshold: 0.3}\n",
      "test.yaml", base, false, &set);
  EXPECT_EQ(c.odometry.lidar.downsample_voxel_m, 0.4);
  EXPECT_FALSE(c.odometry.lidar.degeneracy.enabled);
  EXPECT_EQ(c.odometry.lidar.max_update_points, 77);   // absent: the base's
  EXPECT_EQ(c.odometry.wheel.sigma_lateral_mps, 0.5);  // ~: the base's
  EXPECT_EQ(c.odometry.policy.mode, FusionMode::kAdaptive);
  EXPECT_EQ(c.camera.sigma_grey, 7.0);
  EXPECT_EQ(c.camera.detector.threshold, 0.3);
  EXPECT_EQ(set, (std::vector<std::string>{"odometry.lidar.downsample_voxel_m",
                                           "odometry.lidar.degeneracy.enabled",
                                           "odometry.policy.mode", "odometry.camera.sigma_grey",
                                           "odometry.camera.detector.threshold"}));
  // An empty file and an empty section change nothing.
  EXPECT_EQ(plain(parse("", base)), plain(base));
  EXPECT_EQ(plain(parse("odometry: {}\n", base)), plain(base));
}

TEST(OdometryConfigFile, RoundTrip) {
  OdometryFileConfig c;
  c.odometry.imu_max_gap_s = 0.125;
  c.odometry.imu_noise.acc_bias_random_walk = 3.5e-5;
  c.odometry.initializer.window_samples = 250;
  c.odometry.lidar.min_intensity = 4.0;
  c.odometry.lidar.map_error_plane_fit = true;
  c.odometry.lidar.noise.bearing_sigma_deg = 0.1 / 3.0;  // not a short decimal
  c.odometry.wheel.time_offset_s = -0.015;
  c.odometry.radar.ego_velocity.seed = 18446744073709551615ull;
  c.odometry.radar.min_matched_points = 2147483647;
  c.odometry.radar.filter.min_power_db = -12.0;
  c.odometry.map.max_abs_coordinate_m = 2.5e7;
  c.odometry.policy.mode = FusionMode::kLivrw;
  c.odometry.tracking.velocity_only_usable = true;
  c.camera.levels = 2;
  c.camera.screen.black_level = 1.0e-3;
  c.camera.map.scan_stride = 3;
  const std::string text = odometry_config_yaml(c);
  OdometryFileConfig other;  // every key is in the text: the base does not matter
  other.odometry.lidar.downsample_voxel_m = 0.7;
  other.camera.levels = 4;
  const OdometryFileConfig back = parse(text, other);
  EXPECT_EQ(plain(back), plain(c));
  EXPECT_EQ(back.odometry.lidar.noise.bearing_sigma_deg, 0.1 / 3.0);
  EXPECT_EQ(back.odometry.radar.ego_velocity.seed, 18446744073709551615ull);
  EXPECT_EQ(back.odometry.policy.mode, FusionMode::kLivrw);
  EXPECT_EQ(back.camera.screen.black_level, 1.0e-3);
  // Through a file (in the test's temporary directory, never the working directory).
  const std::string path = ::testing::TempDir() + "odometry_round_trip.yaml";
  save_odometry_config(path, c);
  EXPECT_EQ(plain(load_odometry_config(path, other)), plain(c));
}

TEST(OdometryConfigFile, UnknownKeyNamesTheFileAndTheKeyPath) {
  const std::string e = error_of([] { parse("odometry:\n  lidar:\n    downsample_m: 0.5\n"); });
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'odometry.lidar.downsample_m' = '0.5'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  const std::string deep =
      error_of([] { parse("odometry:\n  camera:\n    detector:\n      omegaa: 0.9\n"); });
  EXPECT_NE(deep.find("'odometry.camera.detector.omegaa'"), std::string::npos) << deep;
  const std::string section = error_of([] { parse("odometry:\n  lidarr: {}\n"); });
  EXPECT_NE(section.find("'odometry.lidarr'"), std::string::npos) << section;
  // Outside the section: an odometry file holds nothing else, a preset may.
  const std::string top = error_of([] { parse("sensors: {imu: {topic: /imu}}\n"); });
  EXPECT_NE(top.find("'sensors'"), std::string::npos) << top;
  EXPECT_NE(top.find("unknown key"), std::string::npos) << top;
  EXPECT_EQ(error_of([] { parse("sensors: {imu: {topic: /imu}}\n", {}, true); }), "");
}

TEST(OdometryConfigFile, BadValueNamesTheKeyAndTheValue) {
  const struct {
    const char* yaml;
    const char* key_value;
    const char* why;
  } cases[] = {
      {"odometry: {lidar: {downsample_voxel_m: -1}}", "'odometry.lidar.downsample_voxel_m' = '-1'",
       "must be > 0"},
      {"odometry: {lidar: {max_update_points: 2.5}}", "'odometry.lidar.max_update_points' = '2.5'",
       "must be an integer"},
      {"odometry: {lidar: {max_update_points: 0}}", "'odometry.lidar.max_update_points' = '0'",
       "must be an integer >= 1"},
      {"odometry: {map: {max_layer: 9}}", "'odometry.map.max_layer' = '9'",
       "must be an integer in [0, 8]"},
      {"odometry: {imu_max_gap_s: .nan}", "'odometry.imu_max_gap_s' = '.nan'",
       "must be a finite number"},
      {"odometry: {imu_max_gap_s: .inf}", "'odometry.imu_max_gap_s' = '.inf'",
       "must be a finite number"},
      {"odometry: {imu_max_gap_s: fast}", "'odometry.imu_max_gap_s' = 'fast'",
       "must be a finite number"},
      {"odometry: {imu_max_gap_s: [1, 2]}", "'odometry.imu_max_gap_s' = '[1, 2]'",
       "must be a finite number"},
      {"odometry: {use_initial_tilt: maybe}", "'odometry.use_initial_tilt' = 'maybe'",
       "must be true or false"},
      {"odometry: {policy: {mode: fast}}", "'odometry.policy.mode' = 'fast'", "must be one of"},
      {"odometry: {policy: {o_v_threshold: 1}}", "'odometry.policy.o_v_threshold' = '1'",
       "must be in (0, 1)"},
      {"odometry: {radar: {ego_velocity: {seed: -1}}}", "'odometry.radar.ego_velocity.seed' = '-1'",
       "must be a non-negative integer"},
      {"odometry: {camera: {levels: 5}}", "'odometry.camera.levels' = '5'",
       "must be an integer in [1, 4]"},
      {"odometry: {lidar: 5}", "'odometry.lidar' = '5'", "expected a map"},
  };
  for (const auto& c : cases) {
    const std::string e = error_of([&] { parse(c.yaml); });
    EXPECT_NE(e.find("test.yaml"), std::string::npos) << c.yaml << " -> " << e;
    EXPECT_NE(e.find(c.key_value), std::string::npos) << c.yaml << " -> " << e;
    EXPECT_NE(e.find(c.why), std::string::npos) << c.yaml << " -> " << e;
  }
}

TEST(OdometryConfigFile, CrossKeyChecksNameTheFileAndTheKey) {
  // Each value alone is in range; together they are not (LidarChannelConfig::validate()).
  const std::string e = error_of([] { parse("odometry: {lidar: {max_range_m: 0.2}}"); });
  EXPECT_NE(e.find("test.yaml: odometry:"), std::string::npos) << e;
  EXPECT_NE(e.find("max_range_m = 0.2"), std::string::npos) << e;
#ifdef FIRE_LIVWO_TEST_CAMERA_VALIDATE  // the io module validates the camera keys too
  const std::string cam = error_of([] { parse("odometry: {camera: {max_patches: 5}}"); });
  EXPECT_NE(cam.find("max_patches = 5"), std::string::npos) << cam;
#endif
}

TEST(OdometryConfigFile, MissingFileAndBadYamlNameTheFile) {
  const std::string e = error_of([] { load_odometry_config("/nonexistent/odometry.yaml"); });
  EXPECT_NE(e.find("/nonexistent/odometry.yaml"), std::string::npos) << e;
  const std::string y = error_of([] { parse("odometry: {lidar: [\n"); });
  EXPECT_NE(y.find("test.yaml"), std::string::npos) << y;
  EXPECT_NE(y.find("not valid YAML"), std::string::npos) << y;
}

TEST(OdometryConfigFile, BagPresetCarriesTheSection) {
  // A shipped preset with an `odometry` section: the preset reader accepts it, the odometry
  // reader reads it and leaves the preset's sections alone.
  const std::string preset = slurp(kSource + "/config/presets/simulator.yaml") +
                             "\nodometry:\n  lidar:\n    downsample_voxel_m: 0.35\n";
  EXPECT_EQ(error_of([&] { parse_sensor_bag_config(preset, "preset.yaml"); }), "");
  const OdometryFileConfig c = parse_odometry_config(preset, "preset.yaml", {}, true);
  EXPECT_EQ(c.odometry.lidar.downsample_voxel_m, 0.35);
  const std::string e =
      error_of([&] { parse_odometry_config(preset + "    nosuch: 1\n", "preset.yaml", {}, true); });
  EXPECT_NE(e.find("'odometry.lidar.nosuch'"), std::string::npos) << e;
}

}  // namespace
}  // namespace fire_livwo
