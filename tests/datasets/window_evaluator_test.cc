#include "datasets/window_evaluator.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <random>

#include "cascade/scoring/linear_window_scorer.h"
#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

WindowEvalResult Constructed() {
  WindowEvalResult r;
  r.positive_scores = {0.5f, 1.5f, 2.5f, 3.5f};
  for (int i = 0; i < 2; ++i) r.negative_scores.push_back(3.f);
  for (int i = 0; i < 8; ++i) r.negative_scores.push_back(2.f);
  for (int i = 0; i < 90; ++i) r.negative_scores.push_back(1.f);
  for (int i = 0; i < 900; ++i) r.negative_scores.push_back(0.f);
  r.positives = 4;
  r.negative_windows = 1000;
  return r;
}

TEST(WindowEvaluatorTest, MissRateAtFppwByHand) {
  const auto r = Constructed();
  // 1e-2: 10 false positives allowed, the threshold lies above the 11th score (1.0).
  auto p = MissRateAtFppw(r, 1e-2);
  EXPECT_TRUE(p.reachable);
  EXPECT_DOUBLE_EQ(p.miss_rate, 0.25);
  // 1e-3: one allowed; the 2nd score is 3.0 (tied with the 1st), so only 3.5 passes.
  p = MissRateAtFppw(r, 1e-3);
  EXPECT_TRUE(p.reachable);
  EXPECT_DOUBLE_EQ(p.miss_rate, 0.75);
  // 1e-4 needs 10000 windows: not reachable, the zero-false-positive bound is given.
  p = MissRateAtFppw(r, 1e-4);
  EXPECT_FALSE(p.reachable);
  EXPECT_DOUBLE_EQ(p.miss_rate, 0.75);
}

TEST(WindowEvaluatorTest, DetCurveCornersByHand) {
  const auto c = WindowDetCurve(Constructed());
  const std::vector<std::pair<double, double>> expected = {
      {0, 1}, {0, 0.75}, {0.002, 0.5}, {0.01, 0.25}, {0.1, 0}};
  ASSERT_EQ(c.size(), expected.size());
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_DOUBLE_EQ(c[i].false_positives, expected[i].first) << i;
    EXPECT_DOUBLE_EQ(c[i].miss_rate, expected[i].second) << i;
  }
}

cv::Mat Noise(int w, int h, uint32_t seed) {
  cv::Mat m(h, w, CV_8UC3);
  cv::randu(m, 0, 255);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

TEST(WindowEvaluatorTest, ScoresEveryWindowAndCountsMissingImages) {
  const auto dir = testing::ScratchDir("eval");
  std::ofstream pos(dir / "pos.lst"), neg(dir / "neg.lst");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir / ("p" + std::to_string(i) + ".png")).string(), Noise(96, 160, i));
    pos << "p" << i << ".png\n";
  }
  pos << "absent.png\n";
  for (int i = 0; i < 2; ++i) {
    cv::imwrite((dir / ("n" + std::to_string(i) + ".png")).string(), Noise(150 + 30 * i, 170, 9 + i));
    neg << "n" << i << ".png\n";
  }
  neg << "gone.png\n";
  pos.close();
  neg.close();
  hog::HogOptions h;
  std::vector<float> w(size_t(h.DescriptorSize()));
  std::mt19937 rng(3);
  for (auto& v : w) v = std::uniform_real_distribution<float>(-1, 1)(rng);
  const scoring::LinearWindowScorer scorer("random", w, 0.25f, h);
  WindowEvalOptions o;
  o.pyramid.first_scale = 1.5;
  const auto r = EvaluateWindows(scorer, ReadListFile(dir / "pos.lst", dir),
                                 ReadListFile(dir / "neg.lst", dir), o);
  EXPECT_EQ(r.positives, 3);
  EXPECT_EQ(r.positive_images, 3);
  EXPECT_EQ(r.negative_images, 2);
  ASSERT_EQ(r.skipped.size(), 2u);
  EXPECT_NE(r.skipped[0].find("absent.png (list line 4)"), std::string::npos) << r.skipped[0];
  EXPECT_EQ(r.negative_windows, hog::CountPyramidWindows({150, 170}, h, o.pyramid) +
                                    hog::CountPyramidWindows({180, 170}, h, o.pyramid));
  EXPECT_TRUE(std::is_sorted(r.negative_scores.rbegin(), r.negative_scores.rend()));
  // A positive's score is the scorer's score of the crop's H96 window at (16, 16).
  const hog::HogExtractor ex(h);
  const cv::Mat p1 = cv::imread((dir / "p1.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_NEAR(r.positive_scores[1], scorer.ScoreDescriptor(ex.ComputeWindow(p1, {16, 16}).data()),
              1e-3);
}

}  // namespace
}  // namespace lookout::datasets
