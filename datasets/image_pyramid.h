// ImagePyramid: the scales at which a detector or a sampler looks at an image (SPEC §4:
// HOG grids are computed once per level and every window reads its features from them).
// Level i shows the image resized by factor scales[i] (> 1 is upsampling); scales fall
// geometrically by `scale_step` from `max_upscale` while a whole window still fits.
// A window at cell (cx, cy) of level i covers, in the original image,
//   x = (origin.x + cx * cell) / scale, width = window_width / scale  (same for y).
#pragma once

#include <opencv2/core/mat.hpp>

#include <functional>
#include <vector>

#include "hogcore/hog_extractor.h"
#include "hogcore/hog_grid.h"

namespace lookout::datasets {

struct PyramidOptions {
  double scale_step = 1.2;   // ratio between neighbouring levels, > 1
  double max_upscale = 2.0;  // factor of the first (largest) level, >= 0.05
  int max_levels = 64;       // at most this many levels

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// The factors for an image of `image` size and the window of `hog`, largest first.
// Empty when the window fits at no level. Requires options.Validate() to pass.
std::vector<double> PyramidScales(cv::Size image, const hog::HogOptions& hog,
                                  const PyramidOptions& options);

// Calls fn(scale, grid) for each level of `image`, largest first; the grid is computed
// with `extractor` on the resized image (INTER_AREA when shrinking, INTER_LINEAR when
// enlarging) and holds at least one window. Runs on the calling thread; reuses storage.
void ForEachPyramidLevel(const cv::Mat& image, const hog::HogExtractor& extractor,
                         const PyramidOptions& options,
                         const std::function<void(double scale, const hog::HogGrid& grid)>& fn);

// The number of windows of all levels (what ForEachPyramidLevel's grids hold).
int64_t CountPyramidWindows(cv::Size image, const hog::HogOptions& hog,
                            const PyramidOptions& options);

}  // namespace lookout::datasets
