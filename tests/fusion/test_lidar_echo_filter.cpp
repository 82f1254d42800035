// The echo filter (fusion/lidar_echo_filter.hpp) on a synthetic tunnel scan: six laser tracks
// sweeping the walls, floor and roof of a box tunnel, with smoke echoes at random ranges along
// some beams; the truth label of every point is known.
#include <gtest/gtest.h>

#include <fire_livwo/fusion/echo_verdict_cache.hpp>
#include <fire_livwo/fusion/lidar_echo_filter.hpp>
#include <fire_livwo/fusion/lidar_preprocessor.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace fire_livwo {
namespace {

struct TruthScan {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::uint16_t> rings;
  std::vector<bool> echo;
  std::size_t echoes() const {
    std::size_t n = 0;
    for (const bool e : echo) n += e ? 1 : 0;
    return n;
  }
};

// Range along the unit direction d from the origin to a box tunnel along x (walls at y = ±2.3,
// floor at z = −0.6, roof at z = 2.0, end wall at x = 30).
double cast_tunnel(const Eigen::Vector3d& d) {
  double r = 30.0 / std::max(d.x(), 1e-9);
  if (d.y() > 1e-9) r = std::min(r, 2.3 / d.y());
  if (d.y() < -1e-9) r = std::min(r, -2.3 / d.y());
  if (d.z() > 1e-9) r = std::min(r, 2.0 / d.z());
  if (d.z() < -1e-9) r = std::min(r, -0.6 / d.z());
  return r;
}

// Six lasers, each sweeping azimuth ±60° in `per_ring` steps at its own elevation with a slow
// wobble (a rosette-like track); range noise σ_r; each beam returns a smoke echo U(1, 3) m with
// probability `echo_prob` when that is more than 0.1 m in front of the surface (closer, it is
// a return on the surface as far as any geometry can tell).
TruthScan tunnel_scan(double echo_prob, int per_ring = 500, double sigma_r = 0.02,
                      unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_r);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  TruthScan s;
  for (int i = 0; i < 6 * per_ring; ++i) {  // acquisition order: the lasers interleaved
    const int ring = i % 6;
    const int k = i / 6;
    const double az = -1.047 + 2.094 * k / per_ring;
    const double el = -0.6 + 0.24 * ring + 0.05 * std::sin(0.05 * k);
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    double r = cast_tunnel(d);
    bool echo = false;
    if (u01(rng) < echo_prob) {
      const double re = 1.0 + 2.0 * u01(rng);
      if (re < r - 0.1) {
        r = re;
        echo = true;
      }
    }
    r += noise(rng);
    s.points.push_back(r * d);
    s.rings.push_back(static_cast<std::uint16_t>(ring));
    s.echo.push_back(echo);
  }
  return s;
}

struct Tally {
  double surface_kept = 0.0;  // of the surface points within max_range
  double echoes_kept = 0.0;   // of the echoes
};

Tally tally(const TruthScan& s, const std::vector<std::uint8_t>& keep, double max_range) {
  std::size_t surface = 0, surface_kept = 0, echoes = 0, echoes_kept = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (s.echo[i]) {
      ++echoes;
      echoes_kept += keep[i];
    } else if (s.points[i].norm() <= max_range) {
      ++surface;
      surface_kept += keep[i];
    }
  }
  Tally t;
  t.surface_kept =
      surface > 0 ? static_cast<double>(surface_kept) / static_cast<double>(surface) : 1.0;
  t.echoes_kept = echoes > 0 ? static_cast<double>(echoes_kept) / static_cast<double>(echoes) : 0.0;
  return t;
}

TEST(LidarEchoFilter, KeepsTheSurfaceInClearAir) {
  const TruthScan s = tunnel_scan(0.0);
  LidarEchoFilter filter(LidarEchoFilterConfig{}, LidarNoiseModel{});
  std::vector<std::uint8_t> keep;
  const std::size_t dropped = filter.apply(s.points, s.rings, keep);
  EXPECT_FALSE(filter.skipped());
  const Tally t = tally(s, keep, 5.0);
  EXPECT_GT(t.surface_kept, 0.98) << dropped << " points dropped";
}

TEST(LidarEchoFilter, DropsMostEchoesOfDenseSmoke) {
  const TruthScan s = tunnel_scan(0.4);
  ASSERT_GT(s.echoes(), 500u);
  LidarEchoFilter filter(LidarEchoFilterConfig{}, LidarNoiseModel{});
  std::vector<std::uint8_t> keep;
  const std::size_t dropped = filter.apply(s.points, s.rings, keep);
  const Tally t = tally(s, keep, 5.0);
  // 40 % of the beams with an echo uniform in 1–3 m is harsher than the simulator's smoke (on
  // its densest, 3 % of the echoes kept, 90 % of the surface: docs/lio.md).
  EXPECT_LT(t.echoes_kept, 0.15);
  EXPECT_GT(t.surface_kept, 0.80);
  std::printf("surface kept %.3f, echoes kept %.3f\n", t.surface_kept, t.echoes_kept);
  std::size_t zeros = 0;
  for (const std::uint8_t k : keep) zeros += k == 0 ? 1 : 0;
  EXPECT_EQ(dropped, zeros);
}

