// The radar configuration file: defaults, the shipped TI config, strict errors naming key and
// value.
#include <fire_livwo/io/radar_config_io.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_radar_config(yaml, "radar.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(RadarConfig, MinimalFileGivesTheCodeDefaults) {
  const RadarConfig c =
      parse_radar_config("bag: {radar_topic: /radar}\nfields: {doppler: v_doppler_mps}\n", "x");
  EXPECT_EQ(c.bag.radar_topic, "/radar");
  EXPECT_TRUE(c.bag.trigger_topic.empty());
  EXPECT_EQ(c.fields.doppler, "v_doppler_mps");
  EXPECT_TRUE(c.fields.power.empty());
  EXPECT_EQ(c.fields.doppler_sign, DopplerSign::kRangeRate);
  const RadarFilterConfig f;
  EXPECT_EQ(c.filter.min_range_m, f.min_range_m);
  EXPECT_EQ(c.filter.max_azimuth_deg, f.max_azimuth_deg);
  const EgoVelocityConfig e;
  EXPECT_EQ(c.ego_velocity.inlier_threshold_mps, e.inlier_threshold_mps);
  EXPECT_EQ(c.ego_velocity.max_condition_number, e.max_condition_number);
  EXPECT_EQ(c.ego_velocity.seed, e.seed);
}

TEST(RadarConfig, ShippedTiConfigLoads) {
  const RadarConfig c =
      load_radar_config(std::string(FIRE_LIVWO_SOURCE_DIR) + "/config/radar/ti_mmwave_rospkg.yaml");
  EXPECT_EQ(c.bag.radar_topic, "/ti_mmwave/radar_scan_pcl");
  EXPECT_EQ(c.bag.trigger_topic, "/sensor_platform/radar_right/trigger");
  EXPECT_EQ(c.fields.doppler, "velocity");
  EXPECT_EQ(c.fields.power, "intensity");
  EXPECT_DOUBLE_EQ(c.bag.stamp_offset_s, 0.00925);
}

TEST(RadarConfig, SphericalFieldsAreReadAndCheckedAgainstTheCartesianOnes) {
  const RadarConfig c = parse_radar_config(
      "bag: {radar_topic: /ars548}\n"
      "fields: {range: range, azimuth: az, elevation: el, angle_unit: deg, doppler: velocity}\n",
      "ars548.yaml");
  EXPECT_TRUE(c.fields.spherical());
  EXPECT_EQ(c.fields.range, "range");
  EXPECT_EQ(c.fields.azimuth, "az");
  EXPECT_EQ(c.fields.elevation, "el");
  EXPECT_EQ(c.fields.angle_unit, AngleUnit::kDegree);
  const RadarConfig d =
      parse_radar_config("bag: {radar_topic: /r}\nfields: {range: r, doppler: v}\n", "ars548.yaml");
  EXPECT_EQ(d.fields.azimuth, "azimuth");
  EXPECT_EQ(d.fields.elevation, "elevation");
  EXPECT_EQ(d.fields.angle_unit, AngleUnit::kRadian);
  EXPECT_FALSE(
      parse_radar_config("bag: {radar_topic: /r}\nfields: {doppler: v}\n", "x").fields.spherical());
  EXPECT_NE(error_of("bag: {radar_topic: /r}\nfields: {range: r, x: px, doppler: v}\n")
                .find("radar.yaml: key 'fields.x' = 'px': not read with fields.range"),
            std::string::npos);
  EXPECT_NE(error_of("bag: {radar_topic: /r}\nfields: {azimuth: az, doppler: v}\n")
                .find("key 'fields.azimuth' = 'az': needs fields.range"),
            std::string::npos);
  EXPECT_NE(error_of("bag: {radar_topic: /r}\nfields: {range: r, angle_unit: grad, doppler: v}\n")
                .find("key 'fields.angle_unit' = 'grad': must be one of rad, deg"),
            std::string::npos);
}

TEST(RadarConfig, UnknownKeysAndBadValuesAreErrorsNamingThem) {
  const std::string head = "bag: {radar_topic: /r}\nfields: {doppler: velocity}\n";
  EXPECT_NE(error_of(head + "filter: {max_range: 50}\n")
                .find("radar.yaml: key 'filter.max_range' = '50': unknown key (wrong or missing "
                      "unit? expected 'max_range_m')"),
            std::string::npos)
      << error_of(head + "filter: {max_range: 50}\n");
  EXPECT_NE(error_of(head + "ego_velocity: {inlier_threshold_mps: -0.1}\n")
                .find("key 'ego_velocity.inlier_threshold_mps' = '-0.1': must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(head + "ego_velocity: {zero_velocity_quantile: 1.5}\n")
                .find("'ego_velocity.zero_velocity_quantile' = '1.5'"),
            std::string::npos);
  EXPECT_NE(error_of("bag: {radar_topic: /r}\nfields: {doppler: v, doppler_sign: approaching}\n")
                .find("key 'fields.doppler_sign' = 'approaching': must be one of range_rate, "
                      "negative_range_rate"),
            std::string::npos);
  EXPECT_NE(error_of("bag: {radar_topic: /r}\nfields: {power: snr}\n")
                .find("key 'fields.doppler' = '<missing>': required key is missing"),
            std::string::npos);
  EXPECT_NE(
      error_of(head + "filter: {min_range_m: 5, max_range_m: 2}\n").find("'filter.max_range_m'"),
      std::string::npos);
  EXPECT_NE(error_of(head + "radar: {}\n").find("key 'radar' = '{}': unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("bag: [").find("radar.yaml: not valid YAML"), std::string::npos);
  EXPECT_THROW(load_radar_config("/nonexistent/radar.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace fire_livwo
