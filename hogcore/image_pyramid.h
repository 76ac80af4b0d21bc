// ImagePyramid: the one scale ladder of the project (SPEC §4: HOG grids are computed once
// per level and every window reads its features from them), used by the detector, the
// window evaluator and sampler, the negative miner, the linear SVM's hard negatives and
// convert's reports.
//
// Level i shows the image resized by factor scales[i] (> 1 is upsampling): the first
// factor is `first_scale`, each next one the previous divided by `scale_step`, while a
// whole window still fits (level size lround(width * s) x lround(height * s)), at most
// `max_levels` levels, and, when max_object_height > 0, while the window does not cover
// more than that many pixels of the original image.
// A window at cell (cx, cy) of level i covers, in the original image,
//   x = cx * cell * (width / level_width), width = window_width * (width / level_width)
// (same for y), i.e. about (cx * cell) / scale and window_width / scale.
//
// Interpolation: kLinear resizes every level bilinearly, and the HOG reads cv::resize's
// INTER_LINEAR values row by row from the image's planes without forming the level
// (HogExtractor::ComputeResized, bit-identical to resizing first); kAreaWhenShrinking uses
// INTER_AREA below scale 1 and INTER_LINEAR above (slower, smoother small levels: what the
// evaluation protocols were measured with). A level of the image's own size is the image.
//
// Thread safety: ImagePyramid is immutable after construction; ComputeLevel is const and
// may be called from several threads at once (each with its own grid).
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <functional>
#include <vector>

#include "hogcore/hog_extractor.h"
#include "hogcore/hog_grid.h"
#include "hogcore/linear_resize.h"

namespace lookout::hog {

enum class PyramidInterpolation { kLinear, kAreaWhenShrinking };

struct PyramidOptions {
  double scale_step = 1.2;   // ratio between neighbouring levels, in (1, 4]
  double first_scale = 1.0;  // factor of the first (largest) level, in [0.05, 16]
  int max_levels = 64;       // at most this many levels, >= 1
  int max_object_height = 0; // pixels of the original image; 0: no limit
  PyramidInterpolation interpolation = PyramidInterpolation::kLinear;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// The size of the level of factor `scale`: lround of each side times the factor.
cv::Size PyramidLevelSize(cv::Size image, double scale);

// The factors for an image of `image` size and the window of `hog`, largest first.
// Empty when the window fits at no level. Requires options.Validate() to pass.
std::vector<double> PyramidScales(cv::Size image, const HogOptions& hog,
                                  const PyramidOptions& options);

// The number of windows of a grid of `level` size (whole cells, blocks on the lattice).
int64_t CountLevelWindows(cv::Size level, const HogOptions& hog);

// The number of windows of all levels (what the levels' grids hold).
int64_t CountPyramidWindows(cv::Size image, const HogOptions& hog, const PyramidOptions& options);

class ImagePyramid {
 public:
  // Keeps a reference to `extractor` (must outlive the pyramid) and a shallow copy of
  // `image` (CV_8UC1 or CV_8UC3; empty: no level). Validates `options` and, for kLinear,
  // the image type (throws std::invalid_argument).
  ImagePyramid(const cv::Mat& image, const HogExtractor& extractor, const PyramidOptions& options);

  int levels() const { return int(scales_.size()); }
  const std::vector<double>& scales() const { return scales_; }
  double scale(int level) const { return scales_[size_t(level)]; }
  cv::Size level_size(int level) const { return PyramidLevelSize(image_.size(), scale(level)); }

  // The HOG grid of level `level` (0 <= level < levels()) into `grid` (its storage is
  // reused). `scratch` holds the resized image where the interpolation forms one.
  void ComputeLevel(int level, HogGrid* grid, cv::Mat* scratch) const;

 private:
  cv::Mat image_;
  const HogExtractor& extractor_;
  PyramidOptions options_;
  std::vector<double> scales_;
  PlanarImage planar_;  // kLinear: the image's planes, read by every level
};

// Calls fn(scale, grid) for each level of `image` that holds a window, largest first, on
// the calling thread (storage reused from level to level).
void ForEachPyramidLevel(const cv::Mat& image, const HogExtractor& extractor,
                         const PyramidOptions& options,
                         const std::function<void(double scale, const HogGrid& grid)>& fn);

}  // namespace lookout::hog
