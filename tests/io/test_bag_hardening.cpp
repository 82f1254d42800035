// Malformed bags and messages from strangers (issue 12, hardening): the cases found by fuzzing
// (tests/fuzz/) and the named ones — truncated bags, wrong field types, point_step smaller than
// the fields, width × height × point_step against the data size, length fields claiming 4 GB —
// each must be a clear error naming the field and the value, never an out-of-bounds read or a
// huge allocation.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/radar/radar_cloud_decoder.hpp>

#include "bag_codec.hpp"
#include "bag_structure.hpp"
#include "io_test_utils.hpp"

namespace fire_livwo {
namespace {

using sensor_msgs::PointField;
using test::TempDir;

// ---- PointCloud2 layouts ------------------------------------------------------------------------

PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type,
                 std::uint32_t count = 1) {
  PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = count;
  return f;
}

/// A consistent TI-style cloud: x y z intensity velocity (float32 at 0 4 8 16 20), point_step 32.
sensor_msgs::PointCloud2 ti_cloud(std::uint32_t width, std::uint32_t height = 1) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = ros::Time(5, 0);
  c.width = width;
  c.height = height;
  c.fields = {field("x", 0, PointField::FLOAT32), field("y", 4, PointField::FLOAT32),
              field("z", 8, PointField::FLOAT32), field("intensity", 16, PointField::FLOAT32),
              field("velocity", 20, PointField::FLOAT32)};
  c.point_step = 32;
  c.row_step = c.point_step * width;
  c.data.assign(static_cast<std::size_t>(c.row_step) * height, 0);
  return c;
}

/// The reasons of the three PointCloud2 decoders: bag codec LiDAR, bag codec radar, and the
/// field-mapped radar decoder (TI mapping; its exception text without the message name).
struct Reasons {
  std::string lidar, radar, mapped;
};

Reasons decode(const sensor_msgs::PointCloud2& c) {
  Reasons r;
  LidarScan lidar;
  EXPECT_FALSE(io_detail::decode_lidar(c, lidar, r.lidar));
  RadarScan radar;
  EXPECT_FALSE(io_detail::decode_radar(c, radar, r.radar));
  RadarFieldMapping ti;
  ti.doppler = "velocity";
  ti.power = "intensity";
  RadarScan scan;
  r.mapped = test::error_of<std::invalid_argument>([&] {
    decode_radar_cloud(io_detail::to_point_cloud_message(c), ti, scan, "topic '/ti' stamp 5 s");
  });
  return r;
}

TEST(BagHardening, PointStepSmallerThanTheFields) {
  sensor_msgs::PointCloud2 c = ti_cloud(3);
  c.point_step = 20;  // velocity (offset 20) lies beyond the point
  c.row_step = 60;
  c.data.resize(60);
  const Reasons r = decode(c);
  EXPECT_EQ(r.lidar,
            "field 'velocity' (offset 20, 4 bytes × count 1) does not fit in point_step 20");
  EXPECT_EQ(r.radar, r.lidar);
  EXPECT_EQ(r.mapped,
            "topic '/ti' stamp 5 s: field 'velocity' (offset 20, 4 bytes) does not fit in "
            "point_step 20");
  // A float64 at the end of the point record, one byte short.
  c = ti_cloud(2);
  c.fields[4] = field("velocity", 25, PointField::FLOAT64);
  EXPECT_EQ(decode(c).lidar,
            "field 'velocity' (offset 25, 8 bytes × count 1) does not fit in point_step 32");
}

