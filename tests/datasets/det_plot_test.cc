#include "datasets/det_plot.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

TEST(DetPlotTest, WritesPngOfRequestedSizeAndCsvOfEveryPoint) {
  const auto dir = testing::ScratchDir("plot");
  const std::vector<DetCurve> curves = {
      {"a (MR 0.1)", {{0, 1}, {1e-5, 0.5}, {1e-3, 0.1}, {1e-2, 0.02}}},
      {"b, \"quoted\"", {{0, 1}, {1e-4, 0.3}, {0.05, 0}}}};
  DetPlotOptions o;
  o.width = 640;
  o.height = 480;
  o.title = "test";
  WriteDetPlot(dir / "det.png", curves, o);
  const cv::Mat img = cv::imread((dir / "det.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), cv::Size(640, 480));
  // Curves draw coloured pixels (the axes and labels are grey or black).
  cv::Mat hsv;
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV);
  std::vector<cv::Mat> ch;
  cv::split(hsv, ch);
  EXPECT_GT(cv::countNonZero(ch[1] > 100), 200);

  WriteDetCsv(dir / "det.csv", curves);
  std::ifstream in(dir / "det.csv");
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 1u + 4 + 3);
  EXPECT_EQ(lines[0], "curve,false_positives,miss_rate");
  EXPECT_EQ(lines[2], "\"a (MR 0.1)\",1e-05,0.5");
  EXPECT_EQ(lines[5], "\"b, 'quoted'\",0,1");
}

TEST(DetPlotTest, RejectsBadAxes) {
  DetPlotOptions o;
  o.x_min = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.y_max = 2;
  EXPECT_THROW(WriteDetPlot("/tmp/never.png", {}, o), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::datasets