TEST(LidarEchoFilter, TheRescuePassRecoversSurfacePointsBetweenEchoes) {
  const TruthScan s = tunnel_scan(0.4);
  LidarEchoFilterConfig strict_only;
  strict_only.rescue_min_support = 1000;  // nothing is rescued
  LidarEchoFilter strict(strict_only, LidarNoiseModel{});
  LidarEchoFilter both(LidarEchoFilterConfig{}, LidarNoiseModel{});
  std::vector<std::uint8_t> keep_strict, keep_both;
  strict.apply(s.points, s.rings, keep_strict);
  both.apply(s.points, s.rings, keep_both);
  const Tally a = tally(s, keep_strict, 5.0), b = tally(s, keep_both, 5.0);
  std::printf("strict pass: surface %.3f echoes %.3f; with the rescue: surface %.3f echoes %.3f\n",
              a.surface_kept, a.echoes_kept, b.surface_kept, b.echoes_kept);
  EXPECT_GT(b.surface_kept, a.surface_kept + 0.03);
  EXPECT_LT(b.echoes_kept, a.echoes_kept + 0.10);
}

TEST(LidarEchoFilter, PointsBeyondTheRangeAreNotTested) {
  TruthScan s = tunnel_scan(0.0);
  // An isolated far point (no track neighbours on a line with it) and an isolated near one.
  s.points.push_back(Eigen::Vector3d(8.0, 0.3, 0.4));
  s.rings.push_back(5);
  s.points.push_back(Eigen::Vector3d(1.5, 0.3, 0.4));
  s.rings.push_back(5);
  LidarEchoFilter filter(LidarEchoFilterConfig{}, LidarNoiseModel{});
  std::vector<std::uint8_t> keep;
  filter.apply(s.points, s.rings, keep);
  EXPECT_EQ(keep[keep.size() - 2], 1);
  EXPECT_EQ(keep.back(), 0);
}

TEST(LidarEchoFilter, DisabledOrUntrackedScansAreLeftAlone) {
  const TruthScan s = tunnel_scan(0.4);
  std::vector<std::uint8_t> keep;
  LidarEchoFilterConfig off;
  off.enabled = false;
  LidarEchoFilter disabled(off, LidarNoiseModel{});
  EXPECT_EQ(disabled.apply(s.points, s.rings, keep), 0u);
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 0), 0);

  // The same points shuffled: no ring is a track any more.
  TruthScan shuffled = s;
  std::mt19937 rng(3);
  std::shuffle(shuffled.points.begin(), shuffled.points.end(), rng);
  LidarEchoFilter filter(LidarEchoFilterConfig{}, LidarNoiseModel{});
  EXPECT_EQ(filter.apply(shuffled.points, shuffled.rings, keep), 0u);
  EXPECT_TRUE(filter.skipped());
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 0), 0);

  // Rings that do not match the points: nothing is dropped.
  EXPECT_EQ(filter.apply(s.points, std::vector<std::uint16_t>(3, 0), keep), 0u);
  EXPECT_EQ(keep.size(), s.points.size());
}

TEST(LidarEchoFilter, TheToleranceFollowsTheNoiseModel) {
  // 5 cm range noise: with the default 2 cm model most surface points look like echoes; the
  // model that matches the data keeps them.
  const TruthScan s = tunnel_scan(0.0, 500, 0.05);
  LidarNoiseModel right;
  right.range_sigma_m = 0.05;
  LidarEchoFilter wrong_model(LidarEchoFilterConfig{}, LidarNoiseModel{});
  LidarEchoFilter right_model(LidarEchoFilterConfig{}, right);
  std::vector<std::uint8_t> keep;
  wrong_model.apply(s.points, s.rings, keep);
  const double kept_wrong = tally(s, keep, 5.0).surface_kept;
  right_model.apply(s.points, s.rings, keep);
  const double kept_right = tally(s, keep, 5.0).surface_kept;
  EXPECT_GT(kept_right, 0.97);
  EXPECT_LT(kept_wrong, kept_right - 0.1);
}

