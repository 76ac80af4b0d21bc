// Detection: one pedestrian found by the detector, in the input image's pixels.
#pragma once

#include <opencv2/core/types.hpp>

namespace lookout::vision {

struct Detection {
  cv::Rect2d box;        // the window mapped back to the input image
  float score = 0.f;     // cascade score (cascade/cascade_evaluator.h); higher is surer
  double scale = 1.0;    // pyramid factor of the level that found it (window / box size)
  int stages_passed = 0;
};

}  // namespace lookout::vision
