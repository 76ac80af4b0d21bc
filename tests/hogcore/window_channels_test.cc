#include "hogcore/window_channels.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "hogcore/hog_extractor.h"
#include "tests/hogcore/random_image.h"

namespace lookout::hog {
namespace {

cv::Vec3f Luv(cv::Scalar bgr) {
  cv::Mat px(1, 1, CV_32FC3, bgr / 255.0), luv;
  cv::cvtColor(px, luv, cv::COLOR_BGR2Luv);
  return luv.at<cv::Vec3f>(0, 0);
}

std::vector<float> Describe(const cv::Mat& img, cv::Rect2d window) {
  const HogOptions h;
  std::vector<float> d(size_t(kColourChannels * 8 * 16));
  WindowColour(img).Describe(h, window, d.data());
  return d;
}

// The verifier's descriptor of a grid's window: the grid's HOG of the window, then the
// colours of its rectangle in the image.
TEST(WindowChannelsTest, DescribeWindowChannelsIsTheGridsHogThenTheColours) {
  const HogOptions h;
  const cv::Mat img = test_images::RandomImage(200, 300, CV_8UC3, 11);
  const HogGrid g = HogExtractor(h).Compute(img);
  const WindowColour colour(img);
  const cv::Point cell(3, 2);
  const cv::Rect2d window = g.WindowInSource(cell, 1.0);
  std::vector<float> d(size_t(WindowChannelsDescriptorSize(h)));
  DescribeWindowChannels(g, cell, colour, window, d.data());
  const std::vector<float> hog = g.WindowDescriptor(cell.x, cell.y);
  std::vector<float> cells(size_t(kColourChannels * 8 * 16));
  colour.Describe(h, window, cells.data());
  ASSERT_EQ(d.size(), hog.size() + cells.size());
  for (size_t i = 0; i < hog.size(); ++i) ASSERT_EQ(d[i], hog[i]) << i;
  for (size_t i = 0; i < cells.size(); ++i) ASSERT_EQ(d[hog.size() + i], cells[i]) << i;
}

TEST(WindowChannelsTest, EachCellIsTheLuvOfItsMeanColour) {
  const HogOptions h;
  ASSERT_EQ(WindowChannelsDescriptorSize(h), h.DescriptorSize() + 3 * 8 * 16);
  const cv::Mat img = test_images::RandomImage(200, 300, CV_8UC3, 7);
  const auto d = Describe(img, cv::Rect2d(50, 60, 64, 128));
  for (int cy : {0, 5, 15})
    for (int cx : {0, 3, 7}) {
      const cv::Vec3f want = Luv(cv::mean(img(cv::Rect(50 + 8 * cx, 60 + 8 * cy, 8, 8))));
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(d[size_t(3 * (8 * cy + cx) + k)], want[k], 1e-3) << cx << "," << cy << " channel " << k;
    }
  // A uniform colour gives its own L*u*v* in every cell.
  const cv::Scalar bgr(30, 120, 200);
  const auto u = Describe(cv::Mat(300, 200, CV_8UC3, bgr), cv::Rect2d(10, 20, 64, 128));
  ASSERT_GT(std::abs(Luv(bgr)[1]), 5.f);  // a colour, not a grey
  for (size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(u[i], Luv(bgr)[i % 3], 1e-3) << i;
}

TEST(WindowChannelsTest, AWindowOfAnEnlargedImageSeesTheSameCells) {
  const cv::Mat img = test_images::RandomImage(96, 160, CV_8UC3, 11);
  cv::Mat big;
  cv::resize(img, big, {}, 3, 3, cv::INTER_NEAREST);  // every pixel a 3x3 block
  const auto a = Describe(img, cv::Rect2d(16, 16, 64, 128));
  const auto b = Describe(big, cv::Rect2d(48, 48, 192, 384));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-3) << i;
  // A fractional window: cells round to whole pixels, still close.
  const auto c = Describe(big, cv::Rect2d(48.4, 47.6, 192.3, 383.8));
  for (size_t i = 0; i < a.size(); i += 3) EXPECT_NEAR(a[i], c[i], 3.0) << i;  // L* in [0, 100]
}

TEST(WindowChannelsTest, CellsOutsideTheImageTakeItsEdge) {
  const cv::Mat img = test_images::RandomImage(120, 180, CV_8UC3, 3);
  // The window's left column of cells lies left of the image: each takes column 0's pixels
  // of its rows.
  const auto d = Describe(img, cv::Rect2d(-8, 0, 64, 128));
  for (int cy = 0; cy < 16; ++cy) {
    const cv::Vec3f want = Luv(cv::mean(img(cv::Rect(0, 8 * cy, 1, 8))));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(d[size_t(3 * (8 * cy) + k)], want[k], 1e-3) << cy;
  }
  // Wholly outside, below and right: every cell is the corner pixel.
  const auto e = Describe(img, cv::Rect2d(500, 500, 64, 128));
  const cv::Vec3b corner = img.at<cv::Vec3b>(179, 119);
  const cv::Vec3f want = Luv(cv::Scalar(corner[0], corner[1], corner[2]));
  for (size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(e[i], want[i % 3], 1e-3) << i;
}

TEST(WindowChannelsTest, AGreyImageHasNoChromaAndBadInputIsRefused) {
  const cv::Mat grey = test_images::RandomImage(100, 200, CV_8UC1, 5);
  const auto d = Describe(grey, cv::Rect2d(10, 20, 64, 128));
  for (size_t i = 0; i < d.size(); i += 3) {
    EXPECT_GT(d[i], 0.f);
    EXPECT_NEAR(d[i + 1], 0.f, 0.05f);
    EXPECT_NEAR(d[i + 2], 0.f, 0.05f);
  }
  EXPECT_THROW(WindowColour{cv::Mat()}, std::invalid_argument);
  EXPECT_THROW(WindowColour(cv::Mat(10, 10, CV_32FC1)), std::invalid_argument);
  std::vector<float> out(384);
  EXPECT_THROW(WindowColour(grey).Describe(HogOptions{}, cv::Rect2d(0, 0, 0, 128), out.data()), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
