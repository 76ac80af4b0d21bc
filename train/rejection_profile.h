// RejectionProfile: where a cascade rejects the windows of a set of images: how many
// windows stop at each stage (and how many pass them all), for the classical or the
// weighted rule. Over every cell-aligned window of each image's pyramid (scale 1, then
// divided by `scale_step` while a window fits; no upsampling, as at run time).
// Deterministic; parallel over images with per-image counts summed in image order.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

#include "cascade/cascade_evaluator.h"
#include "hogcore/image_pyramid.h"

namespace lookout::train {

struct RejectionProfile {
  int64_t windows = 0;
  std::vector<int64_t> rejected_at;  // per stage
  int64_t accepted = 0;
  double mean_stages = 0;            // mean number of stages evaluated per window
  double AcceptedShare() const { return windows ? double(accepted) / double(windows) : 0.0; }
};

// The pyramid of convert's reports (MeasureRejection and MeasureNegativeConfidences, so
// that "a share of windows" means the same windows in both): scale 1, then divided by
// `scale_step` while a window fits, every level bilinear.
hog::PyramidOptions ReportPyramid(double scale_step);

RejectionProfile MeasureRejection(const cascade::CascadeEvaluator& evaluator,
                                  const std::vector<cv::Mat>& images, double scale_step = 1.25);

}  // namespace lookout::train