TEST(BagHardening, DataSizeDisagreesWithWidthHeightAndSteps) {
  sensor_msgs::PointCloud2 c = ti_cloud(4, 2);
  c.data.resize(100);  // 4 × 2 × 32 = 256
  Reasons r = decode(c);
  EXPECT_EQ(r.lidar,
            "data holds 100 bytes, but row_step 128 × height 2 = 256 (width 4, point_step 32)");
  EXPECT_EQ(r.mapped,
            "topic '/ti' stamp 5 s: data holds 100 bytes, but row_step 128 x height 2 = 256");
  c = ti_cloud(4, 2);
  c.row_step = 100;  // < width × point_step
  r = decode(c);
  EXPECT_EQ(r.lidar, "row_step 100 < width 4 × point_step 32");
  EXPECT_EQ(r.mapped, "topic '/ti' stamp 5 s: row_step 100 < width 4 x point_step 32");
  // width × point_step beyond 32 bits: computed in 64 bits, never wrapped.
  c = ti_cloud(0);
  c.width = 1u << 20;
  c.point_step = 1u << 13;
  c.row_step = 0xFFFFFFFFu;
  EXPECT_EQ(decode(c).lidar, "row_step 4294967295 < width 1048576 × point_step 8192");
  // width × height wraps to 0 in 32 bits (65536²): still a cloud of 2^32 points.
  c = ti_cloud(0);
  c.width = 65536;
  c.height = 65536;
  c.point_step = 0;
  c.row_step = 0;
  r = decode(c);
  EXPECT_EQ(r.lidar, "point_step is 0");
  EXPECT_EQ(r.mapped, "topic '/ti' stamp 5 s: point_step is 0");
}

TEST(BagHardening, WrongFieldTypesAndCounts) {
  sensor_msgs::PointCloud2 c = ti_cloud(2);
  c.fields[0].datatype = 9;  // not a PointField type
  Reasons r = decode(c);
  EXPECT_EQ(r.lidar, "field 'x' has unknown datatype 9");
  EXPECT_EQ(r.mapped, "topic '/ti' stamp 5 s: field 'x' has unknown datatype 9");
  c.fields[0].datatype = 0;
  EXPECT_EQ(decode(c).lidar, "field 'x' has unknown datatype 0");
  // count 0: the mapped decoder needs a value.
  c = ti_cloud(2);
  c.fields[4].count = 0;
  RadarFieldMapping ti;
  ti.doppler = "velocity";
  RadarScan scan;
  EXPECT_EQ(test::error_of<std::invalid_argument>([&] {
              decode_radar_cloud(io_detail::to_point_cloud_message(c), ti, scan, "cloud");
            }),
            "cloud: field 'velocity' has count 0");
  // A count whose values run past the point record.
  c = ti_cloud(2);
  c.fields[3].count = 5;  // intensity: 16 + 5 × 4 = 36 > 32
  EXPECT_EQ(decode(c).lidar,
            "field 'intensity' (offset 16, 4 bytes × count 5) does not fit in point_step 32");
  // A missing Doppler field lists the fields the cloud has, escaped.
  c = ti_cloud(1);
  c.fields[4].name = std::string("vel\x1b[2J\n", 8);
  EXPECT_EQ(test::error_of<std::invalid_argument>([&] {
              decode_radar_cloud(io_detail::to_point_cloud_message(c), ti, scan, "cloud");
            }),
            "cloud: no Doppler field 'velocity' (the cloud has: x y z intensity vel\\x1b[2J\\x0a)");
}

TEST(BagHardening, SerialisedLengthsBeyondTheMessageAreRefusedWithoutAllocating) {
  // A PointCloud2 whose data array claims 4 GB (and, separately, 2^32 − 1 fields): the walk
  // over the bytes refuses it before ros::serialization would resize a vector to it.
  const sensor_msgs::PointCloud2 c = ti_cloud(2);
  std::vector<std::uint8_t> bytes(ros::serialization::serializationLength(c));
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(out, c);
  const std::size_t data_len_at = bytes.size() - 1 - c.data.size() - 4;  // before data, is_dense
  std::vector<std::uint8_t> huge = bytes;
  const std::uint32_t four_gb = 0xFFFFFFF0u;
  std::memcpy(huge.data() + data_len_at, &four_gb, 4);
  std::string why;
  EXPECT_FALSE(
      io_detail::deserialize_checked<sensor_msgs::PointCloud2>(huge.data(), huge.size(), why));
  EXPECT_EQ(why, "cannot be decoded as sensor_msgs/PointCloud2: its " +
                     std::to_string(bytes.size()) + " bytes do not match the message layout");
  std::vector<std::uint8_t> fields = bytes;
  const std::size_t fields_at = 4 + 8 + 4 + c.header.frame_id.size() + 8;  // header, height, width
  const std::uint32_t many = 0xFFFFFFFFu;
  std::memcpy(fields.data() + fields_at, &many, 4);
  EXPECT_FALSE(
      io_detail::deserialize_checked<sensor_msgs::PointCloud2>(fields.data(), fields.size(), why));
  // Truncated by one byte.
  EXPECT_FALSE(io_detail::deserialize_checked<sensor_msgs::PointCloud2>(bytes.data(),
                                                                        bytes.size() - 1, why));
  EXPECT_TRUE(
      io_detail::deserialize_checked<sensor_msgs::PointCloud2>(bytes.data(), bytes.size(), why));
}

