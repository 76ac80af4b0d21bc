#include "datasets/window_sampler.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

cv::Mat Noise(int w, int h, int type, uint32_t seed) {
  cv::Mat m(h, w, type);
  cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

float MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(WindowSamplerTest, CropWindowIsTheH96WindowOfComputeWindow) {
  const hog::HogExtractor ex;
  const cv::Mat h96 = Noise(96, 160, CV_8UC3, 1);
  EXPECT_EQ(CropWindowOffset(h96.size(), ex.options(), {}), cv::Point(16, 16));
  const CropGrid g = ComputeCropGrid(h96, ex, {});
  EXPECT_LT(MaxAbsDiff(g.grid.WindowDescriptor(g.cx, g.cy), ex.ComputeWindow(h96, {16, 16})), 1e-5f);
  const cv::Mat test = Noise(70, 134, CV_8UC1, 2);  // INRIA test crops: window at (3, 3)
  EXPECT_EQ(CropWindowOffset(test.size(), ex.options(), {}), cv::Point(3, 3));
  const CropGrid t = ComputeCropGrid(test, ex, {});
  EXPECT_LT(MaxAbsDiff(t.grid.WindowDescriptor(t.cx, t.cy), ex.ComputeWindow(test, {3, 3})), 1e-5f);
  EXPECT_THROW(ComputeCropGrid(Noise(60, 120, CV_8UC1, 3), ex, {}), std::invalid_argument);
}

TEST(WindowSamplerTest, NegativeSamplingIsSeededAndCountsAvailableWindows) {
  const auto dir = testing::ScratchDir("neg");
  std::ofstream list(dir / "neg.lst");
  for (int i = 0; i < 4; ++i) {
    cv::imwrite((dir / ("n" + std::to_string(i) + ".png")).string(), Noise(120 + 20 * i, 160, CV_8UC1, 10 + i));
    list << "n" << i << ".png\n";
  }
  list << "missing.png\n";
  list.close();
  const auto entries = ReadListFile(dir / "neg.lst", dir);
  const hog::HogExtractor ex;
  NegativeSampleOptions o;
  o.windows_per_image = 5;
  o.pyramid.first_scale = 1.0;
  const auto a = SampleNegativeWindows(entries, ex, o);
  const auto b = SampleNegativeWindows(entries, ex, o);
  o.seed = 2;
  const auto c = SampleNegativeWindows(entries, ex, o);
  EXPECT_EQ(a.images, 4);
  ASSERT_EQ(a.skipped.size(), 1u);
  EXPECT_NE(a.skipped[0].find("missing.png (list line 5)"), std::string::npos);
  int64_t expected_rows = 0, available = 0;
  for (int i = 0; i < 4; ++i) {
    const int64_t n = hog::CountPyramidWindows({120 + 20 * i, 160}, ex.options(), o.pyramid);
    available += n;
    expected_rows += std::min<int64_t>(n, 5);
  }
  EXPECT_EQ(a.available, available);
  EXPECT_EQ(a.rows(), expected_rows);
  EXPECT_EQ(a.data, b.data);  // same seed, same windows
  EXPECT_NE(a.data, c.data);  // another seed, others
  // Positives: one per crop, two with mirrors.
  cv::imwrite((dir / "p.png").string(), Noise(96, 160, CV_8UC3, 20));
  const std::vector<ListEntry> crops = {{dir / "p.png", 1}};
  CropOptions mirror;
  mirror.mirror = true;
  const auto p = SamplePositiveWindows(crops, ex, mirror);
  EXPECT_EQ(p.rows(), 2);
  EXPECT_NE(std::vector<float>(p.row(0), p.row(0) + p.dims), std::vector<float>(p.row(1), p.row(1) + p.dims));
}

}  // namespace
}  // namespace lookout::datasets
