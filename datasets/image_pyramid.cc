#include "datasets/image_pyramid.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::datasets {

void PyramidOptions::Validate() const {
  if (!(scale_step > 1.0 && scale_step <= 4.0))
    throw std::invalid_argument("pyramid option scale_step = " + std::to_string(scale_step) +
                                ": must be in (1, 4]");
  if (!(max_upscale >= 0.05 && max_upscale <= 16.0))
    throw std::invalid_argument("pyramid option max_upscale = " + std::to_string(max_upscale) +
                                ": must be in [0.05, 16]");
  if (max_levels < 1)
    throw std::invalid_argument("pyramid option max_levels = " + std::to_string(max_levels) +
                                ": must be at least 1");
}

namespace {
cv::Size LevelSize(cv::Size image, double s) {
  return {int(std::lround(image.width * s)), int(std::lround(image.height * s))};
}
}  // namespace

std::vector<double> PyramidScales(cv::Size image, const hog::HogOptions& hog,
                                  const PyramidOptions& options) {
  std::vector<double> scales;
  double s = options.max_upscale;
  for (int i = 0; i < options.max_levels; ++i, s /= options.scale_step) {
    const cv::Size size = LevelSize(image, s);
    if (size.width < hog.window_width || size.height < hog.window_height) break;
    scales.push_back(s);
  }
  return scales;
}

void ForEachPyramidLevel(const cv::Mat& image, const hog::HogExtractor& extractor,
                         const PyramidOptions& options,
                         const std::function<void(double, const hog::HogGrid&)>& fn) {
  hog::HogGrid grid;
  cv::Mat level;
  for (const double s : PyramidScales(image.size(), extractor.options(), options)) {
    const cv::Size size = LevelSize(image.size(), s);
    if (size == image.size()) {
      level = image;
    } else {
      cv::resize(image, level, size, 0, 0, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    }
    extractor.Compute(level, &grid);
    if (grid.windows_x() > 0 && grid.windows_y() > 0) fn(s, grid);
  }
}

int64_t CountPyramidWindows(cv::Size image, const hog::HogOptions& hog,
                            const PyramidOptions& options) {
  // Mirrors HogGrid: whole cells, block positions on the lattice, window positions.
  const int s = hog.block_stride / hog.cell_size;
  int64_t n = 0;
  for (const double f : PyramidScales(image, hog, options)) {
    const cv::Size size = LevelSize(image, f);
    const int bx = size.width / hog.cell_size - hog.block_cells + 1;
    const int by = size.height / hog.cell_size - hog.block_cells + 1;
    const int wx = bx - (hog.BlocksPerWindowX() - 1) * s;
    const int wy = by - (hog.BlocksPerWindowY() - 1) * s;
    if (wx > 0 && wy > 0) n += int64_t(wx) * wy;
  }
  return n;
}

}  // namespace lookout::datasets
