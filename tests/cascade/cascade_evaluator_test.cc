#include "cascade/cascade_evaluator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>

#include "hogcore/simd_target.h"
#include "tests/cascade/cascade_test_util.h"
#include "tests/test_support.h"

namespace lookout::cascade {
namespace {

using testing::RandomCascade;
using testing::RandomImage;

TEST(CascadeEvaluatorTest, ClassicalRuleMatchesTheCascadeOnEveryWindow) {
  const ClassicalCascade c = RandomCascade(6, 8, 11);
  const CascadeEvaluator ev(c);
  const hog::HogExtractor hog(c.hog());
  const hog::HogGrid grid = hog.Compute(RandomImage(150, 190, 5));
  std::vector<int> reached(c.num_stages() + 1, 0);
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      const WindowResult r = ev.Evaluate(grid, cx, cy);
      ASSERT_EQ(r.stages_passed, static_cast<int>(c.StagesPassed(d.data())));
      EXPECT_EQ(r.accepted, c.Accepts(d.data()));
      const int e = r.accepted ? c.num_stages() - 1 : r.stages_passed;
      EXPECT_EQ(r.margin, c.stages()[e].Score(d.data()) - c.stages()[e].alpha());
      EXPECT_EQ(r.score >= ev.DecisionThreshold(), r.accepted);
      ++reached[r.stages_passed];
    }
  // The random cascade must exercise more than one exit for the test to mean anything.
  EXPECT_GE(std::count_if(reached.begin(), reached.end(), [](int n) { return n > 0; }), 2);
}

TEST(CascadeEvaluatorTest, WeightedRuleMatchesTheWeightedCascade) {
  const ClassicalCascade c = RandomCascade(5, 10, 12);
  std::vector<float> beta;
  for (int l = 0; l < 5; ++l) beta.push_back(0.08f * (l + 1));
  const WeightedCascade w(c, beta);
  const CascadeEvaluator ev(w);
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(RandomImage(140, 180, 6));
  std::vector<float> conf;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      const WindowResult r = ev.Evaluate(grid, cx, cy);
      ASSERT_EQ(r.stages_passed, static_cast<int>(w.StagesPassed(d.data())));
      w.Confidences(d.data(), &conf);
      const int e = r.accepted ? 4 : r.stages_passed;
      EXPECT_FLOAT_EQ(r.margin, (conf[e] - beta[e]) * w.omega_max());
    }
}

TEST(CascadeEvaluatorTest, ScoresOrderWindowsByTheStageTheyReach) {
  EXPECT_LT(CascadeEvaluator::StageOrderedScore(0, -1e-3f), CascadeEvaluator::StageOrderedScore(1, -100.f));
  EXPECT_LT(CascadeEvaluator::StageOrderedScore(2, -1.f), CascadeEvaluator::StageOrderedScore(2, -0.5f));
  const ClassicalCascade c = RandomCascade(4, 6, 13);
  const CascadeEvaluator ev(c);
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(RandomImage(128, 160, 7));
  std::vector<float> scores;
  std::vector<int16_t> stages;
  ev.EvaluateAll(grid, &scores, &stages);
  ASSERT_EQ(scores.size(), size_t(grid.windows_x() * grid.windows_y()));
  for (size_t i = 0; i < scores.size(); ++i)
    for (size_t j = 0; j < scores.size(); ++j)
      if (stages[i] < stages[j]) {
        EXPECT_LT(scores[i], scores[j]);
      }
}

// Bit-for-bit equality of a batch result with the per-window one.
void ExpectSameResult(const WindowResult& a, const WindowResult& b, const cv::Point& c) {
  EXPECT_EQ(a.stages_passed, b.stages_passed) << c;
  EXPECT_EQ(a.accepted, b.accepted) << c;
  EXPECT_EQ(std::bit_cast<uint32_t>(a.margin), std::bit_cast<uint32_t>(b.margin)) << c;
  EXPECT_EQ(std::bit_cast<uint32_t>(a.score), std::bit_cast<uint32_t>(b.score)) << c;
}

