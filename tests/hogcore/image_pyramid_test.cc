#include "hogcore/image_pyramid.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>
#include <stdexcept>

namespace lookout::hog {
namespace {

cv::Mat Noise(int w, int h, int type, int seed) {
  cv::Mat m(h, w, type);
  cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

bool SameGrid(const HogGrid& a, const HogGrid& b) {
  if (a.windows_x() != b.windows_x() || a.windows_y() != b.windows_y()) return false;
  const int n = a.options().DescriptorSize();
  std::vector<float> da(n), db(n);
  for (int cy = 0; cy < a.windows_y(); ++cy)
    for (int cx = 0; cx < a.windows_x(); ++cx) {
      a.WindowDescriptor(cx, cy, da.data());
      b.WindowDescriptor(cx, cy, db.data());
      if (std::memcmp(da.data(), db.data(), n * sizeof(float)) != 0) return false;
    }
  return true;
}

TEST(ImagePyramidTest, ScalesFallByTheStepFromTheFirstWhileTheWindowFits) {
  const HogOptions hog;
  PyramidOptions o;
  o.scale_step = 1.3;
  o.first_scale = 1.8;
  const auto scales = PyramidScales({200, 170}, hog, o);
  ASSERT_GE(scales.size(), 3u);
  EXPECT_EQ(scales[0], 1.8);
  for (size_t i = 1; i < scales.size(); ++i) EXPECT_EQ(scales[i], scales[i - 1] / 1.3);
  // The last level still holds a 64 x 128 window, the next would not.
  EXPECT_GE(PyramidLevelSize({200, 170}, scales.back()).height, 128);
  EXPECT_LT(PyramidLevelSize({200, 170}, scales.back() / 1.3).height, 128);
  EXPECT_TRUE(PyramidScales({60, 100}, hog, PyramidOptions{}).empty());
  o.max_levels = 2;
  EXPECT_EQ(PyramidScales({200, 170}, hog, o).size(), 2u);
}

TEST(ImagePyramidTest, MaxObjectHeightDropsTheLevelsOfLargerObjects) {
  const HogOptions hog;
  PyramidOptions o;
  o.scale_step = 1.25;
  o.max_object_height = 200;  // levels of factor >= 128 / 200 = 0.64
  const auto scales = PyramidScales({640, 480}, hog, o);
  ASSERT_FALSE(scales.empty());
  for (const double s : scales) EXPECT_LE(128 / s, 200 * 1.000001);
  EXPECT_GT(128 / (scales.back() / 1.25), 200.0);
  EXPECT_LT(scales.size(), PyramidScales({640, 480}, hog, PyramidOptions{1.25}).size());
}

TEST(ImagePyramidTest, CountMatchesTheGridsVisited) {
  const HogExtractor ex;
  PyramidOptions o;
  o.scale_step = 1.3;
  o.first_scale = 1.8;
  const cv::Mat img = Noise(200, 170, CV_8UC1, 4);
  int64_t seen = 0;
  std::vector<double> scales;
  ForEachPyramidLevel(img, ex, o, [&](double s, const HogGrid& g) {
    scales.push_back(s);
    seen += int64_t(g.windows_x()) * g.windows_y();
  });
  EXPECT_EQ(seen, CountPyramidWindows(img.size(), ex.options(), o));
  EXPECT_EQ(scales, PyramidScales(img.size(), ex.options(), o));
}

// Each interpolation gives the HOG of the level cv::resize makes, bit for bit; a level of
// the image's own size is the image.
TEST(ImagePyramidTest, LevelsAreTheHogOfTheResizedImage) {
  const HogExtractor ex;
  const cv::Mat img = Noise(181, 203, CV_8UC3, 7);
  for (const auto interp : {PyramidInterpolation::kLinear, PyramidInterpolation::kAreaWhenShrinking}) {
    PyramidOptions o;
    o.scale_step = 1.1;
    o.first_scale = 1.21;
    o.interpolation = interp;
    const ImagePyramid pyramid(img, ex, o);
    ASSERT_GE(pyramid.levels(), 4);
    HogGrid grid;
    cv::Mat scratch;
    for (int i = 0; i < pyramid.levels(); ++i) {
      pyramid.ComputeLevel(i, &grid, &scratch);
      const double s = pyramid.scale(i);
      cv::Mat level;
      if (pyramid.level_size(i) == img.size())
        level = img;
      else
        cv::resize(img, level, pyramid.level_size(i), 0, 0,
                   interp == PyramidInterpolation::kAreaWhenShrinking && s < 1 ? cv::INTER_AREA
                                                                               : cv::INTER_LINEAR);
      EXPECT_TRUE(SameGrid(grid, ex.Compute(level))) << "level " << i << " scale " << s;
    }
  }
}

TEST(ImagePyramidTest, AnEmptyImageHasNoLevelAndBadOptionsNameTheirField) {
  const HogExtractor ex;
  EXPECT_EQ(ImagePyramid(cv::Mat(), ex, {}).levels(), 0);
  for (auto [field, o] : {std::pair{"scale_step", PyramidOptions{1.0}},
                          std::pair{"first_scale", PyramidOptions{1.2, 0.01}},
                          std::pair{"max_levels", PyramidOptions{1.2, 1.0, 0}},
                          std::pair{"max_object_height", PyramidOptions{1.2, 1.0, 64, -1}},
                          std::pair{"approximate_levels",
                                    PyramidOptions{1.2, 1.0, 64, 0, PyramidInterpolation::kLinear, 17}}}) {
    try {
      o.Validate();
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

// A smooth scene with structure at several sizes (an approximated level resamples the
// cells of a larger level: pure noise has no structure that survives the change of scale).
cv::Mat Scene(int w, int h) {
  cv::Mat img = Noise(w, h, CV_8UC3, 11);
  cv::GaussianBlur(img, img, {0, 0}, 2.5);
  cv::RNG rng(12);
  for (int i = 0; i < 25; ++i)
    cv::rectangle(img, cv::Rect(rng.uniform(0, w - 40), rng.uniform(0, h - 120), rng.uniform(8, 40),
                                rng.uniform(30, 120)),
                  cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)),
                  cv::FILLED);
  return img;
}

double MeanAbsDiff(const HogGrid& a, const HogGrid& b) {
  EXPECT_EQ(a.blocks_x(), b.blocks_x());
  EXPECT_EQ(a.blocks_y(), b.blocks_y());
  const size_t n = size_t(a.blocks_x()) * a.blocks_y() * a.options().BlockHistogramSize();
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += std::abs(a.data()[i] - b.data()[i]);
  return sum / double(n);
}

TEST(ImagePyramidTest, ApproximatedPyramidKeepsExactLevelsAndResamplesTheOthers) {
  const HogExtractor ex;
  const cv::Mat img = Scene(300, 260);
  for (const auto interp : {PyramidInterpolation::kLinear, PyramidInterpolation::kAreaWhenShrinking}) {
    PyramidOptions exact;
    exact.scale_step = 1.05;
    exact.interpolation = interp;
    PyramidOptions approx = exact;
    approx.approximate_levels = 3;
    const ImagePyramid pe(img, ex, exact), pa(img, ex, approx);
    ASSERT_EQ(pe.scales(), pa.scales());
    ASSERT_GE(pa.levels(), 12);
    HogGrid ge, ga, fresh;
    PyramidScratch se, sa;
    cv::Mat own;
    for (int i = 0; i < pa.levels(); ++i) {
      pe.ComputeLevel(i, &ge, &se);
      pa.ComputeLevel(i, &ga, &sa);
      EXPECT_EQ(pa.exact(i), i % 4 == 0);
      // Without the scratch's cached exact cells, the same values.
      pa.ComputeLevel(i, &fresh, &own);
      EXPECT_TRUE(SameGrid(ga, fresh)) << "level " << i;
      if (pa.exact(i)) {
        EXPECT_TRUE(SameGrid(ga, ge)) << "exact level " << i;
      } else {
        // Block values are in [0, 0.2+] (L2-Hys, 36 values of unit norm: mean about 0.15);
        // resampled from the half cells of a level 1.05-1.16x larger they move by
        // 0.022-0.027 on average here (measured; whole cells, resampled bilinearly as
        // before, moved them by up to 0.042): an approximation, not a different picture.
        const double d = MeanAbsDiff(ga, ge);
        EXPECT_GT(d, 0.0) << "level " << i;
        EXPECT_LT(d, 0.032) << "level " << i;
      }
    }
  }
}

TEST(ImagePyramidTest, ApproximationNeedsTheDefaultVoting) {
  HogOptions compat;
  compat.spatial_interpolation = compat.gaussian_block_weight = true;
  const HogExtractor ex(compat);
  PyramidOptions o;
  o.approximate_levels = 2;
  EXPECT_THROW(ImagePyramid(Noise(100, 150, CV_8UC1, 1), ex, o), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
