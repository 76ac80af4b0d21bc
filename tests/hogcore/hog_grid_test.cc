#include "hogcore/hog_grid.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hogcore/hog_extractor.h"

namespace lookout::hog {
namespace {

// A window's rectangle in the source image: a grid of a 200 x 300 level, cell (0, 0) at
// pixel (3, 5), computed on the source resized by 0.5. Window (2, 1) starts at level pixel
// (3 + 16, 5 + 8), i.e. source pixel (38, 26), and spans 128 x 256 source pixels; at scale 1
// it is the level's own rectangle.
TEST(HogGridTest, WindowInSourceUndoesTheLevelScaleAndOrigin) {
  const HogExtractor extractor(HogOptions{});
  const HogGrid g = extractor.Compute(cv::Mat(300, 200, CV_8UC1, cv::Scalar(90)), cv::Point(3, 5));
  ASSERT_EQ(g.origin(), cv::Point(3, 5));
  ASSERT_GE(g.windows_x(), 3);
  const cv::Rect2d r = g.WindowInSource({2, 1}, 0.5);
  EXPECT_DOUBLE_EQ(r.x, 38.0);
  EXPECT_DOUBLE_EQ(r.y, 26.0);
  EXPECT_DOUBLE_EQ(r.width, 128.0);
  EXPECT_DOUBLE_EQ(r.height, 256.0);
  EXPECT_EQ(g.WindowInSource({2, 1}, 1.0), cv::Rect2d(19, 13, 64, 128));
}

}  // namespace
}  // namespace lookout::hog