// Runs EvaluateMany on the grid's windows in batches of several sizes (a shuffled order
// with repeated cells included) and compares every result with Evaluate. Returns how many
// windows reached each stage, so that callers can check the exits were exercised.
std::vector<int> ExpectBatchEqualsPerWindow(const CascadeEvaluator& ev, const hog::HogGrid& grid,
                                            uint32_t seed) {
  std::vector<cv::Point> all;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) all.emplace_back(cx, cy);
  std::mt19937 rng(seed);
  std::vector<cv::Point> shuffled = all;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  for (int i = 0; i < 50; ++i) shuffled.push_back(all[rng() % all.size()]);
  std::vector<int> reached(ev.num_stages() + 1, 0);
  for (const auto* cells : {&all, &shuffled})
    for (size_t batch : {size_t(1), size_t(3), size_t(17), size_t(64), cells->size()}) {
      std::vector<WindowResult> got(cells->size());
      for (size_t a = 0; a < cells->size(); a += batch) {
        const size_t n = std::min(batch, cells->size() - a);
        ev.EvaluateMany(grid, std::span<const cv::Point>(cells->data() + a, n), got.data() + a);
      }
      for (size_t i = 0; i < cells->size(); ++i) {
        const cv::Point c = (*cells)[i];
        ExpectSameResult(got[i], ev.Evaluate(grid, c.x, c.y), c);
        if (cells == &all && batch == 1) ++reached[got[i].stages_passed];
      }
    }
  return reached;
}

int ExitsUsed(const std::vector<int>& reached) {
  return int(std::count_if(reached.begin(), reached.end(), [](int n) { return n > 0; }));
}

// A cascade whose thresholds are feature values of the grid's own windows (so some windows
// tie x == threshold exactly, and zero features tie zero thresholds), with stages of the
// shipped model's sizes, a few stumps with v1 == v2, and alphas that let windows reach
// every depth. With `trees`, every other stage (from the first) holds depth-2 trees whose
// splits are also the windows' own values, so a cascade mixes both kinds of stage.
ClassicalCascade GridCascade(const hog::HogGrid& grid, uint32_t seed, bool trees = false) {
  std::mt19937 rng(seed);
  const hog::HogOptions hog;
  std::uniform_int_distribution<int> feat(0, hog.DescriptorSize() - 1);
  std::uniform_real_distribution<float> v(-1.f, 1.f), u(0.f, 1.f);
  auto window_value = [&](int f) {
    return grid.WindowDescriptor(int(rng() % grid.windows_x()), int(rng() % grid.windows_y()))[f];
  };
  auto stump = [&](int j) {
    const int f = feat(rng);
    Stump t{f, window_value(f), v(rng), v(rng)};
    if (j == 3) t.v2 = t.v1;
    return t;
  };
  std::vector<Stage> stages;
  int k = 0;
  for (int per_stage : {10, 14, 16, 22, 33, 38, 44, 49}) {
    std::vector<Stump> s;
    std::vector<Split> splits;
    const bool tree_stage = trees && k++ % 2 == 0;
    float lo = 0, hi = 0;
    for (int j = 0; j < per_stage; ++j) {
      if (!tree_stage) {
        s.push_back(stump(j));
        lo += std::min(s.back().v1, s.back().v2);
        hi += std::max(s.back().v1, s.back().v2);
        continue;
      }
      const int f = feat(rng);
      splits.push_back({f, window_value(f)});
      const Stump a = stump(j), b = stump(j + 1);
      s.push_back(a);
      s.push_back(b);
      lo += std::min({a.v1, a.v2, b.v1, b.v2});
      hi += std::max({a.v1, a.v2, b.v1, b.v2});
    }
    const float alpha = lo + (0.2f + 0.2f * u(rng)) * (hi - lo);
    if (tree_stage)
      stages.emplace_back(std::move(splits), std::move(s), alpha);
    else
      stages.emplace_back(std::move(s), alpha);
  }
  return ClassicalCascade(hog, std::move(stages));
}

// Betas picked from the grid's own confidences (the quantiles of C_l over its windows), so
// that windows leave at every depth, as calibrated betas do.
std::vector<float> QuantileBetas(const ClassicalCascade& g, const hog::HogGrid& grid) {
  const WeightedCascade probe(g, std::vector<float>(g.num_stages(), 0.f));
  std::vector<std::vector<float>> per_stage(g.num_stages());
  std::vector<float> conf;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      probe.Confidences(grid.WindowDescriptor(cx, cy).data(), &conf);
      for (size_t l = 0; l < conf.size(); ++l) per_stage[l].push_back(conf[l]);
    }
  std::vector<float> gb;
  for (size_t l = 0; l < per_stage.size(); ++l) {
    auto& v = per_stage[l];
    std::sort(v.begin(), v.end());
    gb.push_back(v[v.size() * (l + 1) / (per_stage.size() + 2)]);
  }
  return gb;
}

