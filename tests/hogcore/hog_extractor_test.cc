#include "hogcore/hog_extractor.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <fstream>
#include <random>

#include "hogcore/hog_reference.h"
#include "tests/hogcore/random_image.h"
#include "tests/test_support.h"

namespace lookout::hog {
namespace {

using test_images::RandomImage;

float MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

std::vector<std::string> FirstCrops(size_t n) {
  std::vector<std::string> out;
  std::ifstream in(testing::DataRoot() / "inria-person" / "pos_val.lst");
  std::string line;
  while (out.size() < n && std::getline(in, line))
    if (!line.empty()) out.push_back((testing::DataRoot() / "inria-person" / line).string());
  return out;
}

struct Mode {
  bool spatial, gauss;
};

class FastMatchesReference : public ::testing::TestWithParam<Mode> {};

TEST_P(FastMatchesReference, OnRandomImages) {
  HogOptions o;
  o.spatial_interpolation = GetParam().spatial;
  o.gaussian_block_weight = GetParam().gauss;
  const HogExtractor hog(o);
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (uint32_t seed = 1; seed <= 3; ++seed) {
      const cv::Mat img = RandomImage(90 + int(seed) * 7, 150 + int(seed) * 3, type, seed);
      for (cv::Point tl : {cv::Point(0, 0), cv::Point(5, 3), cv::Point(16, 16),
                           cv::Point(img.cols - 64, img.rows - 128)}) {
        const auto ref = ReferenceWindowDescriptor(img, tl, o);
        const auto fast = hog.ComputeWindow(img, tl);
        ASSERT_EQ(fast.size(), 3780u);
        EXPECT_LT(MaxAbsDiff(ref, fast), 1e-5f) << "type " << type << " seed " << seed
                                                << " at " << tl;
      }
    }
  }
}

TEST_P(FastMatchesReference, OnRealCrops) {
  LOOKOUT_REQUIRE_DATA("inria-person/pos_val.lst");
  HogOptions o;
  o.spatial_interpolation = GetParam().spatial;
  o.gaussian_block_weight = GetParam().gauss;
  const HogExtractor hog(o);
  for (const auto& path : FirstCrops(6)) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << path;
    const auto ref = ReferenceWindowDescriptor(img, {16, 16}, o);
    EXPECT_LT(MaxAbsDiff(ref, hog.ComputeWindow(img, {16, 16})), 1e-5f) << path;
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, FastMatchesReference,
                         ::testing::Values(Mode{false, false}, Mode{true, false},
                                           Mode{false, true}, Mode{true, true}));

std::vector<float> OpenCvDescriptor(const cv::Mat& img, cv::Point tl) {
  // The default constructor: 64x128, 16x16 blocks, 8x8 stride and cells, 9 bins, gamma
  // correction on (the constructor with explicit sizes turns gamma off).
  cv::HOGDescriptor cvhog;
  std::vector<float> d;
  cvhog.compute(img, d, {8, 8}, {0, 0}, {tl});
  return d;
}

TEST(HogExtractorTest, OpenCvCompatibleModeMatchesOpenCvOnRealCrops) {
  LOOKOUT_REQUIRE_DATA("inria-person/pos_val.lst");
  const HogExtractor hog(HogOptions::OpenCvCompatible());
  const auto paths = FirstCrops(10);
  ASSERT_EQ(paths.size(), 10u);
  for (const auto& path : paths) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty()) << path;
    EXPECT_LT(MaxAbsDiff(OpenCvDescriptor(img, {16, 16}), hog.ComputeWindow(img, {16, 16})),
              1e-3f);
  }
}

TEST(HogExtractorTest, OpenCvCompatibleModeMatchesOpenCvOnRandomImages) {
  const HogExtractor hog(HogOptions::OpenCvCompatible());
  for (uint32_t s = 1; s <= 4; ++s) {
    const cv::Mat img = RandomImage(96, 160, CV_8UC3, s);
    EXPECT_LT(MaxAbsDiff(OpenCvDescriptor(img, {16, 16}), hog.ComputeWindow(img, {16, 16})), 1e-3f)
        << "seed " << s;
  }
}

TEST(HogExtractorTest, GridWindowsEqualSingleWindowComputation) {
  const HogExtractor hog;
  const cv::Mat img = RandomImage(160, 200, CV_8UC3, 7);
  const HogGrid grid = hog.Compute(img);
  ASSERT_EQ(grid.windows_x(), (160 - 64) / 8 + 1);
  ASSERT_EQ(grid.windows_y(), (200 - 128) / 8 + 1);
  for (int cy = 0; cy < grid.windows_y(); cy += 3)
    for (int cx = 0; cx < grid.windows_x(); cx += 4) {
      const auto from_grid = grid.WindowDescriptor(cx, cy);
      const auto alone = hog.ComputeWindow(img, {cx * 8, cy * 8});
      // Interior windows see the same pixels either way; only border pixels differ.
      if (cx > 0 && cy > 0 && cx + 1 < grid.windows_x() && cy + 1 < grid.windows_y()) {
        EXPECT_LT(MaxAbsDiff(from_grid, alone), 1e-6f);
      }
    }
}

