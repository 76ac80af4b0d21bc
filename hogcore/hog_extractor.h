// HogExtractor: the fast HOG path (SPEC §4), used everywhere outside tests.
// Gamma as the square root of 8-bit intensities (vector sqrt, the same values as a
// table of std::sqrt(float(i))), [-1,0,1] gradients with the image border reflected
// (BORDER_REFLECT_101, as OpenCV), for colour the channel of largest gradient magnitude
// (first of B, G, R on ties), orientation voting into the two nearest of `bins` unsigned
// bins (bin k centred at (k + 0.5) * 180 / bins degrees), cells, blocks, L2-Hys.
// Equal to ReferenceWindowDescriptor (hog_reference.h) to 1e-5 (tested).
//
// Vectorised with AVX-512 (16 lanes; cell histograms accumulated in registers down each
// cell band), AVX2, or OpenCV's 128-bit universal intrinsics (the baseline), whichever
// ActiveSimdTarget() names (run-time dispatch, simd_target.h); the vector paths give
// identical cell histograms, the baseline the same up to the order of a cell's sums.
//
// Thread safety: const methods may be called concurrently; each thread keeps its own
// scratch buffers (thread-local, reused from call to call; never allocated per pixel).
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"
#include "hogcore/linear_resize.h"

namespace lookout::hog {

namespace detail {
// Per pixel of a block (trilinear / Gaussian modes): the cells it votes into, the weights.
struct BlockPixelVote {
  int cell[4];
  float weight[4];
};
}  // namespace detail

// Raw (unnormalised) cell histograms: cells_y x cells_x cells of `bins` floats, row-major.
struct CellHistogramMap {
  int cells_x = 0, cells_y = 0, bins = 0;
  std::vector<float> values;
  float* cell(int cx, int cy) { return values.data() + (size_t(cy) * cells_x + cx) * bins; }
  const float* cell(int cx, int cy) const {
    return values.data() + (size_t(cy) * cells_x + cx) * bins;
  }
};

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

  // The HOG of cv::resize(image.image(), level, size, 0, 0, cv::INTER_LINEAR), computed
  // row by row from the planar source (LinearResize) without forming the resized image:
  // bit-identical to Compute on that image, about half the memory traffic. Requires
  // `size` to hold one block (throws std::invalid_argument as Compute does).
  void ComputeResized(const PlanarImage& image, cv::Size size, HogGrid* grid,
                      cv::Point origin = {0, 0}) const;

  // The two halves of Compute / ComputeResized for the default voting (no
  // spatial_interpolation, no gaussian_block_weight; throws std::invalid_argument
  // otherwise), cell (0,0) at pixel (0,0): the raw cell histograms, and the grid of blocks
  // normalised from them. GridFromCells(ComputeCells(x)) is bit-identical to Compute(x); in
  // between, an approximated pyramid level resamples another level's cells
  // (image_pyramid.h). Sizes must hold one block (throws std::invalid_argument).
  // `half`, when given, also gets the half cells: (cell_size / 2)^2 pixels each, 2 cells_y x
  // 2 cells_x of them over the same pixels (an even cell_size, else std::invalid_argument),
  // the source of approximated levels; `cells` are the same values with or without it.
  void ComputeCells(const cv::Mat& image, CellHistogramMap* cells,
                    CellHistogramMap* half = nullptr) const;
  void ComputeCellsResized(const PlanarImage& image, cv::Size size, CellHistogramMap* cells,
                           CellHistogramMap* half = nullptr) const;
  void GridFromCells(const CellHistogramMap& cells, HogGrid* grid) const;

  // The descriptor of the window whose top-left pixel is `top_left` (the window must
  // lie inside the image; gradients use the pixels around it, as OpenCV's do).
  std::vector<float> ComputeWindow(const cv::Mat& image, cv::Point top_left) const;

  // Raw (unnormalised) cell histograms, cells_y x cells_x x bins, for pictures.
  cv::Mat CellHistograms(const cv::Mat& image) const;

 private:
  // Sizes `grid` (validating origin and size) and runs the active target's kernel on
  // `image` or on `resize`'s rows.
  void RunKernel(const cv::Mat* image, LinearResize* resize, int channels, cv::Size image_size,
                 HogGrid* grid, cv::Point origin, const char* where) const;
  // Sizes `grid` for cells_x x cells_y cells (validating origin and size).
  void SizeGrid(cv::Size image_size, cv::Point origin, HogGrid* grid, const char* where) const;
  // Raw cells of `image` or of `resize`'s rows, cell (0,0) at pixel (0,0).
  void RunCellKernel(const cv::Mat* image, LinearResize* resize, int channels, cv::Size size,
                     CellHistogramMap* cells, CellHistogramMap* half, const char* where) const;

  HogOptions options_;
  std::vector<float> gamma_lut_;          // 256 entries
  std::vector<float> block_pixel_weight_;  // per pixel of a block: Gaussian weight
  std::vector<detail::BlockPixelVote> block_votes_;  // per pixel of a block, trilinear mode
};

}  // namespace lookout::hog
