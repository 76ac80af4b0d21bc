#include "detect/grid/leg_classifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::grid {
namespace {

LegModel SmallModel() {
  LegModel m;
  m.segments.jump_distance_m = 0.13;
  m.segments.min_points = 3;
  m.stumps = {{kRadius, 0.1f, 0.7f, -0.45f}, {kLinearity, 1e-4f, -0.3f, 0.2f}, {kWidth, 0.3333333f, 0.123456789f, -1.5f}};
  m.decision_threshold = 0.0625f;
  m.data = "synthetic";
  m.options = "rounds 3";
  m.figures = "none";
  return m;
}

void ExpectSame(const LegModel& a, const LegModel& b) {
  EXPECT_EQ(a.stumps, b.stumps);  // bit for bit (floats compared exactly)
  EXPECT_EQ(a.decision_threshold, b.decision_threshold);
  EXPECT_EQ(a.segments.jump_distance_m, b.segments.jump_distance_m);
  EXPECT_EQ(a.segments.min_points, b.segments.min_points);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(a.options, b.options);
  EXPECT_EQ(a.figures, b.figures);
}

TEST(LegClassifierTest, ScoreSumsTheStumps) {
  const LegModel m = SmallModel();
  LegFeatures f{};
  f[kRadius] = 0.06f;      // <= 0.1: 0.7
  f[kLinearity] = 0.01f;   // > 1e-4: 0.2
  f[kWidth] = 0.5f;        // > 0.333: -1.5
  EXPECT_FLOAT_EQ(m.Score(f), 0.7f + 0.2f - 1.5f);
  EXPECT_FALSE(m.LegLike(f));
  f[kWidth] = 0.1f;
  EXPECT_FLOAT_EQ(m.Score(f), 0.7f + 0.2f + 0.123456789f);
  EXPECT_TRUE(m.LegLike(f));
}

TEST(LegClassifierTest, SaveLoadRoundTripsBitForBit) {
  const auto dir = testing::ScratchDir("legs");
  const LegModel m = SmallModel();
  SaveLegModel(dir / "m.lkleg", m);
  const LegModel back = LoadLegModel(dir / "m.lkleg");
  ExpectSame(m, back);
  EXPECT_EQ(SerializeLegModel(back), SerializeLegModel(m));
  // A newline in a provenance field cannot break the file.
  LegModel n = m;
  n.data = "two\nlines";
  EXPECT_EQ(ParseLegModel(SerializeLegModel(n), "n").data, "two lines");
}

// The error of parsing `text` (empty when it parses).
std::string ParseError(const std::string& text) {
  try {
    ParseLegModel(text, "bad.lkleg");
  } catch (const LegModelError& e) {
    return e.what();
  }
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(LegClassifierTest, BadFileNamesFileLineAndField) {
  const std::string good = SerializeLegModel(SmallModel());
  ASSERT_EQ(ParseError(good), "");
  // A bad number in the first stump: line 11 (after 10 header lines), field stump.threshold.
  std::string e = ParseError(Replace(good, "stump 8 0.1 ", "stump 8 zero "));
  EXPECT_NE(e.find("bad.lkleg:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("stump.threshold"), std::string::npos) << e;
  e = ParseError(Replace(good, "stump 8 ", "stump 16 "));
  EXPECT_NE(e.find("stump.feature"), std::string::npos) << e;
  e = ParseError(Replace(good, "format 1", "format 2"));
  EXPECT_NE(e.find("bad.lkleg:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("'format' = 2"), std::string::npos) << e;
  e = ParseError(Replace(good, " radius ", " radios "));
  EXPECT_NE(e.find("'features'"), std::string::npos) << e;
  EXPECT_NE(e.find("radios"), std::string::npos) << e;
  e = ParseError(Replace(good, "min_points 3", "min_points 0"));
  EXPECT_NE(e.find("bad.lkleg:5:"), std::string::npos) << e;
  EXPECT_NE(e.find("min_points"), std::string::npos) << e;
  e = ParseError(Replace(good, "decision_threshold", "threshold"));
  EXPECT_NE(e.find("expected field 'decision_threshold'"), std::string::npos) << e;
  e = ParseError(Replace(good, "LOOKOUT-LEG-MODEL", "LOOKOUT-CASCADE-MODEL"));
  EXPECT_NE(e.find("bad.lkleg:1:"), std::string::npos) << e;
  // Truncated: the last stump and the end line missing.
  e = ParseError(good.substr(0, good.rfind("stump ")));
  EXPECT_NE(e.find("missing field 'stump'"), std::string::npos) << e;
  e = ParseError(good + "more\n");
  EXPECT_NE(e.find("after 'end'"), std::string::npos) << e;
  EXPECT_THROW(LoadLegModel("/nonexistent/legs.lkleg"), LegModelError);
}

TEST(LegClassifierTest, ShippedModelLoadsAndScoresAnArcAboveALine) {
  const auto path = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "legs_v1.lkleg";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "no shipped model " << path.string();
  const LegModel m = LoadLegModel(path);
  ASSERT_GE(m.stumps.size(), 10u);
  // A leg (6 cm arc, 2 m ahead, 7 returns, far from its neighbours) against a wall piece.
  std::vector<Eigen::Vector2d> arc, line;
  for (int i = 0; i < 7; ++i) {
    const double a = M_PI * (2.0 / 3 + 2.0 / 3 * i / 6);
    arc.push_back(Eigen::Vector2d(2.06, 0) + 0.06 * Eigen::Vector2d(std::cos(a), std::sin(a)));
    line.push_back({2.0, -0.3 + 0.1 * i});
  }
  const float leg = m.Score(ComputeLegFeatures(arc, 1.0, 1.0));
  const float wall = m.Score(ComputeLegFeatures(line, 0.05, 0.05));
  EXPECT_TRUE(m.LegLike(ComputeLegFeatures(arc, 1.0, 1.0))) << leg;
  EXPECT_FALSE(m.LegLike(ComputeLegFeatures(line, 0.05, 0.05))) << wall;
}

}  // namespace
}  // namespace lookout::grid
