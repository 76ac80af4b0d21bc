#include "hogcore/linear_resize.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <string>
#include <vector>

namespace lookout::hog {
namespace {

// Every row of LinearResize, interleaved back into one image.
cv::Mat ResizeByRows(const cv::Mat& src, cv::Size size) {
  const PlanarImage planar(src);
  LinearResize rs;
  rs.Reset(planar, size);
  const int cn = src.channels();
  std::vector<std::vector<int16_t>> rows(cn, std::vector<int16_t>(size.width + 32));
  int16_t* out[3] = {rows[0].data(), cn > 1 ? rows[1].data() : nullptr,
                     cn > 2 ? rows[2].data() : nullptr};
  cv::Mat dst(size, src.type());
  for (int y = 0; y < size.height; ++y) {
    rs.Row(y, out);
    uint8_t* d = dst.ptr<uint8_t>(y);
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < cn; ++c) {
        EXPECT_GE(rows[c][x], 0);
        EXPECT_LE(rows[c][x], 255);
        d[x * cn + c] = uint8_t(rows[c][x]);
      }
  }
  return dst;
}

TEST(LinearResizeTest, EqualsCvResizeBitForBitOnManySizes) {
  cv::RNG rng(7);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int cn = trial % 2 ? 3 : 1;
    const cv::Size src_size(rng.uniform(2, 300), rng.uniform(2, 80));
    // Down and up, including the pyramid's mild factors and the identity.
    cv::Size dst_size(rng.uniform(1, 400), rng.uniform(1, 120));
    if (trial % 5 == 0) dst_size = {int(src_size.width / 1.05), int(src_size.height / 1.05) + 1};
    if (trial % 7 == 0) dst_size = src_size;
    if (!LinearResize::SameAsCvResize(src_size, dst_size)) continue;
    cv::Mat src(src_size, CV_8UC(cn));
    rng.fill(src, cv::RNG::UNIFORM, 0, 256);
    cv::Mat expected;
    cv::resize(src, expected, dst_size, 0, 0, cv::INTER_LINEAR);
    const cv::Mat got = ResizeByRows(src, dst_size);
    ASSERT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0)
        << src_size << " -> " << dst_size << ", " << cn << " channel(s)";
    ++compared;
  }
  EXPECT_GT(compared, 50);
}

TEST(LinearResizeTest, EqualsCvResizeOnThePyramidOfAFrame) {
  cv::Mat frame(434, 572, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(frame, frame, {0, 0}, 2);
  for (double s = 1.0 / 1.05; 434 * s >= 128; s /= 1.05) {
    const cv::Size size(int(std::lround(572 * s)), int(std::lround(434 * s)));
    cv::Mat expected;
    cv::resize(frame, expected, size, 0, 0, cv::INTER_LINEAR);
    EXPECT_EQ(cv::norm(ResizeByRows(frame, size), expected, cv::NORM_INF), 0.0) << size;
  }
}

TEST(LinearResizeTest, SaysWhereOpenCvUsesAnotherFilter) {
  EXPECT_FALSE(LinearResize::SameAsCvResize({200, 100}, {100, 50}));
  EXPECT_TRUE(LinearResize::SameAsCvResize({200, 100}, {100, 51}));
  EXPECT_TRUE(LinearResize::SameAsCvResize({572, 434}, {545, 413}));
}

TEST(LinearResizeTest, RejectsWhatItCannotResize) {
  EXPECT_THROW(PlanarImage{cv::Mat()}, std::invalid_argument);
  EXPECT_THROW(PlanarImage(cv::Mat(10, 10, CV_16UC1)), std::invalid_argument);
  EXPECT_THROW(PlanarImage(cv::Mat(10, 10, CV_8UC4)), std::invalid_argument);
  const PlanarImage p(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)));
  LinearResize rs;
  EXPECT_THROW(rs.Reset(p, {0, 5}), std::invalid_argument);
  EXPECT_THROW(rs.Reset(PlanarImage(), {5, 5}), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::hog
