// `fire_livwo sim` end to end on a short slice of the `room` scenario: every output file exists
// and reads back consistently with the others.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fire_livwo/io/bag_io.hpp>
#include <fire_livwo/io/calibration_io.hpp>
#include <fire_livwo/io/csv_io.hpp>
#include <fire_livwo/io/tum_io.hpp>
#include <fire_livwo/sim/scenario.hpp>

#include <unistd.h>

namespace fire_livwo {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& args, int& status) {
  const fs::path log =
      fs::temp_directory_path() / ("fire_livwo_sim_cmd_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = std::string(FIRE_LIVWO_CLI) + " " + args + " > " + log.string() + " 2>&1";
  status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return ss.str();
}

TEST(SimCommand, WritesAConsistentDataset) {
  const fs::path dir =
      fs::temp_directory_path() / ("fire_livwo_sim_cmd_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  int status = 0;
  const std::string out =
      run("sim --scenario room --seed 99 --duration 3 --out " + dir.string(), status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("100%"), std::string::npos) << out;  // progress on stderr
  for (const char* f : {"sim.bag", "ground_truth.tum", "control_points.csv", "conditions.csv",
                        "calibration.yaml", "scenario.yaml", "overview.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  }
  const StampedTrajectory gt = read_tum((dir / "ground_truth.tum").string());
  ASSERT_EQ(gt.size(), 601u);  // 200 Hz over [0, 3] s
  EXPECT_EQ(gt[200].t, 1.0);
  const auto cps = read_control_points((dir / "control_points.csv").string());
  ASSERT_EQ(cps.size(), 20u);
  EXPECT_EQ(cps.front().t, 0.0);
  EXPECT_LE(cps.back().t, 3.0);
  const auto cond = read_conditions((dir / "conditions.csv").string());
  EXPECT_EQ(cond.size(), 30u);  // scans starting at 0, 0.1, ..., 2.9 (each must end by 3 s)
  const Scenario sc = load_scenario_file((dir / "scenario.yaml").string());
  EXPECT_EQ(sc.seed, 99u);  // --seed is recorded
  EXPECT_EQ(sc.name, "room");
  const Calibration cal = load_calibration((dir / "calibration.yaml").string());
  EXPECT_EQ(cal.T_I_L.matrix(), sc.calibration.T_I_L.matrix());
  EXPECT_EQ(cal.camera.width, sc.calibration.camera.width);
#ifdef FIRE_LIVWO_HAVE_ROSBAG_STORAGE
  BagReader bag((dir / "sim.bag").string());
  Measurement m;
  std::size_t imu = 0;
  double last = -1.0;
  while (bag.next(m)) {
    ASSERT_GE(stamp_of(m), last);
    last = stamp_of(m);
    if (kind_of(m) == SensorKind::kImu) {
      // The ground truth is stamped exactly at the IMU samples.
      EXPECT_EQ(std::get<ImuSample>(m).t, gt[imu].t);
      ++imu;
    }
  }
  EXPECT_EQ(imu, gt.size());
  EXPECT_EQ(bag.report().skipped_malformed, 0u);
#endif
  fs::remove_all(dir);
}

TEST(SimCommand, BadScenarioIsAUsageErrorNamingTheKey) {
  const fs::path dir =
      fs::temp_directory_path() / ("fire_livwo_sim_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "bad.yaml");
    f << "name: bad\nseed: 1\ntunnel: {width_m: 4, wall_height_m: 2, arch_height_m: 1}\n"
         "sections: [{length_m: 10, texture: rich}]\ntrajectory: {speed: 0.3}\n";
  }
  int status = 0;
  const std::string out = run(
      "sim --scenario " + (dir / "bad.yaml").string() + " --out " + (dir / "o").string(), status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("trajectory.speed"), std::string::npos) << out;
  EXPECT_NE(out.find("speed_mps"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "o" / "sim.bag"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fire_livwo
