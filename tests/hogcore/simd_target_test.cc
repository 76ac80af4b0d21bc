#include "hogcore/simd_target.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

#include "hogcore/hog_extractor.h"
#include "hogcore/hog_reference.h"
#include "hogcore/linear_resize.h"
#include "tests/hogcore/random_image.h"
#include "tests/test_support.h"

namespace lookout::hog {
namespace {

cv::Mat RandomImage(int w, int h, int type, uint32_t seed) {
  return test_images::RandomImage(w, h, type, seed, /*flat_patches=*/true);
}

std::vector<float> GridValues(const HogGrid& g) {
  return std::vector<float>(g.data(), g.data() + size_t(g.blocks_x()) * g.blocks_y() *
                                                      g.options().BlockHistogramSize());
}

float MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// Widths that exercise every vector step and tail (16-pixel groups, 8-pixel cells, odd).
const int kWidths[] = {64, 72, 97, 130, 203};

TEST(SimdTargetTest, NamesParseBackAndTheBaselineIsAlwaysSupported) {
  for (SimdTarget t : {SimdTarget::kBaseline, SimdTarget::kAvx2, SimdTarget::kAvx512})
    EXPECT_EQ(ParseSimdTarget(SimdTargetName(t)), t);
  EXPECT_EQ(ParseSimdTarget("scalar"), SimdTarget::kBaseline);
  EXPECT_FALSE(ParseSimdTarget("sse9").has_value());
  EXPECT_TRUE(SimdTargetSupported(SimdTarget::kBaseline));
  const std::vector<SimdTarget> all = SupportedSimdTargets();
  ASSERT_FALSE(all.empty());
  EXPECT_EQ(all.front(), SimdTarget::kBaseline);
  EXPECT_EQ(BestSimdTarget(), all.back());
  EXPECT_NE(CpuModelName(), "");
}

TEST(SimdTargetTest, SetRefusesAnUnsupportedTargetAndScopesRestore) {
  const SimdTarget before = ActiveSimdTarget();
  {
    const ScopedSimdTarget scoped(SimdTarget::kBaseline);
    EXPECT_EQ(ActiveSimdTarget(), SimdTarget::kBaseline);
  }
  EXPECT_EQ(ActiveSimdTarget(), before);
  for (SimdTarget t : {SimdTarget::kAvx2, SimdTarget::kAvx512})
    if (!SimdTargetSupported(t)) {
      EXPECT_THROW(SetSimdTarget(t), std::invalid_argument);
    }
  EXPECT_EQ(ActiveSimdTarget(), before);
}

TEST(SimdTargetTest, TheEnvironmentVariableForcesTheProgramsTarget) {
  const auto r = testing::RunLookout("version", "LOOKOUT_SIMD=");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(std::string("SIMD target ") + SimdTargetName(BestSimdTarget())),
            std::string::npos)
      << r.output;
  const auto forced = testing::RunLookout("version", "LOOKOUT_SIMD=scalar");
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(forced.output.find("SIMD target baseline"), std::string::npos) << forced.output;
  const auto bad = testing::RunLookout("version", "LOOKOUT_SIMD=sse9");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("LOOKOUT_SIMD=sse9"), std::string::npos) << bad.output;
}

class SimdTargetEachTest : public ::testing::TestWithParam<SimdTarget> {};

// Every target's dense grid against the scalar reference (ReferenceWindowDescriptor,
// 1e-5, as HogExtractorTest holds the active one) and against the baseline target's grid.
TEST_P(SimdTargetEachTest, GridsMatchTheScalarReferenceAndTheBaseline) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  for (const bool compat : {false, true}) {
    HogOptions o;
    o.spatial_interpolation = o.gaussian_block_weight = compat;
    const HogExtractor hog(o);
    for (int type : {CV_8UC1, CV_8UC3})
      for (int w : kWidths) {
        const cv::Mat img = RandomImage(w, 140 + w % 13, type, uint32_t(w + type));
        for (cv::Point origin : {cv::Point(0, 0), cv::Point(3, 5)}) {
          std::vector<float> base;
          {
            const ScopedSimdTarget t(SimdTarget::kBaseline);
            base = GridValues(hog.Compute(img, origin));
          }
          const ScopedSimdTarget t(GetParam());
          const HogGrid g = hog.Compute(img, origin);
          EXPECT_LT(MaxAbsDiff(GridValues(g), base), 1e-5f) << "width " << w << " type " << type;
          const cv::Point tl(origin.x, origin.y);
          if (tl.x + 64 <= img.cols && tl.y + 128 <= img.rows) {
            EXPECT_LT(MaxAbsDiff(hog.ComputeWindow(img, tl), ReferenceWindowDescriptor(img, tl, o)),
                      1e-5f);
          }
        }
      }
  }
}

