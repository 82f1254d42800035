// PCD round trip of the map's points and the errors of unreadable files (fire_livwo::map_io).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <fire_livwo/map/pcd_io.hpp>
#include <fire_livwo/map/voxel_map.hpp>

#include "support/test_paths.hpp"

namespace fire_livwo {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("fire_livwo_test_map_io_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(PcdIo, MapPointsRoundTrip) {
  VoxelMap map;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<MapPoint> pts;
  for (int i = 0; i < 5000; ++i) {
    MapPoint m;
    m.p_G = Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng));
    m.cov_G = Eigen::Matrix3d::Identity() * 1e-4;
    m.source = (i % 3 == 0) ? PointSource::kRadar : PointSource::kLidar;
    pts.push_back(m);
  }
  map.insert(pts);
  const std::vector<ExportedPoint> exported = map.export_points();
  ASSERT_GT(exported.size(), 4000u);
  const std::string path = temp_path("roundtrip.pcd");
  save_map_pcd(path, map);
  const std::vector<ExportedPoint> back = read_points_pcd(path);
  ASSERT_EQ(back.size(), exported.size());
  std::size_t radar = 0;
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_LT((back[i].p_G - exported[i].p_G).cwiseAbs().maxCoeff(), 1e-5);  // float32
    EXPECT_EQ(back[i].source, exported[i].source);
    radar += back[i].source == PointSource::kRadar;
  }
  EXPECT_GT(radar, 1000u);
  std::filesystem::remove(path);
}

TEST(PcdIo, EmptyMapWritesAReadableFile) {
  const std::string path = temp_path("empty.pcd");
  write_points_pcd(path, {});
  EXPECT_TRUE(read_points_pcd(path).empty());
  std::filesystem::remove(path);
}

TEST(PcdIo, ColouredPointsRoundTripAsXyzRgb) {
  std::vector<ColouredPoint> pts(300);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    pts[i].p_G = Eigen::Vector3f(0.1f * static_cast<float>(i), -2.0f, 1.5f);
    pts[i].r = static_cast<std::uint8_t>(i % 256);
    pts[i].g = static_cast<std::uint8_t>((3 * i) % 256);
    pts[i].b = 200;
  }
  const std::string path = temp_path("coloured.pcd");
  write_coloured_pcd(path, pts);
  const std::vector<ColouredPoint> back = read_coloured_pcd(path);
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(back[i].p_G, pts[i].p_G);
    EXPECT_EQ(back[i].r, pts[i].r);
    EXPECT_EQ(back[i].g, pts[i].g);
    EXPECT_EQ(back[i].b, pts[i].b);
  }
  write_coloured_pcd(path, {});
  EXPECT_TRUE(read_coloured_pcd(path).empty());
  // A cloud without colour is refused with the path and the missing field.
  write_points_pcd(path, std::vector<ExportedPoint>(3));
  try {
    read_coloured_pcd(path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rgb"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(PcdIo, UnreadableFilesAreReportedWithTheirPath) {
  const std::string missing = "/nonexistent/dir/fire_livwo_no_such_file.pcd";
  try {
    read_points_pcd(missing);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string garbage = temp_path("garbage.pcd");
  {
    std::ofstream f(garbage);
    f << "this is not a point cloud\n";
  }
  try {
    read_points_pcd(garbage);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(garbage), std::string::npos) << e.what();
  }
  // Untrusted header bytes are quoted escaped, never echoed raw to a terminal.
  {
    std::ofstream f(garbage, std::ios::binary);
    f << "VERSION 0.7\nFIELDS\x1b[2J x\x01\n";
  }
  try {
    read_points_pcd(garbage);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unexpected header line 'FIELDS\\x1b[2J x\\x01'"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(garbage);
  // A binary file cut short: the header promises more points than the data holds.
  const std::string cut = temp_path("truncated.pcd");
  {
    std::vector<ExportedPoint> pts(1000);
    write_points_pcd(cut, pts);
    std::filesystem::resize_file(cut, std::filesystem::file_size(cut) - 500);
  }
  try {
    read_points_pcd(cut);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
  }
  std::filesystem::remove(cut);
  try {
    write_points_pcd(missing, {ExportedPoint{}});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

TEST(PcdIo, ReadsTheSharedRealScan) {
  const std::string path =
      std::string(FIRE_LIVWO_SHARED_DIR) + "/data/real/lidar_scan_pair/251370668.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no " << path;
  const std::vector<ExportedPoint> pts = read_points_pcd(path);
  EXPECT_EQ(pts.size(), 69088u);  // README: x y z intensity, 69,088 points
  // Its intensity field is not a source tag: every point is LiDAR.
  for (const auto& p : pts) ASSERT_EQ(p.source, PointSource::kLidar);
  VoxelMap map;
  std::vector<MapPoint> mp;
  for (const auto& p : pts) {
    MapPoint m;
    m.p_G = p.p_G;
    m.cov_G = Eigen::Matrix3d::Identity() * 4e-4;
    mp.push_back(m);
  }
  const InsertResult r = map.insert(mp);
  EXPECT_EQ(r.inserted + r.skipped_frozen + r.dropped(), pts.size());
  EXPECT_GT(map.export_planes().size(), 100u);
}

}  // namespace
}  // namespace fire_livwo