TEST(LidarEchoFilter, ValidateNamesTheKey) {
  LidarEchoFilterConfig c;
  c.window = 0;
  try {
    c.validate();
    FAIL() << "window = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
  c = LidarEchoFilterConfig{};
  c.tolerance_sigma = std::nan("");
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = LidarEchoFilterConfig{};
  c.max_track_step_deg = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

LidarScan as_scan(const TruthScan& s, double t) {
  LidarScan scan;
  scan.t = t;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    LidarPoint p;
    p.p_L = s.points[i].cast<float>();
    p.ring = s.rings[i];
    p.time_offset = 1e-5f * static_cast<float>(i);
    scan.points.push_back(p);
  }
  return scan;
}

TEST(LidarEchoFilter, ThePreprocessorCountsAndRemovesTheEchoes) {
  const TruthScan s = tunnel_scan(0.4);
  const LidarScan scan = as_scan(s, 10.0);
  LidarChannelConfig config;
  LidarPreprocessor pre(config, Pose{});
  LidarPointCounts counts;
  pre.filter(scan, counts);
  EXPECT_GT(counts.dropped_echo, s.echoes() * 9 / 10);
  EXPECT_EQ(counts.valid + counts.dropped_echo, s.points.size() - counts.dropped_range);
  EXPECT_EQ(pre.valid_points_L().size(), counts.valid);
  EXPECT_FALSE(counts.echo_filter_skipped);

  config.echo_filter.enabled = false;
  LidarPreprocessor keep_all(config, Pose{});
  LidarPointCounts all;
  keep_all.filter(scan, all);
  EXPECT_EQ(all.dropped_echo, 0u);
  EXPECT_EQ(all.valid, counts.valid + counts.dropped_echo);
}

// Shared verdicts (`run --modes`): the second channel takes the first one's verdict, with
// exactly the points and counts it would have computed; a scan with the same stamp and other
// points is filtered anew.
TEST(EchoVerdictCache, ChannelsOnOneStreamShareTheVerdictAndGetTheSamePoints) {
  LidarChannelConfig config;
  LidarPreprocessor alone(config, Pose{});
  config.shared_echo_verdicts =
      std::make_shared<EchoVerdictCache>(config.echo_filter, config.noise);
  LidarPreprocessor a(config, Pose{}), b(config, Pose{});

  const LidarScan smoky = as_scan(tunnel_scan(0.4, 500, 0.02, 7), 10.0);
  const LidarScan other = as_scan(tunnel_scan(0.4, 500, 0.02, 8), 10.0);  // same stamp
  for (const LidarScan* scan : {&smoky, &other}) {
    LidarPointCounts c0, ca, cb;
    alone.filter(*scan, c0);
    a.filter(*scan, ca);
    b.filter(*scan, cb);
    ASSERT_GT(c0.dropped_echo, 100u);
    for (const LidarPointCounts* c : {&ca, &cb}) {
      EXPECT_EQ(c->dropped_echo, c0.dropped_echo);
      EXPECT_EQ(c->valid, c0.valid);
      EXPECT_EQ(c->echo_filter_skipped, c0.echo_filter_skipped);
    }
    EXPECT_EQ(a.valid_points_L(), alone.valid_points_L());
    EXPECT_EQ(b.valid_points_L(), alone.valid_points_L());
  }
  const EchoVerdictCacheStats st = config.shared_echo_verdicts->stats();
  EXPECT_EQ(st.computed, 2u);  // one per distinct scan
  EXPECT_EQ(st.reused, 2u);    // b took a's verdict of each
}

TEST(EchoVerdictCache, KeepsTheLastVerdictsOnlyAndRefusesAnotherConfiguration) {
  const TruthScan s1 = tunnel_scan(0.4, 300, 0.02, 1), s2 = tunnel_scan(0.4, 300, 0.02, 2);
  const std::uint64_t k1 = EchoVerdictCache::fingerprint(s1.points, s1.rings);
  const std::uint64_t k2 = EchoVerdictCache::fingerprint(s2.points, s2.rings);
  EXPECT_NE(k1, k2);
  std::vector<std::uint16_t> rings = s1.rings;
  rings[17] = static_cast<std::uint16_t>(rings[17] + 1);  // one ring index differs
  EXPECT_NE(EchoVerdictCache::fingerprint(s1.points, rings), k1);

  LidarEchoFilterConfig filter;
  const LidarNoiseModel noise;
  EchoVerdictCache cache(filter, noise, 1);  // room for one verdict
  cache.insert(k1, std::make_shared<EchoVerdict>());
  ASSERT_NE(cache.find(k1), nullptr);
  cache.insert(k2, std::make_shared<EchoVerdict>());
  EXPECT_EQ(cache.find(k1), nullptr);  // evicted, first in first out
  EXPECT_NE(cache.find(k2), nullptr);

  EXPECT_TRUE(cache.serves(filter, noise));
  LidarChannelConfig config;
  config.echo_filter.tolerance_sigma = 3.0;
  config.shared_echo_verdicts = std::make_shared<EchoVerdictCache>(filter, noise);
  EXPECT_FALSE(config.shared_echo_verdicts->serves(config.echo_filter, config.noise));
  try {
    LidarPreprocessor pre(config, Pose{});
    ADD_FAILURE() << "a cache made for another filter configuration was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shared_echo_verdicts"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fire_livwo