TEST(HogExtractorTest, FeatureOffsetsAddressTheWindowDescriptor) {
  const HogExtractor hog;
  const HogGrid grid = hog.Compute(RandomImage(130, 170, CV_8UC1, 3));
  const auto offsets = grid.FeatureOffsets();
  ASSERT_EQ(offsets.size(), 3780u);
  const auto d = grid.WindowDescriptor(2, 1);
  const float* base = grid.data() + grid.WindowBase(2, 1);
  for (size_t f = 0; f < d.size(); ++f) ASSERT_EQ(base[offsets[f]], d[f]) << f;
}

TEST(HogExtractorTest, RejectsImagesItCannotUse) {
  const HogExtractor hog;
  EXPECT_THROW(hog.Compute(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(hog.Compute(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(hog.Compute(cv::Mat(64, 64, CV_32F, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(hog.ComputeWindow(cv::Mat(100, 60, CV_8UC1, cv::Scalar(0)), {0, 0}),
               std::invalid_argument);
}

TEST(HogExtractorTest, DescriptorIsNormalisedAndClipped) {
  const HogExtractor hog;
  const auto d = hog.ComputeWindow(RandomImage(64, 128, CV_8UC1, 11), {0, 0});
  for (size_t b = 0; b < d.size(); b += 36) {
    double sum = 0;
    for (size_t k = b; k < b + 36; ++k) {
      sum += double(d[k]) * d[k];
      ASSERT_GE(d[k], 0.f);
    }
    EXPECT_NEAR(std::sqrt(sum), 1.0, 1e-2);
  }
}

}  // namespace
}  // namespace lookout::hog

namespace lookout::hog {
namespace {

// The fused pyramid path: the HOG of a level computed from the frame's planes equals the
// HOG of cv::resize's level, value for value, in colour and grey, with an origin.
TEST(HogExtractorTest, ComputeResizedEqualsComputeOnTheResizedImage) {
  const HogExtractor hog;
  for (int type : {CV_8UC3, CV_8UC1}) {
    const cv::Mat frame = RandomImage(300, 230, type, 11);
    const PlanarImage planar(frame);
    for (cv::Size size : {cv::Size(286, 219), cv::Size(150, 115), cv::Size(97, 140),
                          cv::Size(300, 230), cv::Size(420, 300)}) {
      for (cv::Point origin : {cv::Point(0, 0), cv::Point(3, 5)}) {
        cv::Mat level;
        cv::resize(frame, level, size, 0, 0, cv::INTER_LINEAR);
        const HogGrid expected = hog.Compute(level, origin);
        HogGrid got;
        hog.ComputeResized(planar, size, &got, origin);
        ASSERT_EQ(got.blocks_x(), expected.blocks_x());
        ASSERT_EQ(got.blocks_y(), expected.blocks_y());
        const size_t n = size_t(got.blocks_x()) * got.blocks_y() * 36;
        for (size_t i = 0; i < n; ++i)
          ASSERT_EQ(got.data()[i], expected.data()[i]) << size << " value " << i;
      }
    }
    // 150x115 is an exact halving, which OpenCV filters by area: ComputeResized takes
    // cv::resize's pixels there, and the loop above holds it to the same equality.
    EXPECT_FALSE(LinearResize::SameAsCvResize(frame.size(), {150, 115}));
  }
  HogGrid g;
  EXPECT_THROW(hog.ComputeResized(PlanarImage(RandomImage(100, 100, CV_8UC3, 1)), {10, 10}, &g),
               std::invalid_argument);
}

TEST(HogExtractorTest, GridFromCellsOfComputeCellsEqualsCompute) {
  const HogExtractor hog;
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat img = RandomImage(133, 171, type, 5);
    CellHistogramMap cells;
    hog.ComputeCells(img, &cells);
    EXPECT_EQ(cells.cells_x, 133 / 8);
    EXPECT_EQ(cells.cells_y, 171 / 8);
    EXPECT_EQ(cells.bins, 9);
    HogGrid from_cells;
    hog.GridFromCells(cells, &from_cells);
    const HogGrid direct = hog.Compute(img);
    ASSERT_EQ(from_cells.blocks_x(), direct.blocks_x());
    ASSERT_EQ(from_cells.blocks_y(), direct.blocks_y());
    const size_t n = size_t(direct.blocks_x()) * direct.blocks_y() * hog.options().BlockHistogramSize();
    EXPECT_EQ(std::vector<float>(from_cells.data(), from_cells.data() + n),
              std::vector<float>(direct.data(), direct.data() + n));
    // The raw cells are CellHistograms' (the picture's) values, to rounding.
    const cv::Mat pic = hog.CellHistograms(img);
    float worst = 0;
    for (int cy = 0; cy < cells.cells_y; ++cy)
      for (int k = 0; k < cells.cells_x * 9; ++k)
        worst = std::max(worst, std::abs(pic.at<float>(cy, k) - cells.cell(0, cy)[k]) /
                                    std::max(1.f, std::abs(pic.at<float>(cy, k))));
    EXPECT_LT(worst, 1e-5f);
  }
  HogOptions compat;
  compat.spatial_interpolation = true;
  CellHistogramMap cells;
  EXPECT_THROW(HogExtractor(compat).ComputeCells(RandomImage(64, 128, CV_8UC1, 1), &cells),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
