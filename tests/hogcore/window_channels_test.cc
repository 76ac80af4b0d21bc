#include "hogcore/window_channels.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "tests/hogcore/random_image.h"

namespace lookout::hog {
namespace {

// The channel values of cell (cx, cy): L*, u*, v*, gradient magnitude.
const float* CellChannels(const std::vector<float>& d, const HogOptions& h, int cx, int cy) {
  return d.data() + h.DescriptorSize() + kWindowChannels * (cy * (h.window_width / h.cell_size) + cx);
}

TEST(WindowChannelsTest, AUniformColourGivesItsLuvAndNoGradient) {
  const HogExtractor hx;
  const HogOptions& h = hx.options();
  ASSERT_EQ(WindowChannelsDescriptorSize(h), h.DescriptorSize() + 4 * 8 * 16);
  const cv::Scalar bgr(30, 120, 200);
  const cv::Mat img(300, 200, CV_8UC3, bgr);
  std::vector<float> d(size_t(WindowChannelsDescriptorSize(h)));
  DescribeWindowChannels(hx, img, cv::Rect2d(50, 60, 64, 128), d.data());
  cv::Mat px(1, 1, CV_32FC3, cv::Scalar(30 / 255.0, 120 / 255.0, 200 / 255.0)), luv;
  cv::cvtColor(px, luv, cv::COLOR_BGR2Luv);
  const cv::Vec3f want = luv.at<cv::Vec3f>(0, 0);
  ASSERT_GT(std::abs(want[1]), 5.f);  // a colour, not a grey
  for (int cy = 0; cy < 16; ++cy)
    for (int cx = 0; cx < 8; ++cx) {
      const float* c = CellChannels(d, h, cx, cy);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], want[k], 1e-3) << cx << "," << cy << " channel " << k;
      EXPECT_EQ(c[3], 0.f);
    }
  for (int i = 0; i < h.DescriptorSize(); ++i) ASSERT_EQ(d[size_t(i)], 0.f) << i;
}

TEST(WindowChannelsTest, ACropsWindowIsDescribedByItsOwnHogAndItsCellsMeans) {
  const HogExtractor hx;
  const HogOptions& h = hx.options();
  const cv::Mat crop = test_images::RandomImage(96, 160, CV_8UC3, 7);
  std::vector<float> d(size_t(WindowChannelsDescriptorSize(h)));
  DescribeWindowChannels(hx, crop, cv::Rect2d(16, 16, 64, 128), d.data());
  const std::vector<float> hog = hx.ComputeWindow(crop, {16, 16});
  for (size_t i = 0; i < hog.size(); ++i) ASSERT_EQ(d[i], hog[i]) << i;
  // Cell (3, 5)'s mean L* is the mean of its pixels' L*.
  cv::Mat unit, luv;
  crop.convertTo(unit, CV_32FC3, 1.0 / 255);
  cv::cvtColor(unit, luv, cv::COLOR_BGR2Luv);
  const cv::Scalar mean = cv::mean(luv(cv::Rect(16 + 3 * 8, 16 + 5 * 8, 8, 8)));
  EXPECT_NEAR(CellChannels(d, h, 3, 5)[0], mean[0], 1e-3);
  EXPECT_NEAR(CellChannels(d, h, 3, 5)[2], mean[2], 1e-3);
  // The smoothed left half has weaker gradients than the noise on the right.
  EXPECT_LT(CellChannels(d, h, 1, 8)[3], 0.5f * CellChannels(d, h, 6, 8)[3]);
}

TEST(WindowChannelsTest, AWindowOfAnEnlargedImageIsDescribedAsTheOriginal) {
  const HogExtractor hx;
  const HogOptions& h = hx.options();
  cv::Mat crop = test_images::RandomImage(96, 160, CV_8UC3, 11);
  cv::GaussianBlur(crop, crop, {0, 0}, 2);  // smooth enough to survive resampling
  cv::Mat big;
  cv::resize(crop, big, {}, 3, 3, cv::INTER_CUBIC);
  std::vector<float> a(size_t(WindowChannelsDescriptorSize(h))), b(a.size());
  DescribeWindowChannels(hx, crop, cv::Rect2d(16, 16, 64, 128), a.data());
  DescribeWindowChannels(hx, big, cv::Rect2d(48, 48, 192, 384), b.data());
  double l_err = 0, hog_err = 0;
  for (int cy = 0; cy < 16; ++cy)
    for (int cx = 0; cx < 8; ++cx) l_err = std::max(l_err, double(std::abs(CellChannels(a, h, cx, cy)[0] - CellChannels(b, h, cx, cy)[0])));
  for (int i = 0; i < h.DescriptorSize(); ++i) hog_err += std::abs(a[size_t(i)] - b[size_t(i)]);
  EXPECT_LT(l_err, 2.0);                            // L* in [0, 100]
  EXPECT_LT(hog_err / h.DescriptorSize(), 0.02);  // HOG values in [0, 0.2] mostly
}

TEST(WindowChannelsTest, AWindowCrossingTheBorderSeesTheBorderReplicated) {
  const HogExtractor hx;
  const HogOptions& h = hx.options();
  const cv::Mat img = test_images::RandomImage(120, 180, CV_8UC3, 3);
  cv::Mat padded;
  cv::copyMakeBorder(img, padded, 50, 50, 50, 50, cv::BORDER_REPLICATE);
  std::vector<float> a(size_t(WindowChannelsDescriptorSize(h))), b(a.size()), c(a.size());
  DescribeWindowChannels(hx, img, cv::Rect2d(-20, -10, 64, 128), a.data());
  DescribeWindowChannels(hx, padded, cv::Rect2d(30, 40, 64, 128), b.data());
  EXPECT_EQ(a, b);
  // Wholly outside: every pixel is the nearest corner's.
  DescribeWindowChannels(hx, img, cv::Rect2d(-500, -500, 64, 128), c.data());
  const cv::Vec3b corner = img.at<cv::Vec3b>(0, 0);
  std::vector<float> d(a.size());
  DescribeWindowChannels(hx, cv::Mat(300, 200, CV_8UC3, cv::Scalar(corner[0], corner[1], corner[2])),
                         cv::Rect2d(50, 50, 64, 128), d.data());
  EXPECT_EQ(c, d);
}

TEST(WindowChannelsTest, AGreyImageHasNoChromaAndBadInputIsRefused) {
  const HogExtractor hx;
  const HogOptions& h = hx.options();
  const cv::Mat grey = test_images::RandomImage(100, 200, CV_8UC1, 5);
  std::vector<float> d(size_t(WindowChannelsDescriptorSize(h)));
  DescribeWindowChannels(hx, grey, cv::Rect2d(10, 20, 64, 128), d.data());
  for (int cell = 0; cell < 128; ++cell) {
    const float* c = d.data() + h.DescriptorSize() + 4 * cell;
    EXPECT_NEAR(c[1], 0.f, 0.05f);
    EXPECT_NEAR(c[2], 0.f, 0.05f);
  }
  EXPECT_THROW(DescribeWindowChannels(hx, cv::Mat(), cv::Rect2d(0, 0, 64, 128), d.data()), std::invalid_argument);
  EXPECT_THROW(DescribeWindowChannels(hx, cv::Mat(10, 10, CV_32FC1), cv::Rect2d(0, 0, 64, 128), d.data()),
               std::invalid_argument);
  EXPECT_THROW(DescribeWindowChannels(hx, grey, cv::Rect2d(0, 0, 0, 128), d.data()), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
