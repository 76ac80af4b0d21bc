#include "hogcore/hog_extractor.h"

#include "hogcore/linear_resize.h"
#include "hogcore/simd_target.h"

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

// Last: it opens the target regions (and brings <immintrin.h> on x86).
#include "hogcore/simd_pragmas.h"

namespace lookout::hog::detail {

// One grid computation, prepared (validated, sized) by HogExtractor for a target's kernels.
struct GridJob {
  const cv::Mat* image = nullptr;   // the image, or
  LinearResize* resize = nullptr;   // its resized rows (reset to the level)
  const float* lut = nullptr;       // gamma table
  bool gamma = false;
  int channels = 1;
  const HogOptions* options = nullptr;
  cv::Point origin;
  int cells_x = 0, cells_y = 0;
  const BlockPixelVote* block_votes = nullptr;  // trilinear / Gaussian modes
  float* out = nullptr;                         // the grid's blocks
  std::vector<float>* gamma_rows = nullptr;     // scratch
  std::vector<int16_t>* resized_row = nullptr;
  std::vector<float>* cells = nullptr;
};

// One target's entry points.
struct HogKernels {
  void (*compute_grid)(const GridJob& job);
  void (*compute_cells)(const GridJob& job, float* cells, float* half);
  void (*normalize_blocks)(const float* cells, int cells_x, int cells_y, int block_cells, int bins,
                           float clip, float* out);
  void (*cell_histograms)(const cv::Mat& image, const float* lut, bool gamma, int cell_size,
                          int bins, cv::Mat* cells);
};

}  // namespace lookout::hog::detail

// The kernels, once per target (hog_kernels.inc; the design is in simd_target.h).
// On arm64 the baseline copy is the dispatch's NEON path: its per-pixel votes (the hot
// loop) use OpenCV's universal intrinsics, NEON there. Refuse a build that would quietly
// lose them (an OpenCV configured without NEON).
#if defined(__aarch64__) && !CV_SIMD128
#error "arm64 build without OpenCV's NEON universal intrinsics (CV_SIMD128): the neon target would be scalar"
#endif
#define LOOKOUT_SIMD_KERNELS "hogcore/hog_kernels.inc"
#define LOOKOUT_SIMD_NAMESPACE lookout::hog
#include "hogcore/simd_copies.inc"

