#include "hogcore/image_pyramid.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::hog {

void PyramidOptions::Validate() const {
  if (!(scale_step > 1.0 && scale_step <= 4.0))
    throw std::invalid_argument("pyramid option scale_step = " + std::to_string(scale_step) +
                                ": must be in (1, 4]");
  if (!(first_scale >= 0.05 && first_scale <= 16.0))
    throw std::invalid_argument("pyramid option first_scale = " + std::to_string(first_scale) +
                                ": must be in [0.05, 16]");
  if (max_levels < 1)
    throw std::invalid_argument("pyramid option max_levels = " + std::to_string(max_levels) +
                                ": must be at least 1");
  if (approximate_levels < 0 || approximate_levels > 16)
    throw std::invalid_argument("pyramid option approximate_levels = " +
                                std::to_string(approximate_levels) + ": must be in [0, 16]");
  if (max_object_height < 0)
    throw std::invalid_argument("pyramid option max_object_height = " +
                                std::to_string(max_object_height) + ": must be >= 0 (0: no limit)");
}

cv::Size PyramidLevelSize(cv::Size image, double s) {
  return {int(std::lround(image.width * s)), int(std::lround(image.height * s))};
}

std::vector<double> PyramidScales(cv::Size image, const HogOptions& hog,
                                  const PyramidOptions& options) {
  std::vector<double> scales;
  const double win_h = hog.window_height;
  double s = options.first_scale;
  for (int i = 0; i < options.max_levels; ++i, s /= options.scale_step) {
    const cv::Size size = PyramidLevelSize(image, s);
    if (size.width < hog.window_width || size.height < hog.window_height) break;
    // A level of factor s shows objects of height win_h / s (the tolerance keeps a level
    // whose objects are the limit itself, up to rounding).
    if (options.max_object_height > 0 && win_h / s > options.max_object_height * 1.000001) break;
    scales.push_back(s);
  }
  return scales;
}

int64_t CountLevelWindows(cv::Size size, const HogOptions& hog) {
  // Mirrors HogGrid: whole cells, block positions on the lattice, window positions.
  const int s = hog.block_stride / hog.cell_size;
  const int bx = size.width / hog.cell_size - hog.block_cells + 1;
  const int by = size.height / hog.cell_size - hog.block_cells + 1;
  const int wx = bx - (hog.BlocksPerWindowX() - 1) * s;
  const int wy = by - (hog.BlocksPerWindowY() - 1) * s;
  return wx > 0 && wy > 0 ? int64_t(wx) * wy : 0;
}

int64_t CountPyramidWindows(cv::Size image, const HogOptions& hog, const PyramidOptions& options) {
  int64_t n = 0;
  for (const double f : PyramidScales(image, hog, options))
    n += CountLevelWindows(PyramidLevelSize(image, f), hog);
  return n;
}

ImagePyramid::ImagePyramid(const cv::Mat& image, const HogExtractor& extractor,
                           const PyramidOptions& options)
    : image_(image), extractor_(extractor), options_(options) {
  options_.Validate();
  static std::atomic<uint64_t> next_id{1};
  id_ = next_id.fetch_add(1);
  if (options_.approximate_levels > 0) {
    const HogOptions& h = extractor.options();
    if (h.spatial_interpolation || h.gaussian_block_weight)
      throw std::invalid_argument(
          "pyramid option approximate_levels = " + std::to_string(options_.approximate_levels) +
          ": needs the default HOG voting (no spatial interpolation, no Gaussian block weight)");
  }
  if (image.empty()) return;  // no level
  scales_ = PyramidScales(image.size(), extractor.options(), options_);
  if (options_.interpolation == PyramidInterpolation::kLinear && !scales_.empty())
    planar_.Assign(image);
}

