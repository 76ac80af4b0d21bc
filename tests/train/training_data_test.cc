#include "train/training_data.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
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

// Part negatives (--part-negatives): a 96x160 crop gives two cuts, the rows above 70 % of
// the person (head and torso) and those below 30 % of it (legs), each the crop's own
// pixels. No window the miner scans in them (every cell-aligned position at every scale
// step^j <= 4 that holds a window) has a person box with an IoU of 0.5 or more with the
// person's (Caltech-standardised widths, as the image-level protocol matches), and some
// overlap it well: they are windows on parts of the person, not on the background.
TEST(TrainingDataTest, PartNegativesAreCutsWhoseWindowsNeverHoldThePerson) {
  const hog::HogOptions ho;
  cv::Mat crop(160, 96, CV_8UC3);
  cv::RNG rng(9);
  rng.fill(crop, cv::RNG::UNIFORM, 0, 256);
  const std::vector<cv::Mat> cuts = PartNegativeImages(crop, ho);
  ASSERT_EQ(cuts.size(), 2u);
  // The person: rows 32..128 of the crop (window at (16, 16), its middle 0.75).
  EXPECT_EQ(cuts[0].size(), cv::Size(96, 99));   // rows 0 .. 32 + 0.7 * 96
  EXPECT_EQ(cuts[1].size(), cv::Size(96, 99));   // rows 32 + 0.3 * 96 .. 160
  EXPECT_EQ(cv::norm(cuts[0], crop.rowRange(0, 99), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(cuts[1], crop.rowRange(61, 160), cv::NORM_INF), 0.0);
  auto iou = [](cv::Rect2d a, cv::Rect2d b) { return (a & b).area() / (a | b).area(); };
  auto person_box = [](double x, double y, double w, double h) {  // of a window, standardised
    const double ph = 0.75 * h, pw = 0.41 * ph;
    return cv::Rect2d(x + (w - pw) / 2, y + h / 8, pw, ph);
  };
  const cv::Rect2d person = person_box(16, 16, 64, 128);
  const int offset[2] = {0, 61};
  for (int c = 0; c < 2; ++c) {
    double best = 0;
    int windows = 0;
    for (int j = 0; std::pow(1.1, j) <= 4.0; ++j) {
      const double s = std::pow(1.1, j);
      const int w = int(std::lround(cuts[c].cols * s)), h = int(std::lround(cuts[c].rows * s));
      for (int y = 0; y + 128 <= h; y += 8)
        for (int x = 0; x + 64 <= w; x += 8, ++windows) {
          const double o = iou(person_box(x / s, offset[c] + y / s, 64 / s, 128 / s), person);
          EXPECT_LT(o, 0.5) << "cut " << c << " scale " << s << " at " << x << "," << y;
          best = std::max(best, o);
        }
    }
    EXPECT_GT(windows, 100) << c;
    EXPECT_GT(best, 0.3) << c;
  }
  // Loaded with the positives on request: two cuts per usable file, none otherwise.
  const auto dir = lookout::testing::ScratchDir("parts");
  cv::imwrite((dir / "a.png").string(), crop);
  cv::imwrite((dir / "b.png").string(), crop(cv::Rect(0, 0, 40, 40)));  // too small: skipped
  std::ofstream(dir / "pos.lst") << "a.png\nb.png\n";
  const auto with = LoadPositiveWindows(dir / "pos.lst", dir, ho, false, 0, {}, 0, true);
  EXPECT_EQ(with.part_images.size(), 2u);
  EXPECT_EQ(with.skipped.size(), 1u);
  EXPECT_TRUE(LoadPositiveWindows(dir / "pos.lst", dir, ho, false).part_images.empty());
}

}  // namespace
}  // namespace lookout::train
