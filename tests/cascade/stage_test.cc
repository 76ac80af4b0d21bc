#include "cascade/stage.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace lookout::cascade {
namespace {

TEST(StageTest, ScoreIsTheSumOfItsWeakResponses) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<Stump> stumps;
  for (int j = 0; j < 20; ++j) stumps.push_back({j % 7, u(rng) * 0.5f, u(rng), u(rng)});
  const Stage stage(stumps, 0.1f);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<float> x(7);
    for (float& v : x) v = u(rng);
    float sum = 0.f;
    for (const Stump& s : stumps) sum += x[s.feature] <= s.threshold ? s.v1 : s.v2;
    EXPECT_EQ(stage.Score(x.data()), sum);
    EXPECT_EQ(stage.Passes(x.data()), sum >= 0.1f);
  }
}

TEST(StageTest, StumpBranchesFollowTheThreshold) {
  const Stump s{0, 0.5f, -2.f, 3.f};
  EXPECT_EQ(s.Eval(0.5f), -2.f);  // x <= theta: v1
  EXPECT_EQ(s.Eval(0.51f), 3.f);
  EXPECT_TRUE(s.PositiveDecision(0.6f));
  EXPECT_FALSE(s.PositiveDecision(0.4f));
  EXPECT_EQ(s.PositiveValue(), 3.f);
  const Stump flipped{0, 0.5f, 1.f, -1.f};  // the low branch votes "person"
  EXPECT_TRUE(flipped.PositiveDecision(0.1f));
  EXPECT_EQ(flipped.PositiveValue(), 1.f);
  const Stump negative{0, 0.5f, -1.f, -0.5f};  // both outputs negative: no positive value
  EXPECT_EQ(negative.PositiveValue(), 0.f);
}

TEST(StageTest, RejectsAnEmptyStage) {
  EXPECT_THROW(Stage({}, 0.f), std::invalid_argument);
  EXPECT_THROW(Stage(std::vector<Split>{}, std::vector<Stump>{}, 0.f), std::invalid_argument);
  // Two leaves per tree.
  EXPECT_THROW(Stage(std::vector<Split>{{0, 0.f}}, std::vector<Stump>{{1, 0.f, 1.f, 2.f}}, 0.f),
               std::invalid_argument);
}

// A depth-2 tree: the split on feature 0 picks the low or the high leaf stump; the leaf's
// own feature and threshold give the output. Worked by hand.
TEST(StageTest, ATreeAppliesTheLeafItsSplitChooses) {
  const Stump low{1, 0.2f, -1.f, 2.f}, high{2, 0.7f, 0.5f, -3.f};
  const Stage tree(std::vector<Split>{{0, 0.5f}}, std::vector<Stump>{low, high}, 1.f);
  EXPECT_TRUE(tree.trees());
  EXPECT_EQ(tree.size(), 1u);
  const float a[3] = {0.5f, 0.1f, 9.f};   // low side (x0 <= 0.5), x1 <= 0.2: -1
  const float b[3] = {0.4f, 0.3f, 9.f};   // low side, x1 > 0.2: 2
  const float c[3] = {0.6f, 0.f, 0.7f};   // high side, x2 <= 0.7: 0.5
  const float d[3] = {0.6f, 0.f, 0.8f};   // high side, x2 > 0.7: -3
  EXPECT_EQ(tree.Score(a), -1.f);
  EXPECT_EQ(tree.Score(b), 2.f);
  EXPECT_EQ(tree.Score(c), 0.5f);
  EXPECT_EQ(tree.Score(d), -3.f);
  EXPECT_FALSE(tree.Passes(a));
  EXPECT_TRUE(tree.Passes(b));
  // Weighted rule: the chosen leaf's positive decision and value; omega_max takes the larger
  // leaf's positive value (2 against 0.5), so C = omega / omega_max <= 1.
  EXPECT_EQ(tree.MaxOmega(), 2.f);
  EXPECT_EQ(tree.Omega(a), 0.f);
  EXPECT_EQ(tree.Omega(b), 2.f);
  EXPECT_EQ(tree.Omega(c), 0.5f);  // v1 = 0.5 > v2: the low branch is the positive one
  EXPECT_EQ(tree.Omega(d), 0.f);
  EXPECT_EQ(&tree.Leaf(0, c), &tree.stumps()[1]);
}

}  // namespace
}  // namespace lookout::cascade
