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
  if (options_.approximate_levels > 0 && !CanApproximateLevels(extractor.options()))
    throw std::invalid_argument(
        "pyramid option approximate_levels = " + std::to_string(options_.approximate_levels) +
        ": needs the default HOG voting (no spatial interpolation, no Gaussian block weight) and "
        "an even cell_size (approximated levels resample half cells); this HOG: " +
        extractor.options().ToString());
  if (image.empty()) return;  // no level
  scales_ = PyramidScales(image.size(), extractor.options(), options_);
  if (options_.interpolation == PyramidInterpolation::kLinear && !scales_.empty())
    planar_.Assign(image);
}

namespace {

// dst's cells (cell_size pixels of dst_level) from the half cells of the exact level: a dst
// cell covers the src pixels [c * cell * k, (c + 1) * cell * k) (k the levels' pixel
// ratio, per axis), and every half cell adds with the share of it inside that span (per
// axis, so the weights are separable), normalised by the area and times `gain`. Why half
// cells: resampled from whole cells, a cell half a cell off the exact lattice is the mean
// of two, a 16-pixel blur that moved the cascade's negative scores (window-level miss rate
// at 1e-4 FPPW 0.204 -> 0.264 on INRIA's val negatives); from half cells only the edges are
// split (0.208). docs/BENCHMARKS.md has the figures.
void ResampleHalfCells(const CellHistogramMap& fine, cv::Size src_level, cv::Size dst_level,
                       int cell_size, float gain, CellHistogramMap* dst) {
  const int fine_size = cell_size / 2;
  const int bins = fine.bins;
  dst->bins = bins;
  dst->cells_x = dst_level.width / cell_size;
  dst->cells_y = dst_level.height / cell_size;
  dst->values.assign(size_t(dst->cells_x) * dst->cells_y * bins, 0.f);
  struct Taps {
    int first;
    std::vector<float> w;
  };
  auto taps = [&](int n_dst, int n_fine, double k) {
    std::vector<Taps> t(n_dst);
    for (int c = 0; c < n_dst; ++c) {
      const double a = c * cell_size * k / fine_size, b = (c + 1) * cell_size * k / fine_size;
      const int i0 = std::clamp(int(std::floor(a)), 0, n_fine - 1);
      const int i1 = std::clamp(int(std::ceil(b)) - 1, i0, n_fine - 1);
      t[c].first = i0;
      for (int i = i0; i <= i1; ++i)
        t[c].w.push_back(float(std::max(0.0, std::min(b, i + 1.0) - std::max(a, double(i)))));
    }
    return t;
  };
  const double kx = double(src_level.width) / dst_level.width;
  const double ky = double(src_level.height) / dst_level.height;
  const std::vector<Taps> tx = taps(dst->cells_x, fine.cells_x, kx);
  const std::vector<Taps> ty = taps(dst->cells_y, fine.cells_y, ky);
  const float norm = gain / float(kx * ky * (cell_size / fine_size) * (cell_size / fine_size));
  std::vector<float> row(size_t(fine.cells_x) * bins);
  for (int cy = 0; cy < dst->cells_y; ++cy) {
    std::fill(row.begin(), row.end(), 0.f);
    for (size_t i = 0; i < ty[cy].w.size(); ++i) {
      const float* r = fine.cell(0, ty[cy].first + int(i));
      const float w = ty[cy].w[i] * norm;
      for (size_t j = 0; j < row.size(); ++j) row[j] += r[j] * w;
    }
    float* out = dst->cell(0, cy);
    for (int cx = 0; cx < dst->cells_x; ++cx)
      for (size_t i = 0; i < tx[cx].w.size(); ++i) {
        const float* a = row.data() + size_t(tx[cx].first + int(i)) * bins;
        const float w = tx[cx].w[i];
        for (int k = 0; k < bins; ++k) out[size_t(cx) * bins + k] += a[k] * w;
      }
  }
}

}  // namespace

void ImagePyramid::ExactCells(int level, PyramidScratch* scratch) const {
  const double s = scale(level);
  const cv::Size size = level_size(level);
  if (size == image_.size()) {
    extractor_.ComputeCells(image_, &scratch->exact, &scratch->half);
  } else if (options_.interpolation == PyramidInterpolation::kLinear) {
    extractor_.ComputeCellsResized(planar_, size, &scratch->exact, &scratch->half);
  } else {
    cv::resize(image_, scratch->level, size, 0, 0, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    extractor_.ComputeCells(scratch->level, &scratch->exact, &scratch->half);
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
  ResampleHalfCells(scratch->half, level_size(source), level_size(level),
                    extractor_.options().cell_size, gain, &scratch->cells);
  extractor_.GridFromCells(scratch->cells, grid);
}

void ImagePyramid::ComputeLevel(int level, HogGrid* grid, cv::Mat* scratch) const {
  if (options_.approximate_levels > 0) {
    PyramidScratch own;
    ComputeLevel(level, grid, &own);
    return;
  }
  const cv::Size size = level_size(level);
  if (size == image_.size()) {
    extractor_.Compute(image_, grid);
  } else if (options_.interpolation == PyramidInterpolation::kLinear) {
    // The level is never formed: the HOG reads the INTER_LINEAR values row by row from the
    // planes (bit-identical), which saves writing and re-reading every level's pixels.
    extractor_.ComputeResized(planar_, size, grid);
  } else {
    FormLevel(level, scratch);
    extractor_.Compute(*scratch, grid);
  }
}

void ImagePyramid::FormLevel(int level, cv::Mat* out) const {
  const bool area = options_.interpolation == PyramidInterpolation::kAreaWhenShrinking &&
                    scale(level) < 1.0;
  cv::resize(image_, *out, level_size(level), 0, 0, area ? cv::INTER_AREA : cv::INTER_LINEAR);
}

void ImagePyramid::ComputeMirroredLevel(int level, HogGrid* grid, cv::Mat* scratch) const {
  if (options_.approximate_levels > 0)
    throw std::logic_error("ImagePyramid::ComputeMirroredLevel: exact levels only (approximate_levels 0)");
  const cv::Size size = level_size(level);
  cv::Mat formed;
  if (size == image_.size()) formed = image_;
  else FormLevel(level, &formed);
  cv::flip(formed, *scratch, 1);
  extractor_.Compute(*scratch, grid, {size.width % extractor_.options().cell_size, 0});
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