// A scene-like image: smooth noise, upright bars, and a flat region (zero gradients).
cv::Mat SceneImage(int w, int h, uint32_t seed) {
  cv::Mat img = RandomImage(w, h, seed);
  cv::RNG rng(seed);
  cv::GaussianBlur(img, img, {0, 0}, 2);
  for (int i = 0; i < 8; ++i)
    cv::rectangle(img, cv::Rect(rng.uniform(0, w - 20), rng.uniform(0, h - 100), 14, 90),
                  cv::Scalar::all(rng.uniform(0, 255)), cv::FILLED);
  img(cv::Rect(0, 0, w / 3, h / 3)).setTo(cv::Scalar::all(128));
  return img;
}

TEST(CascadeEvaluatorTest, EvaluateManyEqualsEvaluateForTheClassicalRule) {
  const hog::HogExtractor hog{hog::HogOptions{}};
  const hog::HogGrid random = hog.Compute(RandomImage(170, 210, 21));
  EXPECT_GE(ExitsUsed(ExpectBatchEqualsPerWindow(CascadeEvaluator(RandomCascade(6, 8, 22)), random, 1)), 3);
  const hog::HogGrid scene = hog.Compute(SceneImage(260, 230, 23));
  EXPECT_GE(ExitsUsed(ExpectBatchEqualsPerWindow(CascadeEvaluator(GridCascade(scene, 24)), scene, 2)), 3);
}

TEST(CascadeEvaluatorTest, EvaluateManyEqualsEvaluateForBothWeightedScores) {
  const hog::HogExtractor hog{hog::HogOptions{}};
  const hog::HogGrid random = hog.Compute(RandomImage(170, 210, 31));
  const hog::HogGrid scene = hog.Compute(SceneImage(260, 230, 32));
  for (const WeightedScore score : {WeightedScore::kSignedConfidence, WeightedScore::kConfidence}) {
    const ClassicalCascade c = RandomCascade(6, 8, 33);
    std::vector<float> beta;
    for (int l = 0; l < 6; ++l) beta.push_back(0.07f * (l + 1));
    EXPECT_GE(ExitsUsed(ExpectBatchEqualsPerWindow(CascadeEvaluator(WeightedCascade(c, beta), score),
                                                   random, 3)), 3);
    const ClassicalCascade g = GridCascade(scene, 34);
    const std::vector<float> gb = QuantileBetas(g, scene);
    const auto reached =
        ExpectBatchEqualsPerWindow(CascadeEvaluator(WeightedCascade(g, gb), score), scene, 4);
    EXPECT_GE(ExitsUsed(reached), 4);
    EXPECT_GT(reached.back(), 0);  // some windows accepted: the accepted scores are compared
  }
}

TEST(CascadeEvaluatorTest, EvaluateAllEqualsEvaluate) {
  const ClassicalCascade c = RandomCascade(5, 9, 41);
  const CascadeEvaluator ev(c);
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(RandomImage(150, 170, 42));
  std::vector<float> scores;
  std::vector<int16_t> stages;
  ev.EvaluateAll(grid, &scores, &stages);
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const WindowResult r = ev.Evaluate(grid, cx, cy);
      const size_t i = size_t(cy) * grid.windows_x() + cx;
      EXPECT_EQ(std::bit_cast<uint32_t>(scores[i]), std::bit_cast<uint32_t>(r.score));
      EXPECT_EQ(stages[i], r.stages_passed);
    }
}

TEST(CascadeEvaluatorTest, AnEmptyCascadeAcceptsEverything) {
  const CascadeEvaluator ev(ClassicalCascade(hog::HogOptions{}, {}));
  const hog::HogGrid grid = hog::HogExtractor().Compute(RandomImage(64, 128, 8));
  EXPECT_TRUE(ev.Evaluate(grid, 0, 0).accepted);
  const std::vector<cv::Point> cells{{0, 0}, {0, 0}};
  WindowResult r[2];
  ev.EvaluateMany(grid, cells, r);
  EXPECT_TRUE(r[0].accepted && r[1].accepted);
  EXPECT_EQ(r[1].score, 0.5f);
}

class CascadeEvaluatorSimdTest : public ::testing::TestWithParam<hog::SimdTarget> {};

