// Image-level evaluation, the Caltech Pedestrian protocol (Dollar, Wojek, Schiele,
// Perona, PAMI 2012; bbGt.m evalRes / compRoc): detections and ground truth boxes are
// standardised to width = aspect * height about their centres, each image's detections
// are matched greedily by falling score to the unmatched ground truth box of highest
// IoU >= 0.5; a detection matching no person but covering an ignore region (intersection
// over the detection's own area >= 0.5) counts neither way. Over all images: miss rate
// against false positives per image (FPPI), and the log-average miss rate: the geometric
// mean of the miss rates at the 9 FPPI points 10^-2, 10^-1.75, ..., 10^0, each the miss
// rate of the last curve point at or below that FPPI (1 where there is none).
// Ignore regions are used as given (they are areas, not people: not standardised).
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "datasets/annotated_image.h"
#include "datasets/det_plot.h"
#include "common/detection.h"

namespace lookout::datasets {

struct ImageEvalOptions {
  double iou_threshold = 0.5;
  double aspect = 0.41;  // standardised width / height; 0 leaves boxes as they are
  // People shorter than this [px] are not counted: each becomes an ignore region (its
  // standardised box), as Caltech's "reasonable" setting (50) turns people outside its
  // height range into ignored ground truth. 0: every person counts.
  double min_height = 0;
  void Validate() const;
};

// Labels of one image's detections after matching, in the order given:
// 1 true positive, 0 false positive, -1 ignored (matched an ignore region).
std::vector<int> MatchDetections(const AnnotatedImage& truth,
                                 const std::vector<Detection>& detections,
                                 const ImageEvalOptions& options);

struct ImageEvalResult {
  std::string scorer;
  int images = 0;                   // images evaluated
  int64_t ground_truth = 0;         // people counted (not ignore regions, none under min_height)
  int64_t detections = 0;           // all detections, ignored included
  int64_t true_positives = 0;       // at the lowest threshold
  int64_t false_positives = 0;
  int64_t ignored_detections = 0;
  std::vector<DetPoint> curve;      // (FPPI, miss rate) after each counted detection
  std::vector<DetPoint> reference;  // the 9 points of the log-average
  double log_average_miss_rate = 1;
  std::vector<std::string> skipped; // "path (source): why"
  double seconds = 0;
};

// The protocol on given detections; detections[i] belongs to truth[i].
ImageEvalResult EvaluateDetections(const std::vector<AnnotatedImage>& truth,
                                   const std::vector<std::vector<Detection>>& detections,
                                   const ImageEvalOptions& options);

// A detector as the evaluation sees it: an image (as ReadImageForHog reads it) in,
// detections out. Called from several threads at once (it must be thread-safe, as
// vision::PedestrianDetector::Detect is).
using ImageDetector = std::function<std::vector<Detection>(const cv::Mat& image)>;

// Runs `detector` over every image (TBB, parallel over images), then EvaluateDetections;
// the result is named `name`. Missing or unreadable images, and images the detector throws
// on, are listed in skipped and left out (with their people); the rest are evaluated.
ImageEvalResult EvaluateImages(const std::string& name, const ImageDetector& detector,
                               const std::vector<AnnotatedImage>& truth,
                               const ImageEvalOptions& options,
                               const ProgressCallback& progress = {});

// Box resized to width = aspect * height about its centre, height kept.
cv::Rect2d StandardiseAspect(const cv::Rect2d& box, double aspect);

}  // namespace lookout::datasets
