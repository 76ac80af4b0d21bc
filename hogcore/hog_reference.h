// The plain scalar HOG (SPEC §4), written for clarity, in double precision, straight
// from the definitions: the yardstick the fast path (HogExtractor) is tested against.
// Never used outside tests and benchmarks.
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

#include "hogcore/hog_options.h"

namespace lookout::hog {

// Descriptor of the window at `top_left` of `image` (CV_8UC1 or CV_8UC3 BGR), in the
// layout documented in hog_grid.h.
std::vector<float> ReferenceWindowDescriptor(const cv::Mat& image, cv::Point top_left,
                                             const HogOptions& options);

}  // namespace lookout::hog
