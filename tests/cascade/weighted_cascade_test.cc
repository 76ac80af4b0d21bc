#include "cascade/weighted_cascade.h"

#include <gtest/gtest.h>

#include "tests/cascade/cascade_test_util.h"

namespace lookout::cascade {
namespace {

TEST(WeightedCascadeTest, OmegaMaxIsTheSumOfPositiveValues) {
  const ClassicalCascade c = testing::RandomCascade(3, 5, 21);
  float sum = 0.f;
  for (const Stage& s : c.stages())
    for (const Stump& t : s.stumps()) sum += std::max(0.f, std::max(t.v1, t.v2));
  const WeightedCascade w(c, {0.f, 0.f, 0.f});
  EXPECT_FLOAT_EQ(w.omega_max(), sum);
}

TEST(WeightedCascadeTest, ConfidenceGrowsStageByStageWithinZeroAndOne) {
  const ClassicalCascade c = testing::RandomCascade(6, 7, 22);
  const WeightedCascade w(c, std::vector<float>(6, 0.f));
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(testing::RandomImage(96, 160, 9));
  std::vector<float> conf;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      w.Confidences(d.data(), &conf);
      float sum = 0.f;
      for (size_t l = 0; l < conf.size(); ++l) {
        sum += c.stages()[l].Omega(d.data());
        EXPECT_FLOAT_EQ(conf[l], sum / w.omega_max());  // Eq. 6
        EXPECT_GE(conf[l], 0.f);
        EXPECT_LE(conf[l], 1.f + 1e-6f);
        if (l > 0) EXPECT_GE(conf[l], conf[l - 1]);
      }
    }
}

TEST(WeightedCascadeTest, RefusesBetasThatDoNotMatchTheStages) {
  const ClassicalCascade c = testing::RandomCascade(3, 2, 23);
  EXPECT_THROW(WeightedCascade(c, {0.1f}), std::invalid_argument);
  EXPECT_THROW(WeightedCascade(ClassicalCascade(c.hog(), {}), {}), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::cascade
