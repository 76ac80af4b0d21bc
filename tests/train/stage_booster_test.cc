#include "train/stage_booster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace lookout::train {
namespace {

struct Problem {
  std::vector<std::vector<float>> rows;
  std::vector<const float*> ptrs;
  int np = 0;
};

// Two overlapping Gaussian classes in 10 dimensions (positives first).
Problem TwoClasses(int np, int nn, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  Problem p;
  p.np = np;
  for (int i = 0; i < np + nn; ++i) {
    std::vector<float> r(10);
    for (int d = 0; d < 10; ++d) r[d] = g(rng) + (i < np && d < 4 ? 1.2f : 0.f);
    p.rows.push_back(r);
  }
  for (auto& r : p.rows) p.ptrs.push_back(r.data());
  return p;
}

TEST(StageBoosterTest, WeightsStayNormalisedAndScoresAreSumsOfWeakResponses) {
  const Problem p = TwoClasses(200, 300, 1);
  StageBooster b(p.ptrs, p.np, 10, 0.99);
  for (int t = 0; t < 15; ++t) {
    b.AddWeak();
    const double sum = std::accumulate(b.weights().begin(), b.weights().end(), 0.0);
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (double w : b.weights()) EXPECT_GT(w, 0.0);
    const cascade::Stage stage = b.MakeStage();
    for (size_t i = 0; i < p.ptrs.size(); i += 7) {
      float r = 0.f;
      for (const auto& s : b.stumps()) r += s.Eval(p.ptrs[i][s.feature]);
      EXPECT_EQ(b.scores()[i], r);
      EXPECT_EQ(stage.Score(p.ptrs[i]), r);
    }
  }
}

TEST(StageBoosterTest, KeepsTheMinimumHitRateAndLowersFalseAlarms) {
  const Problem p = TwoClasses(300, 400, 2);
  StageBooster b(p.ptrs, p.np, 10, 0.995);
  b.AddWeak();
  const double first = b.false_alarm();
  for (int t = 0; t < 30; ++t) {
    b.AddWeak();
    const cascade::Stage stage = b.MakeStage();
    int hits = 0;
    for (int i = 0; i < p.np; ++i) hits += stage.Passes(p.ptrs[i]);
    EXPECT_GE(hits, std::ceil(0.995 * p.np - 1e-9));
    EXPECT_DOUBLE_EQ(b.hit_rate(), double(hits) / p.np);
  }
  EXPECT_LT(b.false_alarm(), first);
  EXPECT_LT(b.false_alarm(), 0.6);
}

// XOR of two features' signs: no sum of stumps on x0 and x1 separates it (each stump alone
// carries no information), one depth-2 tree does. The tree's leaves come from each side of
// the split alone, and the stage built from it scores as the booster does.
TEST(StageBoosterTest, DepthTwoTreesLearnWhatStumpsCannot) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Problem p;
  std::vector<std::vector<float>> pos, neg;
  while (pos.size() < 200 || neg.size() < 200) {
    std::vector<float> r{u(rng), u(rng), u(rng)};
    if (std::abs(r[0]) < 0.05f || std::abs(r[1]) < 0.05f) continue;
    auto& side = (r[0] > 0) != (r[1] > 0) ? pos : neg;
    if (side.size() < 200) side.push_back(r);
  }
  p.np = 200;
  p.rows = pos;
  p.rows.insert(p.rows.end(), neg.begin(), neg.end());
  for (auto& r : p.rows) p.ptrs.push_back(r.data());
  auto error_after = [&](int depth, int rounds) {
    StageBooster b(p.ptrs, p.np, 3, 0.99, depth);
    for (int t = 0; t < rounds; ++t) b.AddWeak();
    EXPECT_EQ(b.size(), size_t(rounds));
    const cascade::Stage stage = b.MakeStage();
    EXPECT_EQ(stage.trees(), depth == 2);
    int wrong = 0;
    for (size_t i = 0; i < p.ptrs.size(); ++i) {
      EXPECT_EQ(stage.Score(p.ptrs[i]), b.scores()[i]);
      wrong += (stage.Score(p.ptrs[i]) > 0) != (int(i) < p.np);
    }
    return double(wrong) / double(p.ptrs.size());
  };
  EXPECT_LT(error_after(2, 6), 0.03);
  EXPECT_GT(error_after(1, 6), 0.2);
  EXPECT_THROW(StageBooster(p.ptrs, p.np, 3, 0.99, 3), std::invalid_argument);
}

TEST(StageBoosterTest, ThresholdKeepsCeilOfTheHitRate) {
  EXPECT_EQ(StageThreshold({5, 1, 3, 2, 4}, 0.8), 2.f);  // keep 4 of 5
  EXPECT_EQ(StageThreshold({5, 1, 3, 2, 4}, 1.0), 1.f);
  std::vector<float> s(1000);
  std::iota(s.begin(), s.end(), 0.f);
  EXPECT_EQ(StageThreshold(s, 0.999), 1.f);  // 999 kept, not 1000 by rounding
}

}  // namespace
}  // namespace lookout::train