namespace {

// dst's cells from src's (the exact level's): bilinear in cell-centre coordinates mapped
// through the pixel ratio of the two levels, clamped at the border, times `gain`.
void ResampleCells(const CellHistogramMap& src, cv::Size src_level, cv::Size dst_level,
                   int cell_size, float gain, CellHistogramMap* dst) {
  const int bins = src.bins;
  dst->bins = bins;
  dst->cells_x = dst_level.width / cell_size;
  dst->cells_y = dst_level.height / cell_size;
  dst->values.resize(size_t(dst->cells_x) * dst->cells_y * bins);
  const double kx = double(src_level.width) / dst_level.width;
  const double ky = double(src_level.height) / dst_level.height;
  // Per destination column: the two source columns and the second one's weight.
  struct Tap {
    int i0, i1;
    float w1;
  };
  auto taps = [](int n_dst, int n_src, double k) {
    std::vector<Tap> t(n_dst);
    for (int c = 0; c < n_dst; ++c) {
      const double u = (c + 0.5) * k - 0.5;
      const int i0 = std::clamp(int(std::floor(u)), 0, n_src - 1);
      const int i1 = std::min(i0 + 1, n_src - 1);
      t[c] = {i0, i1, float(std::clamp(u - i0, 0.0, 1.0))};
    }
    return t;
  };
  const std::vector<Tap> tx = taps(dst->cells_x, src.cells_x, kx);
  const std::vector<Tap> ty = taps(dst->cells_y, src.cells_y, ky);
  std::vector<float> row(size_t(src.cells_x) * bins);
  for (int cy = 0; cy < dst->cells_y; ++cy) {
    const float* r0 = src.cell(0, ty[cy].i0);
    const float* r1 = src.cell(0, ty[cy].i1);
    const float wy1 = ty[cy].w1 * gain, wy0 = (1.f - ty[cy].w1) * gain;
    for (size_t j = 0; j < row.size(); ++j) row[j] = r0[j] * wy0 + r1[j] * wy1;
    float* out = dst->cell(0, cy);
    for (int cx = 0; cx < dst->cells_x; ++cx) {
      const float* a = row.data() + size_t(tx[cx].i0) * bins;
      const float* b = row.data() + size_t(tx[cx].i1) * bins;
      const float w1 = tx[cx].w1, w0 = 1.f - w1;
      for (int k = 0; k < bins; ++k) out[size_t(cx) * bins + k] = a[k] * w0 + b[k] * w1;
    }
  }
}

}  // namespace

void ImagePyramid::ExactCells(int level, PyramidScratch* scratch) const {
  const double s = scale(level);
  const cv::Size size = level_size(level);
  if (size == image_.size()) {
    extractor_.ComputeCells(image_, &scratch->exact);
  } else if (options_.interpolation == PyramidInterpolation::kLinear) {
    extractor_.ComputeCellsResized(planar_, size, &scratch->exact);
  } else {
    cv::resize(image_, scratch->level, size, 0, 0, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    extractor_.ComputeCells(scratch->level, &scratch->exact);
  }
  scratch->pyramid = id_;
  scratch->exact_level = level;
}

void ImagePyramid::ComputeLevel(int level, HogGrid* grid, PyramidScratch* scratch) const {
  if (options_.approximate_levels == 0) {
    ComputeLevel(level, grid, &scratch->level);
    return;
  }
  const int source = level - level % (options_.approximate_levels + 1);
  if (scratch->pyramid != id_ || scratch->exact_level != source) ExactCells(source, scratch);
  if (level == source) {
    extractor_.GridFromCells(scratch->exact, grid);
    return;
  }
  const float gain = float(std::pow(scale(source) / scale(level), kPyramidLambda));
  ResampleCells(scratch->exact, level_size(source), level_size(level),
                extractor_.options().cell_size, gain, &scratch->cells);
  extractor_.GridFromCells(scratch->cells, grid);
}

void ImagePyramid::ComputeLevel(int level, HogGrid* grid, cv::Mat* scratch) const {
  if (options_.approximate_levels > 0) {
    PyramidScratch own;
    ComputeLevel(level, grid, &own);
    return;
  }
  const double s = scale(level);
  const cv::Size size = level_size(level);
  if (size == image_.size()) {
    extractor_.Compute(image_, grid);
  } else if (options_.interpolation == PyramidInterpolation::kLinear) {
    // The level is never formed: the HOG reads the INTER_LINEAR values row by row from the
    // planes (bit-identical), which saves writing and re-reading every level's pixels.
    extractor_.ComputeResized(planar_, size, grid);
  } else {
    cv::resize(image_, *scratch, size, 0, 0, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    extractor_.Compute(*scratch, grid);
  }
}

void ForEachPyramidLevel(const cv::Mat& image, const HogExtractor& extractor,
                         const PyramidOptions& options,
                         const std::function<void(double, const HogGrid&)>& fn) {
  const ImagePyramid pyramid(image, extractor, options);
  HogGrid grid;
  PyramidScratch scratch;
  for (int i = 0; i < pyramid.levels(); ++i) {
    pyramid.ComputeLevel(i, &grid, &scratch);
    if (grid.windows_x() > 0 && grid.windows_y() > 0) fn(pyramid.scale(i), grid);
  }
}

}  // namespace lookout::hog
