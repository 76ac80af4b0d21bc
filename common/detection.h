// Detection: one object found by a sliding-window detector, in the input image's pixels;
// the value the detector returns, the evaluation matches and the runtime fuses.
#pragma once

#include <opencv2/core/types.hpp>

namespace lookout {

struct Detection {
  cv::Rect2d box;        // in the input image (DetectorOptions::box: the window or the person in it)
  float score = 0.f;     // the scorer's score; higher is surer (cascades: stage-ordered)
  double scale = 1.0;    // pyramid factor of the level that found it
  int stages_passed = 0; // cascades: stages the window passed; other scorers: 0
  // The detection window itself, in the input image (may cross its edge when the detector
  // pads; `box` is clipped, this is not). Last, so that {box, score} initialisers stay valid.
  cv::Rect2d window{};
};

// Intersection over union; 0 when either box is empty.
double IntersectionOverUnion(const cv::Rect2d& a, const cv::Rect2d& b);

}  // namespace lookout
