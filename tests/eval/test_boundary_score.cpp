// Detector intervals against the truth's (eval/boundary_score.hpp): intervals from flags, the
// nearest boundary of the same kind, the tolerance, spurious switches and runs cut by the data.
#include <fire_livwo/eval/boundary_score.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace fl = fire_livwo;

namespace {
// Samples every 0.5 m over [0, 100] m, flagged inside [a, b) for each pair.
void flags(const std::vector<std::pair<double, double>>& on, std::vector<double>& s,
           std::vector<bool>& f) {
  s.clear(), f.clear();
  for (int i = 0; i <= 200; ++i) {
    const double x = 0.5 * i;
    bool in = false;
    for (const auto& [a, b] : on) in = in || (x >= a && x < b);
    s.push_back(x), f.push_back(in);
  }
}
}  // namespace

TEST(BoundaryScore, IntervalsFromFlags) {
  std::vector<double> s;
  std::vector<bool> f;
  flags({{10.0, 20.0}, {50.0, 55.5}}, s, f);
  const auto iv = fl::flagged_intervals(s, f);
  ASSERT_EQ(iv.size(), 2u);
  EXPECT_DOUBLE_EQ(iv[0].s_start, 10.0);
  EXPECT_DOUBLE_EQ(iv[0].s_end, 20.0);
  EXPECT_DOUBLE_EQ(iv[1].s_start, 50.0);
  EXPECT_DOUBLE_EQ(iv[1].s_end, 55.5);
  EXPECT_FALSE(iv[0].open_start || iv[0].open_end);
  // Cut by the run: set at the first sample, still set at the last.
  flags({{0.0, 5.0}, {90.0, 101.0}}, s, f);
  const auto cut = fl::flagged_intervals(s, f);
  ASSERT_EQ(cut.size(), 2u);
  EXPECT_TRUE(cut[0].open_start);
  EXPECT_FALSE(cut[0].open_end);
  EXPECT_TRUE(cut[1].open_end);
  EXPECT_DOUBLE_EQ(cut[1].s_end, 100.0);
  // Non-finite positions are skipped; mismatched sizes give nothing.
  s[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fl::flagged_intervals(s, f).size(), 2u);
  f.pop_back();
  EXPECT_TRUE(fl::flagged_intervals(s, f).empty());
}

TEST(BoundaryScore, OffsetsToTheNearestBoundaryOfTheSameKind) {
  std::vector<double> s;
  std::vector<bool> t, d;
  flags({{10.0, 40.0}}, s, t);
  flags({{12.5, 44.0}}, s, d);  // enters 2.5 m late, leaves 4 m late
  const fl::BoundaryScore sc =
      fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 3.0);
  ASSERT_EQ(sc.boundaries.size(), 2u);
  EXPECT_TRUE(sc.boundaries[0].enter);
  EXPECT_DOUBLE_EQ(sc.boundaries[0].offset_m, 2.5);
  EXPECT_TRUE(sc.boundaries[0].within);
  EXPECT_FALSE(sc.boundaries[1].enter);
  EXPECT_DOUBLE_EQ(sc.boundaries[1].offset_m, 4.0);
  EXPECT_FALSE(sc.boundaries[1].within);
  EXPECT_EQ(sc.within, 1);
  EXPECT_EQ(sc.spurious, 1);  // the leave at 44 m is 4 m from the true one
  EXPECT_FALSE(sc.met());
  // The same with a 5 m tolerance: met.
  EXPECT_TRUE(
      fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 5.0).met());
}

TEST(BoundaryScore, ChatterIsSpuriousAndAMissedIntervalHasNoMatch) {
  std::vector<double> s;
  std::vector<bool> t, d;
  flags({{10.0, 40.0}}, s, t);
  flags({{10.0, 20.0}, {21.0, 40.0}}, s, d);  // one extra off/on in the middle
  fl::BoundaryScore sc =
      fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 3.0);
  EXPECT_EQ(sc.within, 2);
  EXPECT_EQ(sc.spurious, 2);
  EXPECT_FALSE(sc.met());
  // The detector never flags: the true boundaries have no match.
  flags({}, s, d);
  sc = fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 3.0);
  ASSERT_EQ(sc.boundaries.size(), 2u);
  EXPECT_TRUE(std::isnan(sc.boundaries[0].s_detected));
  EXPECT_EQ(sc.within, 0);
  EXPECT_FALSE(sc.met());
  // No true boundary (clear all along) is not "met" either: nothing was shown.
  flags({}, s, t);
  EXPECT_FALSE(
      fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 3.0).met());
}

TEST(BoundaryScore, BoundariesCutByTheRunAreNotScored) {
  std::vector<double> s;
  std::vector<bool> t, d;
  flags({{0.0, 30.0}}, s, t);  // degraded from the start: only the leave is a boundary
  flags({{0.0, 31.0}}, s, d);
  const fl::BoundaryScore sc =
      fl::score_boundaries(fl::flagged_intervals(s, t), fl::flagged_intervals(s, d), 3.0);
  ASSERT_EQ(sc.boundaries.size(), 1u);
  EXPECT_FALSE(sc.boundaries[0].enter);
  EXPECT_DOUBLE_EQ(sc.boundaries[0].offset_m, 1.0);
  EXPECT_TRUE(sc.met());
}
