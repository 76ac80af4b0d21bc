#include "train/verifier_trainer.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <vector>

#include "cascade/scoring/cascade_window_scorer.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/image_pyramid.h"
#include "tests/cascade/verifier_test_util.h"
#include "train/rejection_profile.h"

namespace lookout::train {
namespace {

// A flat colour: its HOG is all zeros at every scale, so only the colour cells can tell
// the classes apart.
cv::Mat Flat(int w, int h, cv::Scalar bgr) { return cv::Mat(h, w, CV_8UC3, bgr); }

// Positives: red crops; negatives: green and grey photographs. AcceptAll accepts every
// window, so every window of the negatives is a hard negative.
struct Data {
  std::vector<cv::Mat> pos, neg;
  Data() {
    for (int i = 0; i < 24; ++i) pos.push_back(Flat(96, 160, cv::Scalar(20 + i, 20, 200 + i)));
    for (int i = 0; i < 4; ++i)
      neg.push_back(Flat(200, 260, i % 2 ? cv::Scalar(40, 180 + 10 * i, 40) : cv::Scalar::all(90 + 20 * i)));
  }
};

TEST(VerifierTrainerTest, LearnsTheColourThatTellsPositivesFromTheAcceptedWindows) {
  const Data data;
  const cascade::WeightedCascade model = cascade::testing::AcceptAll().WithOperatingMinScore(1.f);
  VerifierTrainOptions o;
  o.weak = 4;
  o.max_negatives = 300;
  o.operating_every = 2;  // photographs 1 and 3 are held out
  const VerifierTrainResult r = TrainVerifier(model, data.pos, data.neg, o);
  EXPECT_EQ(r.positives, 24);
  EXPECT_EQ(r.mining_images, 2);
  EXPECT_EQ(r.operating_images, 2);
  hog::PyramidOptions mining;
  mining.scale_step = o.scale_step;
  mining.max_levels = 1 << 20;
  mining.interpolation = hog::PyramidInterpolation::kAreaWhenShrinking;
  const int64_t mined = hog::CountPyramidWindows(data.neg[0].size(), model.hog(), mining) +
                          hog::CountPyramidWindows(data.neg[2].size(), model.hog(), mining);
  EXPECT_EQ(r.negatives_accepted, mined);
  EXPECT_EQ(r.negatives_used, std::min<int64_t>(300, mined));
  EXPECT_GT(r.channel_leaves, 0);
  EXPECT_EQ(r.hog_leaves + r.channel_leaves, 2 * o.weak);  // depth-2 trees: two leaves each
  ASSERT_TRUE(r.model.verifier().has_value());
  EXPECT_TRUE(r.model.classical().SameClassifier(model.classical()));
  // The verified model ranks a red crop above every window of a held-out photograph.
  const scoring::CascadeWindowScorer s(r.model, "v");
  const hog::HogExtractor hx;
  std::vector<float> pos_score{1.f};
  const std::vector<cv::Rect2d> crop_window{{16, 16, 64, 128}};
  const std::vector<cv::Point> crop_cell{{2, 2}};
  s.Verify(hx.Compute(data.pos[3]), crop_cell, hog::WindowColour(data.pos[3]), crop_window, pos_score);
  std::vector<cv::Rect2d> windows;
  std::vector<cv::Point> cells;
  for (int y = 0; y + 128 <= data.neg[1].rows; y += 16)
    for (int x = 0; x + 64 <= data.neg[1].cols; x += 16) {
      windows.emplace_back(x, y, 64, 128);
      cells.emplace_back(x / 8, y / 8);
    }
  std::vector<float> neg_scores(windows.size(), 1.f);
  s.Verify(hx.Compute(data.neg[1]), cells, hog::WindowColour(data.neg[1]), windows, neg_scores);
  for (float v : neg_scores) EXPECT_LT(v, pos_score[0]);
  // Operating point: the unverified model reported every window of the held-out photographs
  // (all score 1 = its floor), so the verified one reports them all too.
  ASSERT_TRUE(r.has_operating_point);
  const int64_t held = hog::CountPyramidWindows(data.neg[1].size(), model.hog(), ReportPyramid(1.25)) +
                       hog::CountPyramidWindows(data.neg[3].size(), model.hog(), ReportPyramid(1.25));
  EXPECT_EQ(r.operating_reported, held);
  EXPECT_EQ(r.operating_min_score, 0.5f);
  EXPECT_EQ(*r.model.operating_min_score(), 0.5f);
  EXPECT_NE(r.Summary().find("operating point"), std::string::npos);
  // Deterministic.
  EXPECT_EQ(TrainVerifier(model, data.pos, data.neg, o).model, r.model);
}

TEST(VerifierTrainerTest, WithoutAHeldOutShareTheModelHasNoOperatingPoint) {
  const Data data;
  VerifierTrainOptions o;
  o.weak = 2;
  o.max_negatives = 50;
  o.operating_every = 0;
  const auto r = TrainVerifier(cascade::testing::AcceptAll().WithOperatingMinScore(1.f), data.pos, data.neg, o);
  EXPECT_EQ(r.mining_images, 4);
  EXPECT_EQ(r.negatives_used, 50);
  EXPECT_FALSE(r.has_operating_point);
  EXPECT_FALSE(r.model.operating_min_score().has_value());
}

TEST(VerifierTrainerTest, RefusesBadOptionsAndInputsNamingThem) {
  const Data data;
  const cascade::WeightedCascade model = cascade::testing::AcceptAll();
  auto message = [&](VerifierTrainOptions o) {
    try {
      TrainVerifier(model, data.pos, data.neg, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  VerifierTrainOptions o;
  o.weak = 0;
  EXPECT_NE(message(o).find("weak"), std::string::npos);
  o = {};
  o.tree_depth = 3;
  EXPECT_NE(message(o).find("tree_depth"), std::string::npos);
  o = {};
  o.operating_every = 1;
  EXPECT_NE(message(o).find("operating_every"), std::string::npos);
  o = {};
  o.scale_step = 1.0;
  EXPECT_NE(message(o).find("scale_step"), std::string::npos);
  EXPECT_THROW(TrainVerifier(model, {}, data.neg, {}), std::invalid_argument);
  EXPECT_THROW(TrainVerifier(model, data.pos, {data.neg[0]}, {}), std::invalid_argument);
  EXPECT_THROW(TrainVerifier(model.WithVerifier(cascade::testing::RedVerifier()), data.pos, data.neg, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::train
