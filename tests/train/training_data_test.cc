#include "train/training_data.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>

#include "hogcore/hog_extractor.h"
#include "tests/test_support.h"

namespace lookout::train {
namespace {

// Positive jitter: each 96x160 crop gives its centred window and the four windows shifted
// by the jitter where they fit (16 px around the window), each the crop's own descriptor
// at that corner; a jitter past the margin leaves the centred window alone; no jitter is
// the paper's one window per crop, with the earlier content hash.
TEST(TrainingDataTest, JitteredPositivesAreTheShiftedWindowsThatFit) {
  const auto dir = lookout::testing::ScratchDir("jit");
  cv::Mat crop(160, 96, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(crop, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(crop, crop, {0, 0}, 1.5);
  cv::imwrite((dir / "a.png").string(), crop);
  std::ofstream(dir / "pos.lst") << "a.png\n";
  const hog::HogOptions ho;
  const hog::HogExtractor x(ho);
  const auto plain = LoadPositiveWindows(dir / "pos.lst", dir, ho, false);
  ASSERT_EQ(plain.count, 1);
  const auto j8 = LoadPositiveWindows(dir / "pos.lst", dir, ho, false, 0, {}, 8);
  ASSERT_EQ(j8.count, 5);
  const cv::Mat img = cv::imread((dir / "a.png").string(), cv::IMREAD_ANYCOLOR);
  const cv::Point corners[5] = {{16, 16}, {8, 16}, {24, 16}, {16, 8}, {16, 24}};
  const size_t D = size_t(ho.DescriptorSize());
  for (int i = 0; i < 5; ++i) {
    const std::vector<float> want = x.ComputeWindow(img, corners[i]);
    EXPECT_TRUE(std::equal(want.begin(), want.end(), j8.descriptors.begin() + i * D)) << i;
  }
  EXPECT_TRUE(std::equal(plain.descriptors.begin(), plain.descriptors.end(), j8.descriptors.begin()));
  EXPECT_NE(j8.hash, plain.hash);
  EXPECT_EQ(LoadPositiveWindows(dir / "pos.lst", dir, ho, false, 0, {}, 20).count, 1);
  EXPECT_EQ(LoadPositiveWindows(dir / "pos.lst", dir, ho, true, 0, {}, 8).count, 10);
}

}  // namespace
}  // namespace lookout::train
