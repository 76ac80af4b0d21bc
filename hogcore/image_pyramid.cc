#include "hogcore/image_pyramid.h"

#include <opencv2/imgproc.hpp>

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
  if (image.empty()) return;  // no level
  scales_ = PyramidScales(image.size(), extractor.options(), options_);
  if (options_.interpolation == PyramidInterpolation::kLinear && !scales_.empty())
    planar_.Assign(image);
}

void ImagePyramid::ComputeLevel(int level, HogGrid* grid, cv::Mat* scratch) const {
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
  cv::Mat scratch;
  for (int i = 0; i < pyramid.levels(); ++i) {
    pyramid.ComputeLevel(i, &grid, &scratch);
    if (grid.windows_x() > 0 && grid.windows_y() > 0) fn(pyramid.scale(i), grid);
  }
}

}  // namespace lookout::hog
