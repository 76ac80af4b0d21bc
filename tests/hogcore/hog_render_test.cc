#include "hogcore/hog_render.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "hogcore/hog_extractor.h"

namespace lookout::hog {
namespace {

TEST(HogRenderTest, VerticalEdgeDrawsVerticalStrokesOnlyWhereTheEdgeIs) {
  // Left half dark, right half bright: a vertical edge at x = 32; horizontal gradient.
  cv::Mat img(64, 64, CV_8UC1, cv::Scalar(20));
  img(cv::Rect(32, 0, 32, 64)).setTo(230);
  const HogExtractor hog;
  const cv::Mat cells = hog.CellHistograms(img);
  ASSERT_EQ(cells.rows, 8);
  ASSERT_EQ(cells.cols, 8 * 9);
  const cv::Mat pic = RenderCellHistograms(cells, 9, {16, 1.f});
  ASSERT_EQ(pic.size(), cv::Size(128, 128));
  cv::Mat gray;
  cv::cvtColor(pic, gray, cv::COLOR_BGR2GRAY);
  // Cells 3 and 4 (columns 48..80 of the picture) hold the edge; cell 0 is flat.
  EXPECT_GT(cv::mean(gray(cv::Rect(48, 0, 32, 128)))[0], 5.0);
  EXPECT_EQ(cv::countNonZero(gray(cv::Rect(0, 0, 32, 128))), 0);
  // The strokes are (near) vertical: in cell (3, 2) the centre column carries far more
  // light than the centre row, which crosses them at one point only.
  const cv::Mat c = gray(cv::Rect(48, 32, 16, 16));
  EXPECT_GT(cv::countNonZero(c.col(8)), 10);
  EXPECT_GT(cv::sum(c.col(8))[0], 3 * cv::sum(c.row(8))[0] / 2);
  EXPECT_GT(cv::sum(c.col(8))[0], 3 * cv::sum(c.row(2))[0]);
}

TEST(HogRenderTest, RejectsBadOptions) {
  EXPECT_THROW(RenderCellHistograms(cv::Mat(2, 18, CV_32F), 9, {2, 1.f}), std::invalid_argument);
  EXPECT_THROW(RenderCellHistograms(cv::Mat(2, 17, CV_32F), 9, {}), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
