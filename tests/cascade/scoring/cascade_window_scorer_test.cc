#include "cascade/scoring/cascade_window_scorer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hogcore/hog_extractor.h"

namespace lookout::scoring {
namespace {

TEST(CascadeWindowScorerTest, ScoresFollowTheEvaluatorAndItsThreshold) {
  const hog::HogOptions hog;
  std::vector<cascade::Stage> stages;
  for (int k = 0; k < 3; ++k)
    stages.emplace_back(std::vector<cascade::Stump>{{k * 100, 0.1f, -1.f, 1.f}, {k * 7 + 3, 0.05f, -0.5f, 0.5f}}, 0.f);
  const cascade::ClassicalCascade c(hog, stages);
  const CascadeWindowScorer s(c, "cascade-3");
  EXPECT_EQ(s.Name(), "cascade-3");
  EXPECT_EQ(s.DecisionThreshold(), 2.5f);
  cv::Mat img(200, 150, CV_8UC1);
  cv::randu(img, 0, 255);
  const hog::HogGrid grid = hog::HogExtractor(hog).Compute(img);
  std::vector<float> scores;
  s.ScoreWindows(grid, &scores);
  ASSERT_EQ(scores.size(), size_t(grid.windows_x() * grid.windows_y()));
  int accepted = 0;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      const bool acc = c.Accepts(d.data());
      accepted += acc;
      EXPECT_EQ(scores[cy * grid.windows_x() + cx] >= s.DecisionThreshold(), acc);
    }
  EXPECT_GT(accepted, 0);
  EXPECT_LT(accepted, static_cast<int>(scores.size()));
  hog::HogOptions other = hog;
  other.bins = 12;
  EXPECT_THROW(s.ScoreWindows(hog::HogExtractor(other).Compute(img), &scores), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::scoring
