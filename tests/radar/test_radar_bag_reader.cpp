// RadarBagReader on bags written by the library: header stamps, a trigger topic without triggers
// (counted, never stamped 0), and a cloud without the configured Doppler field (the error lists
// the fields it has).
#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/radar_bag_reader.hpp>
#include <fire_livwo/radar/radar_front_end.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <variant>

namespace fire_livwo {
namespace {

std::string write_radar_bag(const std::string& name) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("fire_livwo_" + name + ".bag")).string();
  BagWriter w(path);
  for (int k = 0; k < 3; ++k) {
    RadarScan s;
    s.t = 100.0 + 0.1 * k;
    for (int i = 0; i < 10; ++i) {
      RadarPoint p;
      p.p_R =
          Eigen::Vector3f(5.0f, 0.3f * static_cast<float>(i - 5), 0.1f * static_cast<float>(i % 3));
      p.doppler = -0.5f;
      p.power = 12.0f;
      s.points.push_back(p);
    }
    w.write(s);
  }
  w.close();
  return path;
}

TEST(RadarBagReader, HeaderStampsTriggersAndMissingFields) {
  const std::string path = write_radar_bag("radar_reader");
  RadarBagOptions o;
  o.radar_topic = BagTopics{}.radar;
  {
    RadarBagReader r(path, o);
    RadarBagItem item;
    int n = 0;
    while (r.next(item)) {
      const auto& c = std::get<PointCloudMessage>(item);
      EXPECT_NEAR(c.t, 100.0 + 0.1 * n, 1e-9);
      EXPECT_EQ(c.field_names(), "x y z doppler power label");  // label: issue 8
      ++n;
    }
    EXPECT_EQ(n, 3);
    EXPECT_EQ(r.report().clouds, 3u);
  }
  {
    // Stamps from a trigger topic that the bag does not have: every cloud skipped and counted.
    o.trigger_topic = "/radar/trigger";
    RadarBagReader r(path, o);
    RadarBagItem item;
    EXPECT_FALSE(r.next(item));
    EXPECT_EQ(r.report().skipped_no_stamp, 3u);
    ASSERT_FALSE(r.report().problems.empty());
    EXPECT_NE(r.report().problems[0].find("no unused trigger on '/radar/trigger'"),
              std::string::npos)
        << r.report().problems[0];
  }
  {
    // The TI field mapping on this library's layout: rejected naming the fields present.
    o.trigger_topic.clear();
    RadarBagReader r(path, o);
    RadarBagItem item;
    ASSERT_TRUE(r.next(item));
    RadarFieldMapping ti;
    ti.doppler = "velocity";
    RadarFrontEnd fe(ti, RadarFilterConfig{}, EgoVelocityConfig{});
    RadarFrontEndOutput out;
    try {
      fe.process(std::get<PointCloudMessage>(item), out, "topic '/radar/points'");
      FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("topic '/radar/points': no Doppler field 'velocity' "
                                           "(the cloud has: x y z doppler power label)"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(RadarBagReader("/nonexistent/x.bag", o), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace fire_livwo
