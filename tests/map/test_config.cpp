// Configuration validation: every bad key throws std::invalid_argument naming key and value.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include <fire_livwo/map/voxel_map.hpp>

namespace fire_livwo {
namespace {

struct BadCase {
  std::string key;
  std::string value_text;
  std::function<void(VoxelMapConfig&)> spoil;
};

TEST(Config, DefaultsAreValidAndFollowThePaper) {
  const VoxelMapConfig c;
  EXPECT_NO_THROW(validate(c));
  EXPECT_DOUBLE_EQ(c.voxel_size_m, 0.5);  // paper §V-A
  EXPECT_EQ(c.max_layer, 1);              // 0.5 / 0.25 m nodes (tests/map/test_planarity_rates)
  // Fit thresholds 5 / 12 points at 0.5 / 0.25 m (tests/map/test_planarity_rates).
  EXPECT_EQ(c.min_points_to_fit_at(0), 5);
  EXPECT_EQ(c.min_points_to_fit_at(1), 12);
  EXPECT_EQ(c.min_points_to_fit_at(2), 31);
  EXPECT_EQ(c.min_points_to_fit_at(8), c.max_points_per_node - 1);  // capped: every layer fits
  EXPECT_DOUBLE_EQ(c.planarity_noise_k, 3.0);
  EXPECT_NO_THROW(LidarNoiseModel{}.validate());
  EXPECT_NO_THROW(RadarNoiseModel{}.validate());
}

TEST(Config, EachBadKeyIsNamedWithItsValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<BadCase> cases = {
      {"voxel_size_m", "-0.5", [](VoxelMapConfig& c) { c.voxel_size_m = -0.5; }},
      {"voxel_size_m", "nan", [nan](VoxelMapConfig& c) { c.voxel_size_m = nan; }},
      {"max_layer", "9", [](VoxelMapConfig& c) { c.max_layer = 9; }},
      {"max_layer", "-1", [](VoxelMapConfig& c) { c.max_layer = -1; }},
      {"min_points_to_fit", "2", [](VoxelMapConfig& c) { c.min_points_to_fit = 2; }},
      {"refit_every_points", "0", [](VoxelMapConfig& c) { c.refit_every_points = 0; }},
      {"fit_points_growth_per_layer", "0.5",
       [](VoxelMapConfig& c) { c.fit_points_growth_per_layer = 0.5; }},
      {"fit_points_growth_per_layer", "nan",
       [nan](VoxelMapConfig& c) { c.fit_points_growth_per_layer = nan; }},
      {"planarity_noise_k", "-1", [](VoxelMapConfig& c) { c.planarity_noise_k = -1.0; }},
      {"max_points_per_node", "5", [](VoxelMapConfig& c) { c.max_points_per_node = 5; }},
      {"planarity_max_min_eigenvalue_m2", "0",
       [](VoxelMapConfig& c) { c.planarity_max_min_eigenvalue_m2 = 0.0; }},
      {"planarity_min_mid_to_noise_ratio", "-1",
       [](VoxelMapConfig& c) { c.planarity_min_mid_to_noise_ratio = -1.0; }},
      {"gate_sigma_k", "-3", [](VoxelMapConfig& c) { c.gate_sigma_k = -3.0; }},
      {"gate_radius_k", "inf",
       [](VoxelMapConfig& c) { c.gate_radius_k = std::numeric_limits<double>::infinity(); }},
      {"neighbor_margin_m", "0.3", [](VoxelMapConfig& c) { c.neighbor_margin_m = 0.3; }},
      {"neighbor_margin_m", "-0.1", [](VoxelMapConfig& c) { c.neighbor_margin_m = -0.1; }},
      {"local_map_half_size_m", "0.2", [](VoxelMapConfig& c) { c.local_map_half_size_m = 0.2; }},
      {"slide_threshold_m", "-1", [](VoxelMapConfig& c) { c.slide_threshold_m = -1.0; }},
      {"min_range_m", "-0.01", [](VoxelMapConfig& c) { c.min_range_m = -0.01; }},
      {"max_abs_coordinate_m", "1e+20", [](VoxelMapConfig& c) { c.max_abs_coordinate_m = 1e20; }},
  };
  for (const auto& bc : cases) {
    VoxelMapConfig c;
    bc.spoil(c);
    try {
      validate(c);
      ADD_FAILURE() << bc.key << " = " << bc.value_text << " was accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("VoxelMapConfig." + bc.key + " = " + bc.value_text), std::string::npos)
          << msg;
    }
    EXPECT_THROW(VoxelMap{c}, std::invalid_argument) << bc.key;
  }
}

TEST(Config, NoiseModelsNameTheirKeys) {
  LidarNoiseModel l;
  l.bearing_sigma_deg = -1.0;
  try {
    l.validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LidarNoiseModel.bearing_sigma_deg = -1"),
              std::string::npos)
        << e.what();
  }
  RadarNoiseModel r;
  r.elevation_sigma_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(r.validate(), std::invalid_argument);
  r = RadarNoiseModel{};
  r.range_sigma_m = -0.1;
  try {
    r.validate();
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RadarNoiseModel.range_sigma_m = -0.1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fire_livwo
