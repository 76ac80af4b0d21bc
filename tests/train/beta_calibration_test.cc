#include "train/beta_calibration.h"

#include <gtest/gtest.h>

#include <random>

#include "cascade/cascade_evaluator.h"

namespace lookout::train {
namespace {

cascade::ClassicalCascade Cascade(uint32_t seed) {
  std::mt19937 rng(seed);
  const hog::HogOptions hog;
  std::uniform_int_distribution<int> f(0, 50);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<cascade::Stage> stages;
  for (int k = 0; k < 5; ++k) {
    std::vector<cascade::Stump> s;
    for (int j = 0; j < 6; ++j) s.push_back({f(rng), 0.5f, -u(rng), u(rng)});
    stages.emplace_back(s, -1.f);
  }
  return cascade::ClassicalCascade(hog, stages);
}

TEST(BetaCalibrationTest, KeepsTheTargetHitRateWithNonDecreasingBetas) {
  const auto c = Cascade(1);
  const int D = c.hog().DescriptorSize(), n = 400;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<float> pos(size_t(n) * D);
  for (float& v : pos) v = u(rng);
  BetaCalibration r;
  const auto w = CalibrateWeightedCascade(c, pos.data(), n, 0.9, &r);
  EXPECT_DOUBLE_EQ(r.target_hit_rate, 0.9);
  EXPECT_GE(r.achieved_hit_rate, 0.9);
  EXPECT_LT(r.achieved_hit_rate, 0.9 + 5.0 / n);  // ties aside, not more than asked
  int accepted = 0;
  for (int i = 0; i < n; ++i) accepted += w.StagesPassed(pos.data() + size_t(i) * D) == 5;
  EXPECT_DOUBLE_EQ(r.achieved_hit_rate, double(accepted) / n);
  for (size_t l = 1; l < r.beta.size(); ++l) EXPECT_GE(r.beta[l], r.beta[l - 1]);
  int rejected = 0;
  for (int x : r.rejected) rejected += x;
  EXPECT_EQ(rejected, n - accepted);
  // Default target: the classical cascade's own hit rate on the set.
  BetaCalibration d;
  CalibrateWeightedCascade(c, pos.data(), n, 0, &d);
  EXPECT_DOUBLE_EQ(d.target_hit_rate, d.classical_hit_rate);
  EXPECT_GE(d.achieved_hit_rate, d.classical_hit_rate);
}

}  // namespace
}  // namespace lookout::train
