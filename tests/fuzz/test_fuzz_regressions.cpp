// Replays the inputs that once crashed a fuzz target (tests/fuzz/regressions/<target>/*) through
// the same target bodies as the fuzzers: each must now run to its end without an exception
// escaping (and, under scripts/test.sh --sanitize, without a sanitizer report).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

namespace fire_livwo {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_of(const std::string& target) {
  std::vector<fs::path> out;
  const fs::path dir = fs::path(FIRE_LIVWO_FUZZ_REGRESSIONS) / target;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint8_t> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>());
}

/// Runs `body(data, size)` on every regression input of `target`; returns how many ran.
template <typename Body>
std::size_t replay(const std::string& target, Body body) {
  std::size_t n = 0;
  for (const fs::path& p : inputs_of(target)) {
    SCOPED_TRACE(p.string());
    const auto b = bytes_of(p);
    EXPECT_NO_THROW(body(b.data(), b.size())) << p;
    ++n;
  }
  return n;
}

class ScratchFile {
 public:
  explicit ScratchFile(const std::string& stem) : path_(fuzz::scratch_file("test_" + stem)) {}
  ~ScratchFile() {
    std::error_code ec;
    fs::remove(path_, ec);
  }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

TEST(FuzzRegressions, PointCloud2) {
  const std::size_t n = replay("pointcloud2", fuzz::pointcloud2);
  RecordProperty("inputs", static_cast<int>(n));
}

TEST(FuzzRegressions, Message) {
  const std::size_t n = replay("message", fuzz::message);
  RecordProperty("inputs", static_cast<int>(n));
}

TEST(FuzzRegressions, SensorMessages) {
  const std::size_t n = replay("sensor_messages", fuzz::sensor_messages);
  RecordProperty("inputs", static_cast<int>(n));
}

TEST(FuzzRegressions, Bag) {
  ScratchFile scratch("bag");
  const std::size_t n =
      replay("bag", [&](const std::uint8_t* d, std::size_t s) { fuzz::bag(d, s, scratch.path()); });
  RecordProperty("inputs", static_cast<int>(n));
}

TEST(FuzzRegressions, Config) {
  ScratchFile scratch("config");
  const std::size_t n = replay(
      "config", [&](const std::uint8_t* d, std::size_t s) { fuzz::config(d, s, scratch.path()); });
  RecordProperty("inputs", static_cast<int>(n));
}

}  // namespace
}  // namespace fire_livwo
