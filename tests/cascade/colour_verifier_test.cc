#include "cascade/colour_verifier.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cascade/weighted_cascade.h"
#include "hogcore/window_channels.h"
#include "tests/cascade/cascade_test_util.h"

namespace lookout::cascade {
namespace {

// Depth-2 trees on random features of the whole verifier descriptor.
Stage RandomTrees(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  const int dims = hog::WindowChannelsDescriptorSize(hog::HogOptions{});
  std::uniform_int_distribution<int> f(0, dims - 1);
  std::uniform_real_distribution<float> t(0.f, 1.f), v(-1.f, 1.f);
  std::vector<Split> splits;
  std::vector<Stump> leaves;
  for (int j = 0; j < n; ++j) {
    splits.push_back({f(rng), t(rng)});
    leaves.push_back({f(rng), t(rng), v(rng), v(rng)});
    leaves.push_back({f(rng), t(rng), v(rng), v(rng)});
  }
  return Stage(splits, leaves, 0.f);
}

TEST(ColourVerifierTest, ItsBoundsHoldEverySum) {
  const ColourVerifier cv(hog::HogOptions{}, RandomTrees(30, 4));
  EXPECT_EQ(cv.descriptor_size(), 3780 + 384);
  EXPECT_LT(cv.min_sum(), cv.max_sum());
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> x(0.f, 1.f);
  std::vector<float> d(size_t(cv.descriptor_size()));
  float lo = 1e9f, hi = -1e9f;
  for (int k = 0; k < 2000; ++k) {
    for (float& e : d) e = x(rng);
    const float s = cv.Sum(d.data());
    EXPECT_EQ(s, cv.stage().Score(d.data()));
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  EXPECT_GE(lo, cv.min_sum());
  EXPECT_LE(hi, cv.max_sum());
  // The bounds are the leaves' extremes: a descriptor of 0s or 1s nears neither by chance,
  // but the sum of per-tree extremes is what they are.
  float want_lo = 0, want_hi = 0;
  const auto& l = cv.stage().stumps();
  for (size_t j = 0; j < l.size(); j += 2) {
    want_lo += std::min({l[j].v1, l[j].v2, l[j + 1].v1, l[j + 1].v2});
    want_hi += std::max({l[j].v1, l[j].v2, l[j + 1].v1, l[j + 1].v2});
  }
  EXPECT_NEAR(cv.min_sum(), want_lo, 1e-4);
  EXPECT_NEAR(cv.max_sum(), want_hi, 1e-4);
}

TEST(ColourVerifierTest, RefusesAFeatureOutsideItsDescriptor) {
  const int dims = hog::WindowChannelsDescriptorSize(hog::HogOptions{});
  EXPECT_NO_THROW(ColourVerifier(hog::HogOptions{}, Stage({Stump{dims - 1, 0.f, -1.f, 1.f}}, 0.f)));
  EXPECT_THROW(ColourVerifier(hog::HogOptions{}, Stage({Stump{dims, 0.f, -1.f, 1.f}}, 0.f)),
               std::invalid_argument);
  EXPECT_THROW(ColourVerifier(hog::HogOptions{}, Stage({Split{dims + 3, 0.f}},
                                                       {Stump{0, 0.f, -1.f, 1.f}, Stump{1, 0.f, -1.f, 1.f}}, 0.f)),
               std::invalid_argument);
}

TEST(ColourVerifierTest, AttachingOneClearsTheOperatingPointAndNeedsTheModelsHog) {
  const WeightedCascade w = WeightedCascade(testing::RandomCascade(3, 5, 2), {0.f, 0.1f, 0.2f})
                                .WithOperatingMinScore(2.75f);
  const ColourVerifier v(hog::HogOptions{}, RandomTrees(3, 1));
  const WeightedCascade wv = w.WithVerifier(v);
  ASSERT_TRUE(wv.verifier().has_value());
  EXPECT_EQ(*wv.verifier(), v);
  EXPECT_FALSE(wv.operating_min_score().has_value());
  EXPECT_FALSE(wv.SameClassifier(w));
  EXPECT_TRUE(wv.SameClassifier(wv.WithOperatingMinScore(2.9f)));
  hog::HogOptions other;
  other.window_height = 96;
  EXPECT_THROW(w.WithVerifier(ColourVerifier(other, Stage({Stump{0, 0.f, -1.f, 1.f}}, 0.f))),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::cascade