TEST(BagHardening, ImageSizesAndEncodings) {
  sensor_msgs::Image m;
  m.width = 4;
  m.height = 3;
  m.encoding = "rgb8";
  m.step = 10;  // < 4 × 3
  m.data.assign(30, 0);
  Image img;
  std::string why;
  EXPECT_FALSE(io_detail::decode_image(m, img, why));
  EXPECT_EQ(why, "image data holds 30 bytes for step 10 × height 3 (width 4, rgb8)");
  m.step = 12;
  m.data.assign(35, 0);
  EXPECT_FALSE(io_detail::decode_image(m, img, why));
  EXPECT_EQ(why, "image data holds 35 bytes for step 12 × height 3 (width 4, rgb8)");
  m.encoding = std::string("yuv\x00\xff", 5);
  EXPECT_FALSE(io_detail::decode_image(m, img, why));
  EXPECT_EQ(why, "unsupported image encoding 'yuv\\x00\\xff' (mono8, rgb8, bgr8)");
}

// ---- bag files ----------------------------------------------------------------------------------

/// A few IMU samples and a radar cloud, written by rosbag with `compression`.
std::string small_bag(const std::string& path, rosbag::CompressionType compression) {
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.setCompression(compression);
    for (int k = 0; k < 20; ++k) {
      sensor_msgs::Imu imu;
      imu.header.stamp = ros::Time(10, static_cast<std::uint32_t>(k * 5000000));
      imu.linear_acceleration.z = 9.81;
      imu.angular_velocity.x = 0.001 * k;
      bag.write("/imu/data", imu.header.stamp, imu);
    }
    sensor_msgs::PointCloud2 c = ti_cloud(10);
    for (std::size_t i = 0; i < c.data.size(); ++i) c.data[i] = static_cast<std::uint8_t>(i % 7);
    c.fields[4].name = "doppler";
    bag.write("/radar/points", ros::Time(10, 50000000), c);
    bag.close();
  }
  return test::read_bytes(path);
}

/// Byte position of the value of header field `name` in the first record with `op`.
std::size_t field_value_at(const std::string& bag, char op, const std::string& name) {
  const std::string op_field = std::string("op=") + op;
  for (std::size_t pos = 13; pos + 8 <= bag.size();) {
    std::uint32_t header_len = 0, data_len = 0;
    std::memcpy(&header_len, bag.data() + pos, 4);
    const std::string header = bag.substr(pos + 4, header_len);
    std::memcpy(&data_len, bag.data() + pos + 4 + header_len, 4);
    if (header.find(op_field) != std::string::npos) {
      const std::size_t at = header.find(name + "=");
      return at == std::string::npos ? 0 : pos + 4 + at + name.size() + 1;
    }
    pos += 8 + header_len + data_len;
  }
  return 0;
}

std::string open_error(const std::string& bytes) {
  return test::error_of<std::runtime_error>(
      [&] { io_detail::check_bag_bytes(bytes, "stranger.bag"); });
}

