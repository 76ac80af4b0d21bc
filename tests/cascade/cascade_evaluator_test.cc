#include "cascade/cascade_evaluator.h"

#include <gtest/gtest.h>

#include "tests/cascade/cascade_test_util.h"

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

TEST(CascadeEvaluatorTest, AnEmptyCascadeAcceptsEverything) {
  const CascadeEvaluator ev(ClassicalCascade(hog::HogOptions{}, {}));
  const hog::HogGrid grid = hog::HogExtractor().Compute(RandomImage(64, 128, 8));
  EXPECT_TRUE(ev.Evaluate(grid, 0, 0).accepted);
}

}  // namespace
}  // namespace lookout::cascade
