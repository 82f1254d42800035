// SensorMessageRouter as a live subscriber uses it (the ROS node): serialised messages pushed
// one by one with their receive times, released in stamp order through the window, drained at
// the end; wrong types and undecodable bytes counted and reported to the problem sink, never
// thrown; exposures matched by age. The bag path through it is tested by
// test_sensor_bag_reader.cpp (unchanged results).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <ros/serialization.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Float64.h>

#include <fire_livwo/io/sensor_bag_config.hpp>
#include <fire_livwo/io/sensor_message_router.hpp>

namespace fl = fire_livwo;

namespace {

const char* kPreset = R"(
reorder_window_s: 0.5
sensors:
  imu: {topic: /imu}
  camera: {topic: /cam, exposure_topic: /cam/exposure}
)";

template <class Msg>
std::vector<std::uint8_t> bytes_of(const Msg& m) {
  std::vector<std::uint8_t> b(ros::serialization::serializationLength(m));
  ros::serialization::OStream out(b.data(), static_cast<std::uint32_t>(b.size()));
  ros::serialization::serialize(out, m);
  return b;
}

template <class Msg>
bool push(fl::SensorMessageRouter& r, const std::string& topic, const Msg& m, long long ns) {
  const std::vector<std::uint8_t> b = bytes_of(m);
  return r.push(topic, ros::message_traits::datatype<Msg>(), ros::message_traits::md5sum<Msg>(),
                b.data(), b.size(), ns);
}

sensor_msgs::Imu imu_at(double t) {
  sensor_msgs::Imu m;
  m.header.stamp = ros::Time(t);
  m.linear_acceleration.z = 9.81;
  return m;
}

sensor_msgs::Image image_at(double t) {
  sensor_msgs::Image m;
  m.header.stamp = ros::Time(t);
  m.width = 2;
  m.height = 2;
  m.encoding = "mono8";
  m.step = 2;
  m.data = {1, 2, 3, 4};
  return m;
}

fl::SensorBagConfig preset() { return fl::parse_sensor_bag_config(kPreset, "test preset"); }

}  // namespace

TEST(SensorMessageRouter, ListsItsTopicsWithTypes) {
  fl::SensorMessageRouter r(preset());
  ASSERT_EQ(r.topics().size(), 3u);
  const fl::RoutedTopic* imu = r.find("/imu");
  ASSERT_NE(imu, nullptr);
  EXPECT_EQ(imu->datatype, "sensor_msgs/Imu");
  EXPECT_FALSE(imu->auxiliary);
  const fl::RoutedTopic* e = r.find("/cam/exposure");
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->auxiliary && e->exposure);
  EXPECT_EQ(r.find("/nothing"), nullptr);
}

TEST(SensorMessageRouter, ReleasesInStampOrderThroughTheWindowAndDrains) {
  fl::SensorMessageRouter r(preset());
  const long long rx = 2000000000000LL;  // a real receive clock
  EXPECT_TRUE(push(r, "/imu", imu_at(10.00), rx));
  EXPECT_TRUE(push(r, "/imu", imu_at(10.20), rx + 1));
  EXPECT_FALSE(push(r, "/other", imu_at(10.1), rx + 2));  // not configured: ignored
  fl::Measurement m;
  EXPECT_FALSE(r.next(m));  // 10.0 + 0.5 > newest 10.2: something earlier may still come
  EXPECT_TRUE(push(r, "/imu", imu_at(10.60), rx + 3));
  ASSERT_TRUE(r.next(m));
  EXPECT_DOUBLE_EQ(std::get<fl::ImuSample>(m).t, 10.00);
  EXPECT_FALSE(r.next(m));
  EXPECT_EQ(r.pending(), 2u);
  ASSERT_TRUE(r.next(m, true));  // the input paused: drain
  EXPECT_DOUBLE_EQ(std::get<fl::ImuSample>(m).t, 10.20);
  ASSERT_TRUE(r.next(m, true));
  EXPECT_DOUBLE_EQ(std::get<fl::ImuSample>(m).t, 10.60);
  EXPECT_FALSE(r.next(m, true));
  // After a drain, a message older than what was released is dropped as out of the window.
  EXPECT_TRUE(push(r, "/imu", imu_at(10.61), rx + 4));
  EXPECT_TRUE(push(r, "/imu", imu_at(10.30), rx + 5));  // another publisher, older
  while (r.next(m, true)) {
  }
  const fl::SensorReport* s = r.report().find("imu");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->messages, 5u);
  EXPECT_EQ(s->measurements, 4u);
  EXPECT_EQ(s->backwards, 1u);  // 10.30 after 10.61 on the same topic
}

TEST(SensorMessageRouter, RefusesBadMessagesWithoutThrowingAndTellsTheSink) {
  fl::SensorMessageRouter r(preset());
  std::vector<std::string> told;
  r.set_problem_sink([&](const std::string& p) { told.push_back(p); });
  const long long rx = 2000000000000LL;
  const std::vector<std::uint8_t> garbage = {1, 2, 3};
  for (int i = 0; i < 25; ++i) {
    EXPECT_TRUE(r.push("/imu", "sensor_msgs/Imu", ros::message_traits::md5sum<sensor_msgs::Imu>(),
                       garbage.data(), garbage.size(), rx + i));
  }
  const std::vector<std::uint8_t> ok = bytes_of(imu_at(1.0));
  EXPECT_TRUE(r.push("/imu", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1", ok.data(),
                     ok.size(), rx + 30));
  EXPECT_TRUE(r.push("/imu", "sensor_msgs/Imu", "0123", ok.data(), ok.size(), rx + 31));
  const fl::SensorReport* s = r.report().find("imu");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->malformed, 27u);
  EXPECT_EQ(r.problem_count(), 27u);
  EXPECT_EQ(r.report().problems.size(), 20u);  // the report keeps the first 20
  ASSERT_EQ(told.size(), 27u);                 // the sink hears every one
  EXPECT_NE(told.front().find("topic '/imu' record time 2000 s"), std::string::npos) << told[0];
  EXPECT_NE(told[25].find("message type 'std_msgs/String', expected 'sensor_msgs/Imu'"),
            std::string::npos)
      << told[25];
  EXPECT_NE(told[26].find("md5sum 0123"), std::string::npos) << told[26];
  fl::Measurement m;
  EXPECT_FALSE(r.next(m, true));
}

TEST(SensorMessageRouter, LiveImagesTakeTheNewestExposureWithinItsAge) {
  fl::SensorMessageRouterOptions o;
  o.exposure_max_age_s = 0.05;
  fl::SensorMessageRouter r(preset(), o);
  const long long rx = 2000000000000LL;
  std_msgs::Float64 e;
  e.data = 0.004;
  EXPECT_TRUE(push(r, "/cam/exposure", e, rx));
  EXPECT_TRUE(push(r, "/cam", image_at(5.0), rx + 10000000));   // 10 ms later: matched
  EXPECT_TRUE(push(r, "/cam", image_at(5.1), rx + 100000000));  // 100 ms later: too old
  fl::Measurement m;
  ASSERT_TRUE(r.next(m, true));
  EXPECT_DOUBLE_EQ(std::get<fl::Image>(m).exposure_s, 0.004);
  ASSERT_TRUE(r.next(m, true));
  EXPECT_DOUBLE_EQ(std::get<fl::Image>(m).exposure_s, 0.0);
  EXPECT_EQ(r.report().exposures, 1u);
}
