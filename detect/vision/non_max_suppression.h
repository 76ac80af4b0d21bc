// Non-maximum suppression of overlapping detections.
//   Greedy IoU (default): sort by score, keep the best, drop every remaining box whose
//     intersection over union with a kept one exceeds `iou_threshold`, or, when
//     `min_overlap_threshold` > 0, whose intersection over the smaller of the two boxes
//     exceeds that (Dollar's toolbox, ovrDnm 'min': a window on part of a person, or one
//     around two, overlaps the person's own box little by IoU but mostly by the smaller
//     area); repeat.
//   OpenCV grouping: cv::groupRectangles, as HOGDescriptor::detectMultiScale does
//     (clusters of similar boxes, eps 0.2; clusters with fewer than `group_threshold`
//     + 1 members are dropped; the score of a group is its best member's).
// Deterministic: equal scores are ordered by position.
#pragma once

#include <vector>

#include "common/detection.h"

namespace lookout::vision {

enum class NmsMethod { kNone, kGreedyIoU, kOpenCvGrouping };

struct NmsOptions {
  NmsMethod method = NmsMethod::kGreedyIoU;
  double iou_threshold = 0.5;  // greedy: suppress when IoU > this
  double min_overlap_threshold = 0;  // greedy: also suppress when intersection / smaller area > this; 0: off
  int group_threshold = 1;     // grouping: minimum neighbours of a kept group
  double group_eps = 0.2;      // grouping: relative difference of similar boxes
  void Validate() const;       // throws std::invalid_argument naming the field
};

std::vector<Detection> SuppressNonMaxima(std::vector<Detection> detections,
                                         const NmsOptions& options);

}  // namespace lookout::vision
