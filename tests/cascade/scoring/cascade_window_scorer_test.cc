#include "cascade/scoring/cascade_window_scorer.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hogcore/hog_extractor.h"
#include "tests/cascade/verifier_test_util.h"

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

// The verifier's sum counts as one more stage of the signed sum: AcceptAll's R = 1 of
// [-1, 1], the verifier's v = +-1 of [-1, 1], so final = 0.5 + 0.5 (2 + v + 1) / 4.
TEST(CascadeWindowScorerTest, AVerifierReranksAcceptedWindowsByTheSignedSumWithItsOwn) {
  const cascade::WeightedCascade w = cascade::testing::AcceptAll();
  const CascadeWindowScorer s(w.WithVerifier(cascade::testing::RedVerifier()), "v");
  EXPECT_TRUE(s.Verifies());
  EXPECT_FALSE(CascadeWindowScorer(w, "plain").Verifies());
  EXPECT_FALSE(CascadeWindowScorer(w.WithVerifier(cascade::testing::RedVerifier()), "paper",
                                   cascade::WeightedScore::kConfidence).Verifies());
  cv::Mat img(200, 400, CV_8UC3, cv::Scalar(128, 128, 128));
  img(cv::Rect(0, 0, 200, 200)).setTo(cv::Scalar(0, 0, 255));  // red left half
  const std::vector<cv::Rect2d> windows{{10, 10, 64, 128}, {250, 10, 64, 128}, {20, 30, 64, 128},
                                        {160, 0, 128, 256}};
  std::vector<float> scores{1.f, 1.f, 0.2f, 1.f};
  const hog::HogGrid grid = hog::HogExtractor().Compute(img);
  const std::vector<cv::Point> cells(4, cv::Point(0, 0));  // the HOG part: AcceptAll reads none
  const hog::WindowColour colour(img);
  s.Verify(grid, cells, colour, windows, scores);
  EXPECT_FLOAT_EQ(scores[0], 1.f);    // red: v = +1
  EXPECT_FLOAT_EQ(scores[1], 0.75f);  // grey: v = -1
  EXPECT_EQ(scores[2], 0.2f);         // rejected: left alone
  // Twice the size: its middle cell (x 208-224) lies in the grey half, although the cell
  // (3, 8) of a 64-wide window there (x 184-192) would be red.
  EXPECT_FLOAT_EQ(scores[3], 0.75f);
  EXPECT_FLOAT_EQ(s.VerifiedScore(0.5f, 1.f), 0.75f);
  EXPECT_FLOAT_EQ(s.VerifiedScore(0.5f, -1.f), 0.5f);
  EXPECT_FLOAT_EQ(s.VerifiedScore(1.f, 100.f), 1.f);  // clamped to the verifier's range
  for (float g : {0.5f, 0.6f, 0.9f, 1.f}) {
    EXPECT_GE(s.MaxVerifiedScore(g), s.VerifiedScore(g, 1.f));
    EXPECT_LT(s.VerifiedScore(g, -1.f), s.VerifiedScore(g, 1.f));
  }
  std::vector<float> two(1, 1.f);
  EXPECT_THROW(s.Verify(grid, cells, colour, windows, two), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::scoring