TEST(BagHardening, CompressedBagsReadAsTheUncompressedOne) {
  TempDir dir;
  const auto read = [&](rosbag::CompressionType compression, const char* name) {
    small_bag(dir.file(name), compression);
    BagReader r(dir.file(name));
    std::vector<Measurement> out;
    Measurement m;
    while (r.next(m)) out.push_back(m);
    EXPECT_EQ(r.report().skipped_malformed, 0u) << name;
    return out;
  };
  const auto plain = read(rosbag::compression::Uncompressed, "plain.bag");
  const auto bz2 = read(rosbag::compression::BZ2, "bz2.bag");
  const auto lz4 = read(rosbag::compression::LZ4, "lz4.bag");
  ASSERT_EQ(plain.size(), 21u);
  ASSERT_EQ(bz2.size(), plain.size());
  ASSERT_EQ(lz4.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(stamp_of(bz2[i]), stamp_of(plain[i])) << i;
    EXPECT_EQ(stamp_of(lz4[i]), stamp_of(plain[i])) << i;
  }
  for (const auto& m : lz4) {
    if (const auto* radar = std::get_if<RadarScan>(&m)) {
      EXPECT_EQ(radar->points.size(), 10u);
    }
  }
}

TEST(BagHardening, CompressedChunkSizeFieldIsNeverTrusted) {
  // Found by review and confirmed under the fuzz build: librosbag allocates a compressed
  // chunk's size field (up to 4 GB) before decompressing it, and never checks the message
  // records inside. The check now decompresses the chunk itself, growing its buffer as the
  // stream produces bytes, and requires exactly the claimed size.
  TempDir dir;
  for (const auto& [compression, name] :
       {std::pair{rosbag::compression::BZ2, "bz2"}, std::pair{rosbag::compression::LZ4, "lz4"}}) {
    const std::string bag = small_bag(dir.file(std::string(name) + ".bag"), compression);
    const std::size_t at = field_value_at(bag, '\x05', "size");
    ASSERT_GT(at, 0u);
    std::uint32_t size = 0;
    std::memcpy(&size, bag.data() + at, 4);
    std::string damaged = bag;
    const std::uint32_t four_gb = 0xFFFFFFF0u;
    std::memcpy(damaged.data() + at, &four_gb, 4);
    std::string e = open_error(damaged);
    EXPECT_NE(e.find(std::string(": size field 4294967280 (uncompressed ") + name +
                     " chunk) is beyond the reader's limit of 1073741824 bytes"),
              std::string::npos)
        << e;
    const std::uint32_t more = size + 1, less = size / 2;
    std::memcpy(damaged.data() + at, &more, 4);
    e = open_error(damaged);
    EXPECT_NE(e.find("(" + std::string(name) + "): decompresses to " + std::to_string(size) +
                     " bytes, its size field says " + std::to_string(more)),
              std::string::npos)
        << e;
    std::memcpy(damaged.data() + at, &less, 4);
    e = open_error(damaged);
    EXPECT_NE(e.find("decompresses to more than its size field " + std::to_string(less)),
              std::string::npos)
        << e;
    // Through the reader too (the error names the path).
    const std::string path = dir.file("damaged.bag");
    std::memcpy(damaged.data() + at, &four_gb, 4);
    test::write_text(path, damaged);
    e = test::error_of<std::runtime_error>([&] { BagReader r(path); });
    EXPECT_NE(e.find("ROS bag '" + path + "' cannot be opened: chunk 0 at byte "),
              std::string::npos)
        << e;
  }
}

