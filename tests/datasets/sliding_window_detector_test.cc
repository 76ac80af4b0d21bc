#include "datasets/sliding_window_detector.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "cascade/scoring/linear_window_scorer.h"

namespace lookout::datasets {
namespace {

// A template scorer: its weights are the descriptor of one window of the image, so the
// best-scoring window (the dot product of unit-ish blocks) is that window itself.
TEST(SlidingWindowDetectorTest, FindsTheTemplateWindowAndReportsItsPersonBox) {
  cv::Mat img(240, 200, CV_8UC1);
  cv::RNG(4).fill(img, cv::RNG::UNIFORM, 0, 255);
  const hog::HogOptions h;
  const hog::HogExtractor ex(h);
  const auto grid = ex.Compute(img);
  const int cx = 7, cy = 9;  // window at pixel (56, 72)
  std::vector<float> w = grid.WindowDescriptor(cx, cy);
  const scoring::LinearWindowScorer scorer("template", w, 0.f, h);
  DetectorOptions o;
  o.pyramid = {1.2, 1.0, 1};  // one level, scale 1
  const auto found = SlidingWindowDetector(scorer, o).Detect(img);
  ASSERT_FALSE(found.empty());
  const cv::Rect2d b = found[0].box;
  // The box is 0.75 of the window's height (96 px), 0.41 of that wide, centred on it.
  EXPECT_NEAR(b.height, 96, 1e-9);
  EXPECT_NEAR(b.width, 0.41 * 96, 1e-9);
  EXPECT_NEAR(b.x + b.width / 2, 56 + 32, 1e-9);
  EXPECT_NEAR(b.y + b.height / 2, 72 + 64, 1e-9);
  // NMS left no two boxes overlapping by more than the threshold.
  for (size_t i = 0; i < found.size(); ++i)
    for (size_t j = i + 1; j < found.size(); ++j)
      EXPECT_LE(IntersectionOverUnion(found[i].box, found[j].box), o.nms_iou);
  // A score floor above every score leaves nothing.
  o.min_score = found[0].score + 1;
  EXPECT_TRUE(SlidingWindowDetector(scorer, o).Detect(img).empty());
}

}  // namespace
}  // namespace lookout::datasets