namespace lookout::hog {
namespace {

const detail::HogKernels& Kernels() {
  return LOOKOUT_PICK_FOR_ACTIVE_TARGET(kKernels);
}

void CheckImage(const cv::Mat& image, const char* where) {
  if (image.empty()) throw std::invalid_argument(std::string(where) + ": empty image");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument(std::string(where) +
                                ": image must be 8-bit with 1 or 3 channels (BGR)");
}

}  // namespace

HogExtractor::HogExtractor(const HogOptions& options) : options_(options) {
  options_.Validate();
  gamma_lut_.resize(256);
  for (int i = 0; i < 256; ++i)
    gamma_lut_[i] = options_.gamma_correction ? std::sqrt(float(i)) : float(i);
  const int block = options_.BlockSide(), nc = options_.block_cells, cs = options_.cell_size;
  const float sigma = block / 4.f;
  block_votes_.resize(size_t(block) * block);
  for (int i = 0; i < block; ++i)
    for (int j = 0; j < block; ++j) {
      detail::BlockPixelVote& pv = block_votes_[size_t(i) * block + j];
      float gw = 1.f;
      if (options_.gaussian_block_weight) {
        const float di = i - block * 0.5f, dj = j - block * 0.5f;
        gw = std::exp(-(di * di + dj * dj) / (2 * sigma * sigma));
      }
      for (int k = 0; k < 4; ++k) pv.cell[k] = 0, pv.weight[k] = 0.f;
      if (!options_.spatial_interpolation) {
        pv.cell[0] = (j / cs) * nc + i / cs;
        pv.weight[0] = gw;
        continue;
      }
      const float fx = (j + 0.5f) / cs - 0.5f, fy = (i + 0.5f) / cs - 0.5f;
      const int cx = int(std::floor(fx)), cy = int(std::floor(fy));
      const float tx = fx - cx, ty = fy - cy;
      const int xs[4] = {cx, cx + 1, cx, cx + 1}, ys[4] = {cy, cy, cy + 1, cy + 1};
      const float ws[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
      for (int k = 0; k < 4; ++k) {
        if (xs[k] < 0 || ys[k] < 0 || xs[k] >= nc || ys[k] >= nc) continue;
        pv.cell[k] = xs[k] * nc + ys[k];
        pv.weight[k] = ws[k] * gw;
      }
    }
}

HogGrid HogExtractor::Compute(const cv::Mat& image, cv::Point origin) const {
  HogGrid grid;
  Compute(image, &grid, origin);
  return grid;
}

namespace {

// Per-thread buffers of Compute and ComputeResized, kept from call to call so that a
// detector running one pyramid level after another allocates and zero-fills nothing.
struct ExtractorScratch {
  std::vector<float> gamma_rows;
  std::vector<int16_t> resized_row;
  std::vector<float> cells;
  LinearResize resize;
  cv::Mat fallback;
};
thread_local ExtractorScratch tls_scratch;

}  // namespace

void HogExtractor::Compute(const cv::Mat& image, HogGrid* grid, cv::Point origin) const {
  CheckImage(image, "HogExtractor::Compute");
  RunKernel(&image, nullptr, image.channels(), image.size(), grid, origin, "HogExtractor::Compute");
}

void HogExtractor::ComputeResized(const PlanarImage& image, cv::Size size, HogGrid* grid,
                                  cv::Point origin) const {
  if (image.size().empty())
    throw std::invalid_argument("HogExtractor::ComputeResized: empty image");
  if (!LinearResize::SameAsCvResize(image.size(), size)) {
    // OpenCV filters an exact halving by area: take its pixels as they are.
    cv::Mat& level = tls_scratch.fallback;
    cv::resize(image.image(), level, size, 0, 0, cv::INTER_LINEAR);
    RunKernel(&level, nullptr, level.channels(), size, grid, origin, "HogExtractor::ComputeResized");
    return;
  }
  tls_scratch.resize.Reset(image, size);
  RunKernel(nullptr, &tls_scratch.resize, image.channels(), size, grid, origin,
            "HogExtractor::ComputeResized");
}

void HogExtractor::SizeGrid(cv::Size image_size, cv::Point origin, HogGrid* grid,
                            const char* where) const {
  const HogOptions& o = options_;
  const int cs = o.cell_size, nc = o.block_cells;
  if (origin.x < 0 || origin.y < 0 || origin.x >= cs || origin.y >= cs)
    throw std::invalid_argument(std::string(where) + ": origin must lie in [0, cell_size)");
  const int cells_x = (image_size.width - origin.x) / cs, cells_y = (image_size.height - origin.y) / cs;
  if (cells_x < nc || cells_y < nc)
    throw std::invalid_argument(std::string(where) + ": image " + std::to_string(image_size.width) +
                                "x" + std::to_string(image_size.height) +
                                " is smaller than one HOG block");
  grid->options_ = o;
  grid->origin_ = origin;
  grid->cells_x_ = cells_x;
  grid->cells_y_ = cells_y;
  grid->blocks_x_ = cells_x - nc + 1;
  grid->blocks_y_ = cells_y - nc + 1;
  grid->block_size_ = o.BlockHistogramSize();
  grid->data_.resize(size_t(grid->blocks_x_) * grid->blocks_y_ * grid->block_size_);
}

namespace {

detail::GridJob MakeJob(const cv::Mat* image, LinearResize* resize, int channels,
                        const HogOptions& o, const float* lut, cv::Point origin, int cells_x,
                        int cells_y) {
  detail::GridJob job;
  job.image = image;
  job.resize = resize;
  job.lut = lut;
  job.gamma = o.gamma_correction;
  job.channels = channels;
  job.options = &o;
  job.origin = origin;
  job.cells_x = cells_x;
  job.cells_y = cells_y;
  job.gamma_rows = &tls_scratch.gamma_rows;
  job.resized_row = &tls_scratch.resized_row;
  job.cells = &tls_scratch.cells;
  return job;
}

}  // namespace

void HogExtractor::RunKernel(const cv::Mat* image, LinearResize* resize, int channels,
                             cv::Size image_size, HogGrid* grid, cv::Point origin,
                             const char* where) const {
  SizeGrid(image_size, origin, grid, where);
  detail::GridJob job = MakeJob(image, resize, channels, options_, gamma_lut_.data(), origin,
                                grid->cells_x_, grid->cells_y_);
  job.block_votes = block_votes_.data();
  job.out = grid->data_.data();
  Kernels().compute_grid(job);
}

void HogExtractor::RunCellKernel(const cv::Mat* image, LinearResize* resize, int channels,
                                 cv::Size size, CellHistogramMap* cells, CellHistogramMap* half,
                                 const char* where) const {
  const HogOptions& o = options_;
  if (o.spatial_interpolation || o.gaussian_block_weight)
    throw std::invalid_argument(std::string(where) +
                                ": cell histograms need the default voting (no spatial "
                                "interpolation, no Gaussian block weight)");
  const int cs = o.cell_size;
  cells->cells_x = size.width / cs;
  cells->cells_y = size.height / cs;
  cells->bins = o.bins;
  if (cells->cells_x < o.block_cells || cells->cells_y < o.block_cells)
    throw std::invalid_argument(std::string(where) + ": image " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " is smaller than one HOG block");
  cells->values.resize(size_t(cells->cells_x) * cells->cells_y * o.bins);
  if (half) {
    if (cs % 2 != 0)
      throw std::invalid_argument(std::string(where) + ": half cells need an even cell_size, not " +
                                  std::to_string(cs));
    half->cells_x = 2 * cells->cells_x;
    half->cells_y = 2 * cells->cells_y;
    half->bins = o.bins;
    half->values.resize(size_t(half->cells_x) * half->cells_y * o.bins);
  }
  const detail::GridJob job = MakeJob(image, resize, channels, o, gamma_lut_.data(), {0, 0},
                                      cells->cells_x, cells->cells_y);
  Kernels().compute_cells(job, cells->values.data(), half ? half->values.data() : nullptr);
}

void HogExtractor::ComputeCells(const cv::Mat& image, CellHistogramMap* cells,
                                CellHistogramMap* half) const {
  CheckImage(image, "HogExtractor::ComputeCells");
  RunCellKernel(&image, nullptr, image.channels(), image.size(), cells, half,
                "HogExtractor::ComputeCells");
}

void HogExtractor::ComputeCellsResized(const PlanarImage& image, cv::Size size,
                                       CellHistogramMap* cells, CellHistogramMap* half) const {
  if (image.size().empty())
    throw std::invalid_argument("HogExtractor::ComputeCellsResized: empty image");
  if (!LinearResize::SameAsCvResize(image.size(), size)) {
    cv::Mat& level = tls_scratch.fallback;
    cv::resize(image.image(), level, size, 0, 0, cv::INTER_LINEAR);
    RunCellKernel(&level, nullptr, level.channels(), size, cells, half,
                  "HogExtractor::ComputeCellsResized");
    return;
  }
  tls_scratch.resize.Reset(image, size);
  RunCellKernel(nullptr, &tls_scratch.resize, image.channels(), size, cells, half,
                "HogExtractor::ComputeCellsResized");
}

void HogExtractor::GridFromCells(const CellHistogramMap& cells, HogGrid* grid) const {
  const HogOptions& o = options_;
  if (cells.bins != o.bins)
    throw std::invalid_argument("HogExtractor::GridFromCells: cells of " + std::to_string(cells.bins) +
                                " bins, options say " + std::to_string(o.bins));
  SizeGrid({cells.cells_x * o.cell_size, cells.cells_y * o.cell_size}, {0, 0}, grid,
           "HogExtractor::GridFromCells");
  Kernels().normalize_blocks(cells.values.data(), cells.cells_x, cells.cells_y, o.block_cells,
                             o.bins, o.l2hys_clip, grid->data_.data());
}

std::vector<float> HogExtractor::ComputeWindow(const cv::Mat& image, cv::Point tl) const {
  CheckImage(image, "HogExtractor::ComputeWindow");
  const HogOptions& o = options_;
  if (tl.x < 0 || tl.y < 0 || tl.x + o.window_width > image.cols ||
      tl.y + o.window_height > image.rows)
    throw std::invalid_argument(
        "HogExtractor::ComputeWindow: window " + std::to_string(o.window_width) + "x" +
        std::to_string(o.window_height) + " at (" + std::to_string(tl.x) + "," +
        std::to_string(tl.y) + ") does not fit in the " + std::to_string(image.cols) + "x" +
        std::to_string(image.rows) + " image");
  // Only the pixels the window needs, plus one pixel of context on each side for the
  // gradient (at the image border the reflection is the image's own, as in Compute).
  const int x0 = std::max(0, tl.x - 1), y0 = std::max(0, tl.y - 1);
  const int x1 = std::min(image.cols, tl.x + o.window_width + 1);
  const int y1 = std::min(image.rows, tl.y + o.window_height + 1);
  const cv::Mat roi = image(cv::Rect(x0, y0, x1 - x0, y1 - y0));
  const cv::Point origin(tl.x - x0, tl.y - y0);
  const HogGrid grid = Compute(roi, origin);
  return grid.WindowDescriptor(0, 0);
}

cv::Mat HogExtractor::CellHistograms(const cv::Mat& image) const {
  CheckImage(image, "HogExtractor::CellHistograms");
  const int cs = options_.cell_size, bins = options_.bins;
  const int cells_x = image.cols / cs, cells_y = image.rows / cs;
  if (cells_x < 1 || cells_y < 1)
    throw std::invalid_argument("HogExtractor::CellHistograms: image smaller than one cell");
  cv::Mat cells(cells_y, cells_x * bins, CV_32F, cv::Scalar(0));
  Kernels().cell_histograms(image, gamma_lut_.data(), options_.gamma_correction, cs, bins, &cells);
  return cells;
}

}  // namespace lookout::hog