// The AVX-512 and AVX2 paths claim bit-identical cells (hog_kernels.inc): held where both run.
TEST_P(SimdTargetEachTest, VectorTargetsGiveBitIdenticalGrids) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  if (GetParam() == SimdTarget::kBaseline) GTEST_SKIP() << "baseline: sums in another order";
  const HogExtractor hog;
  for (int type : {CV_8UC1, CV_8UC3})
    for (int w : kWidths) {
      const cv::Mat img = RandomImage(w, 150, type, uint32_t(7 * w + type));
      std::vector<float> avx2;
      {
        const ScopedSimdTarget t(SimdTarget::kAvx2);
        avx2 = GridValues(hog.Compute(img));
      }
      const ScopedSimdTarget t(GetParam());
      EXPECT_EQ(GridValues(hog.Compute(img)), avx2) << "width " << w;
    }
}

// Half cells (the source of approximated pyramid levels), on every target: the cells of a
// 4-pixel-cell extractor on the same pixels (the baseline's plain sums, to rounding), and
// the whole cells the same values, bit for bit, whether the half cells are asked or not.
TEST_P(SimdTargetEachTest, HalfCellsAreTheCellsOfHalfTheSize) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  const HogExtractor hog;
  HogOptions small_opts;
  small_opts.cell_size = 4;
  small_opts.block_stride = 4;
  const HogExtractor small(small_opts);
  for (int type : {CV_8UC1, CV_8UC3})
    for (int w : kWidths) {
      const cv::Mat img = RandomImage(w, 133 + w % 7, type, uint32_t(3 * w + type));
      CellHistogramMap quarter_px;
      {
        const ScopedSimdTarget t(SimdTarget::kBaseline);
        small.ComputeCells(img, &quarter_px);
      }
      const ScopedSimdTarget t(GetParam());
      CellHistogramMap plain, cells, half;
      hog.ComputeCells(img, &plain);
      hog.ComputeCells(img, &cells, &half);
      EXPECT_EQ(cells.values, plain.values) << "width " << w;
      ASSERT_EQ(half.cells_x, 2 * cells.cells_x);
      ASSERT_EQ(half.cells_y, 2 * cells.cells_y);
      ASSERT_EQ(half.bins, 9);
      float worst = 0;
      for (int y = 0; y < half.cells_y; ++y)
        for (int k = 0; k < half.cells_x * 9; ++k) {
          const float want = quarter_px.cell(0, y)[k];
          worst = std::max(worst, std::abs(half.cell(0, y)[k] - want) / std::max(1.f, std::abs(want)));
        }
      EXPECT_LT(worst, 1e-4f) << "width " << w << " type " << type;
      // Resized rows give the same half cells as the resized image.
      const cv::Size size(w * 9 / 10, (133 + w % 7) * 9 / 10);
      cv::Mat level;
      cv::resize(img, level, size, 0, 0, cv::INTER_LINEAR);
      CellHistogramMap rc, rh, lc, lh;
      hog.ComputeCellsResized(PlanarImage(img), size, &rc, &rh);
      hog.ComputeCells(level, &lc, &lh);
      EXPECT_EQ(rh.values, lh.values) << "resized, width " << w;
    }
  HogOptions odd;
  odd.cell_size = 7;
  odd.block_stride = 7;
  CellHistogramMap c, h;
  EXPECT_THROW(HogExtractor(odd).ComputeCells(RandomImage(70, 140, CV_8UC1, 1), &c, &h),
               std::invalid_argument);
}

// The fused resize: cv::resize's values bit for bit on every target, and ComputeResized
// equal to Compute on the resized image.
TEST_P(SimdTargetEachTest, ResizedRowsEqualCvResizeBitForBit) {
  LOOKOUT_REQUIRE_SIMD(GetParam());
  const ScopedSimdTarget t(GetParam());
  const HogExtractor hog;
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat src = RandomImage(211, 167, type, 99);
    const PlanarImage planar(src);
    // Factors 1.05 to 5.3 (the AVX2 shuffle and its gather fallback, the AVX-512 permute
    // and its gather) and an upsampling; the smallest keep one HOG block.
    for (cv::Size size : {cv::Size(200, 160), cv::Size(150, 131), cv::Size(97, 140),
                          cv::Size(330, 250), cv::Size(55, 45), cv::Size(40, 30)}) {
      LinearResize rs;
      rs.Reset(planar, size);
      const int cn = src.channels();
      std::vector<std::vector<int16_t>> rows(cn, std::vector<int16_t>(size.width + 32));
      int16_t* out[3] = {rows[0].data(), cn > 1 ? rows[1].data() : nullptr,
                         cn > 2 ? rows[2].data() : nullptr};
      cv::Mat expected;
      cv::resize(src, expected, size, 0, 0, cv::INTER_LINEAR);
      int wrong = 0;
      for (int y = 0; y < size.height; ++y) {
        rs.Row(y, out);
        for (int x = 0; x < size.width; ++x)
          for (int c = 0; c < cn; ++c) wrong += rows[c][x] != expected.ptr<uint8_t>(y)[x * cn + c];
      }
      EXPECT_EQ(wrong, 0) << size;
      if (size.width < 16 || size.height < 16) continue;  // no HOG block
      HogGrid fused;
      hog.ComputeResized(planar, size, &fused);
      EXPECT_EQ(GridValues(fused), GridValues(hog.Compute(expected))) << size;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, SimdTargetEachTest, LOOKOUT_ALL_SIMD_TARGETS);

}  // namespace
}  // namespace lookout::hog
