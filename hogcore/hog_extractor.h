// HogExtractor: the fast HOG path (SPEC §4), used everywhere outside tests.
// Gamma as the square root of 8-bit intensities (vector sqrt, the same values as a
// table of std::sqrt(float(i))), [-1,0,1] gradients with the image border reflected
// (BORDER_REFLECT_101, as OpenCV), for colour the channel of largest gradient magnitude
// (first of B, G, R on ties), orientation voting into the two nearest of `bins` unsigned
// bins (bin k centred at (k + 0.5) * 180 / bins degrees), cells, blocks, L2-Hys.
// Vectorised with AVX2 (8 lanes) where the build targets it, OpenCV's universal
// intrinsics otherwise; both paths give identical values.
// Equal to ReferenceWindowDescriptor (hog_reference.h) to 1e-5 (tested).
//
// Thread safety: const methods may be called concurrently; each call uses its own
// scratch rows, allocated once per call (never per pixel).
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"

namespace lookout::hog {

class HogExtractor {
 public:
  // Validates `options` (throws std::invalid_argument) and builds the tables.
  explicit HogExtractor(const HogOptions& options = {});

  const HogOptions& options() const { return options_; }

  // Dense HOG of `image` (CV_8UC1, or CV_8UC3 in BGR order), cell (0,0) starting at
  // `origin` (0 <= origin < cell_size). Cells that do not fit wholly are dropped.
  // Requires the image to hold at least one block; throws std::invalid_argument if not.
  HogGrid Compute(const cv::Mat& image, cv::Point origin = {0, 0}) const;
  // Same, reusing `grid`'s storage (no allocation once it is large enough).
  void Compute(const cv::Mat& image, HogGrid* grid, cv::Point origin = {0, 0}) const;

  // The descriptor of the window whose top-left pixel is `top_left` (the window must
  // lie inside the image; gradients use the pixels around it, as OpenCV's do).
  std::vector<float> ComputeWindow(const cv::Mat& image, cv::Point top_left) const;

  // Raw (unnormalised) cell histograms, cells_y x cells_x x bins, for pictures.
  cv::Mat CellHistograms(const cv::Mat& image) const;

 private:
  HogOptions options_;
  std::vector<float> gamma_lut_;          // 256 entries
  std::vector<float> block_pixel_weight_;  // per pixel of a block: Gaussian weight
  struct PixelVote {
    int cell[4];
    float weight[4];
  };
  std::vector<PixelVote> block_votes_;  // per pixel of a block, trilinear mode
};

}  // namespace lookout::hog