TEST(BagHardening, Lz4BlockLongerThanTheStreamsBlockSize) {
  // Found by review, confirmed under the fuzz build (heap-buffer-overflow in roslz4's
  // readBlock, called by librosbag): roslz4 copies a block into a buffer of the frame's block
  // size without comparing the block's length field with it.
  TempDir dir;
  const std::string path = dir.file("big.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::LZ4);
    sensor_msgs::Image img;  // random bytes: lz4 blocks of 1 MiB, stored
    img.header.stamp = ros::Time(10, 0);
    img.width = 1500;
    img.height = 1500;
    img.encoding = "mono8";
    img.step = 1500;
    img.data.resize(1500 * 1500);
    std::mt19937 rng(7);
    for (auto& b : img.data) b = static_cast<std::uint8_t>(rng());
    bag.write("/camera/image_raw", img.header.stamp, img);
    bag.close();
  }
  std::string bag = test::read_bytes(path);
  const std::size_t size_at = field_value_at(bag, '\x05', "size");
  ASSERT_GT(size_at, 0u);
  // The chunk's data: after its header (and the 4-byte data length).
  std::size_t chunk = 13;
  for (;;) {
    std::uint32_t header_len = 0, data_len = 0;
    std::memcpy(&header_len, bag.data() + chunk, 4);
    std::memcpy(&data_len, bag.data() + chunk + 4 + header_len, 4);
    if (size_at > chunk && size_at < chunk + 4 + header_len) {
      chunk += 8 + header_len;
      break;
    }
    chunk += 8 + header_len + data_len;
  }
  ASSERT_EQ(static_cast<unsigned char>(bag[chunk + 5]) >> 4, 6);  // 1 MiB blocks
  std::uint32_t word = 0;
  std::memcpy(&word, bag.data() + chunk + 7, 4);
  word = (word & 0x80000000u) | (2u << 20);  // a block of 2 MiB
  std::memcpy(bag.data() + chunk + 7, &word, 4);
  const std::string e = open_error(bag);
  EXPECT_NE(e.find("(lz4): lz4 block of 2097152 bytes at byte 7 exceeds the stream's block size "
                   "1048576"),
            std::string::npos)
      << e;
}

TEST(BagHardening, TruncatedBags) {
  TempDir dir;
  const std::string bag = small_bag(dir.file("t.bag"), rosbag::compression::Uncompressed);
  EXPECT_EQ(open_error(bag.substr(0, 10)),
            "ROS bag 'stranger.bag' cannot be opened: not a ROS bag of format 2.0");
  EXPECT_EQ(open_error(bag.substr(0, 100)),
            "ROS bag 'stranger.bag' cannot be opened: damaged file header: record data beyond the "
            "end");
  // Cut anywhere in the chunks: the index (at the end) is gone.
  for (const double frac : {0.4, 0.6}) {
    EXPECT_EQ(
        open_error(bag.substr(0, static_cast<std::size_t>(frac * static_cast<double>(bag.size())))),
        "ROS bag 'stranger.bag' cannot be opened: the index is missing (truncated or "
        "unfinished bag; `rosbag reindex` may repair it)")
        << frac;
  }
  // Cut in the index: a connection or chunk info record ends early.
  const std::string e = open_error(bag.substr(0, bag.size() - 10));
  EXPECT_NE(e.find("ROS bag 'stranger.bag' cannot be opened: damaged "), std::string::npos) << e;
  EXPECT_NO_THROW(io_detail::check_bag_bytes(bag, "stranger.bag"));
}

TEST(BagHardening, EncryptedBagsAreRefusedBeforeLibrosbagLoadsAPlugin) {
  TempDir dir;
  const std::string bag = small_bag(dir.file("e.bag"), rosbag::compression::Uncompressed);
  // Rewrite the file header record with an encryptor field (its padding keeps the length).
  std::uint32_t header_len = 0, pad = 0;
  std::memcpy(&header_len, bag.data() + 13, 4);
  std::memcpy(&pad, bag.data() + 13 + 4 + header_len, 4);
  const std::string field = "encryptor=rosbag/AesCbcEncryptor";
  const auto field_len = static_cast<std::uint32_t>(field.size());
  const std::uint32_t new_len = header_len + 4 + field_len, new_pad = pad - 4 - field_len;
  std::string header(4, '\0');
  std::memcpy(header.data(), &new_len, 4);
  header += bag.substr(17, header_len);
  header += std::string(reinterpret_cast<const char*>(&field_len), 4) + field;
  header += std::string(reinterpret_cast<const char*>(&new_pad), 4) + std::string(new_pad, ' ');
  const std::string encrypted = bag.substr(0, 13) + header + bag.substr(13 + 8 + header_len + pad);
  ASSERT_EQ(encrypted.size(), bag.size());
  EXPECT_EQ(open_error(encrypted),
            "ROS bag 'stranger.bag' cannot be opened: encrypted bags (encryptor "
            "'rosbag/AesCbcEncryptor') are not supported");
}

}  // namespace
}  // namespace fire_livwo
