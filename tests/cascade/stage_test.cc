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
}

}  // namespace
}  // namespace lookout::cascade