// Each target's batch kernel (16, 8 or 1 lanes) against Evaluate, window by window.
TEST_P(CascadeEvaluatorSimdTest, EvaluateManyEqualsEvaluateOnEveryTarget) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  const hog::ScopedSimdTarget t(GetParam());
  const hog::HogExtractor hog{hog::HogOptions{}};
  const hog::HogGrid scene = hog.Compute(SceneImage(260, 230, 51));
  const ClassicalCascade g = GridCascade(scene, 52);
  EXPECT_GE(ExitsUsed(ExpectBatchEqualsPerWindow(CascadeEvaluator(g), scene, 5)), 3);
  std::vector<float> beta;
  for (size_t l = 0; l < size_t(g.num_stages()); ++l) beta.push_back(0.05f * float(l + 1));
  for (const WeightedScore score : {WeightedScore::kSignedConfidence, WeightedScore::kConfidence})
    ExpectBatchEqualsPerWindow(CascadeEvaluator(WeightedCascade(g, beta), score), scene, 6);
}

// Depth-2 trees (mixed with stump stages): each target's kernel picks each lane's leaf as
// Evaluate does, for both rules and both weighted scores.
TEST_P(CascadeEvaluatorSimdTest, TreesEvaluateManyEqualsEvaluateOnEveryTarget) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  const hog::ScopedSimdTarget t(GetParam());
  const hog::HogExtractor hog{hog::HogOptions{}};
  const hog::HogGrid scene = hog.Compute(SceneImage(260, 230, 53));
  const ClassicalCascade g = GridCascade(scene, 54, /*trees=*/true);
  ASSERT_TRUE(g.stages()[0].trees());
  ASSERT_FALSE(g.stages()[1].trees());
  EXPECT_GE(ExitsUsed(ExpectBatchEqualsPerWindow(CascadeEvaluator(g), scene, 7)), 3);
  const std::vector<float> beta = QuantileBetas(g, scene);
  for (const WeightedScore score : {WeightedScore::kSignedConfidence, WeightedScore::kConfidence}) {
    const auto reached =
        ExpectBatchEqualsPerWindow(CascadeEvaluator(WeightedCascade(g, beta), score), scene, 8);
    EXPECT_GE(ExitsUsed(reached), 4);
    EXPECT_GT(reached.back(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, CascadeEvaluatorSimdTest, LOOKOUT_ALL_SIMD_TARGETS);

// Trees against the cascade's own descriptor-level rules: the stages passed and margins of
// the classical rule (Stage::Score with Stage::Leaf), the weighted rule's confidences
// (Stage::Omega), and C_L <= 1 (omega_max takes each tree's larger leaf).
TEST(CascadeEvaluatorTest, TreeStagesMatchTheCascadeOnEveryWindow) {
  const hog::HogGrid grid = hog::HogExtractor{hog::HogOptions{}}.Compute(SceneImage(220, 240, 55));
  const ClassicalCascade c = GridCascade(grid, 56, /*trees=*/true);
  const CascadeEvaluator ev(c);
  const WeightedCascade w(c, QuantileBetas(c, grid));
  const CascadeEvaluator ew(w);
  std::vector<float> conf;
  std::vector<int> reached(c.num_stages() + 1, 0);
  int low = 0, high = 0;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      const WindowResult r = ev.Evaluate(grid, cx, cy);
      ASSERT_EQ(r.stages_passed, static_cast<int>(c.StagesPassed(d.data())));
      const int e = r.accepted ? int(c.num_stages()) - 1 : r.stages_passed;
      EXPECT_EQ(r.margin, c.stages()[e].Score(d.data()) - c.stages()[e].alpha());
      ++reached[r.stages_passed];
      const WindowResult q = ew.Evaluate(grid, cx, cy);
      ASSERT_EQ(q.stages_passed, static_cast<int>(w.StagesPassed(d.data())));
      w.Confidences(d.data(), &conf);
      EXPECT_LE(conf.back(), 1.f);
      const Stage& s0 = c.stages()[0];
      // Stage::Leaf follows the split: count both sides to see the test exercise them.
      (&s0.Leaf(0, d.data()) == &s0.stumps()[0] ? low : high) += 1;
      EXPECT_EQ(&s0.Leaf(0, d.data()) == &s0.stumps()[0], d[s0.splits()[0].feature] <= s0.splits()[0].threshold);
    }
  EXPECT_GE(ExitsUsed(reached), 3);
  EXPECT_GT(low, 0);
  EXPECT_GT(high, 0);
}

}  // namespace
}  // namespace lookout::cascade
