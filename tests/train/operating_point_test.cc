#include "train/operating_point.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "cascade/cascade_evaluator.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/image_pyramid.h"
#include "tests/cascade/cascade_test_util.h"
#include "train/rejection_profile.h"

namespace lookout::train {
namespace {

using cascade::testing::RandomCascade;
using cascade::testing::RandomImage;

// Every weighted signed score of the accepted windows of the images' report pyramids,
// computed here window by window (CascadeEvaluator::Evaluate), and the classical count.
void Measure(const cascade::ClassicalCascade& c, const cascade::WeightedCascade& w,
             const std::vector<cv::Mat>& images, std::vector<float>* scores, int64_t* classical) {
  const cascade::CascadeEvaluator ec(c), ew(w);
  const hog::HogExtractor x(c.hog());
  *classical = 0;
  for (const cv::Mat& img : images)
    hog::ForEachPyramidLevel(img, x, ReportPyramid(1.25), [&](double, const hog::HogGrid& g) {
      for (int cy = 0; cy < g.windows_y(); ++cy)
        for (int cx = 0; cx < g.windows_x(); ++cx) {
          *classical += ec.Evaluate(g, cx, cy).accepted;
          const cascade::WindowResult r = ew.Evaluate(g, cx, cy);
          if (r.accepted) scores->push_back(r.score);
        }
    });
}

// Betas of 0 accept every window, far more than the classical rule: the floor must report
// at most the classical count, and be the lowest such floor (one accepted score lower
// reports more).
TEST(OperatingPointTest, ReportsNoMoreThanTheClassicalRuleAndIsTheLowestSuchFloor) {
  const cascade::ClassicalCascade c = RandomCascade(4, 8, 61);
  const cascade::WeightedCascade w(c, std::vector<float>(4, 0.f));
  const std::vector<cv::Mat> images{RandomImage(160, 200, 62), RandomImage(120, 260, 63)};
  const OperatingPoint op = ChooseOperatingPoint(c, w, images);
  std::vector<float> scores;
  int64_t classical = 0;
  Measure(c, w, images, &scores, &classical);
  EXPECT_EQ(op.classical_accepted, classical);
  EXPECT_EQ(op.weighted_accepted, int64_t(scores.size()));
  ASSERT_GT(op.weighted_accepted, op.classical_accepted);
  ASSERT_GT(classical, 0);
  const auto reported = [&](float floor) {
    return std::count_if(scores.begin(), scores.end(), [&](float s) { return s >= floor; });
  };
  EXPECT_EQ(op.reported, reported(op.min_score));
  EXPECT_LE(op.reported, classical);
  EXPECT_GE(op.min_score, 3.5f);
  EXPECT_LE(op.min_score, 4.f);
  // The next accepted score below the floor would report more than the classical rule.
  float below = -1.f;
  for (float s : scores)
    if (s < op.min_score) below = std::max(below, s);
  ASSERT_GE(below, 3.5f);
  EXPECT_GT(reported(below), classical);
  // The floor goes into the model, and the model refuses one outside [L - 0.5, L].
  EXPECT_EQ(*w.WithOperatingMinScore(op.min_score).operating_min_score(), op.min_score);
  EXPECT_THROW(w.WithOperatingMinScore(3.4f), std::invalid_argument);
  EXPECT_THROW(w.WithOperatingMinScore(4.1f), std::invalid_argument);
}

// A weighted rule that accepts no more than the classical one needs no floor: L - 0.5.
TEST(OperatingPointTest, NoFloorWhenTheWeightedRuleAcceptsNoMore) {
  const cascade::ClassicalCascade c = RandomCascade(3, 6, 64);
  const cascade::WeightedCascade strict(c, std::vector<float>(3, 1.f));  // C <= 1: few pass
  const OperatingPoint op = ChooseOperatingPoint(c, strict, {RandomImage(150, 190, 65)});
  EXPECT_LE(op.weighted_accepted, op.classical_accepted);
  EXPECT_EQ(op.min_score, 2.5f);
  EXPECT_EQ(op.reported, op.weighted_accepted);
  EXPECT_THROW(ChooseOperatingPoint(c, strict, {}), std::invalid_argument);
  EXPECT_THROW(ChooseOperatingPoint(RandomCascade(3, 6, 66), strict, {RandomImage(80, 140, 1)}),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::train
