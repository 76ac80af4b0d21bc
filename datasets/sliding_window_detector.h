// SlidingWindowDetector: a small generic multi-scale detector over any WindowScorer, so
// that image-level evaluation works for every classifier: each pyramid level's dense HOG
// grid is scored by the scorer, windows at or above a score floor become boxes in image
// coordinates, and greedy non-maximum suppression keeps the best of overlapping boxes.
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <limits>
#include <vector>

#include "hogcore/image_pyramid.h"
#include "cascade/scoring/window_scorer.h"
#include "hogcore/hog_extractor.h"

namespace lookout::datasets {

struct Detection {
  cv::Rect2d box;  // pixels of the original image
  float score = 0;
};

struct DetectorOptions {
  hog::PyramidOptions pyramid{1.1, 1.0, 64, 0, hog::PyramidInterpolation::kAreaWhenShrinking};
  // Windows scoring below this are dropped before NMS. Low by default: the DET curve
  // needs the weak detections too.
  float min_score = -std::numeric_limits<float>::infinity();
  int max_candidates = 5000;   // per image, the highest-scoring, before NMS
  double nms_iou = 0.5;        // a box overlapping a kept one more than this is dropped
  // The reported box inside the window: the INRIA H96 convention puts a 96 px person in
  // the middle of a 64 x 128 window, so the box is 0.75 of the window's height, centred,
  // and box_aspect (width / height) wide.
  double box_height_fraction = 0.75;
  double box_aspect = 0.41;
  void Validate() const;
};

// Greedy NMS: boxes by falling score; each is kept unless its IoU with a kept box
// exceeds `iou`. Returns the kept detections, highest score first.
std::vector<Detection> NonMaximumSuppression(std::vector<Detection> detections, double iou);

// Intersection over union; 0 when either box is empty.
double IntersectionOverUnion(const cv::Rect2d& a, const cv::Rect2d& b);

class SlidingWindowDetector {
 public:
  // Keeps a reference to `scorer`, which must outlive the detector.
  SlidingWindowDetector(const scoring::WindowScorer& scorer, const DetectorOptions& options);

  // Detections in `image` (CV_8UC1 or CV_8UC3), highest score first. Const, thread-safe.
  std::vector<Detection> Detect(const cv::Mat& image) const;

 private:
  const scoring::WindowScorer& scorer_;
  DetectorOptions options_;
  hog::HogExtractor extractor_;
};

}  // namespace lookout::datasets
