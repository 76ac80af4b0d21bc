#include "detect/vision/non_max_suppression.h"

#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::vision {

void NmsOptions::Validate() const {
  if (!(iou_threshold > 0 && iou_threshold <= 1))
    throw std::invalid_argument("NMS option iou_threshold = " + std::to_string(iou_threshold) +
                                ": must be in (0, 1]");
  if (!(min_overlap_threshold >= 0 && min_overlap_threshold <= 1))
    throw std::invalid_argument("NMS option min_overlap_threshold = " + std::to_string(min_overlap_threshold) +
                                ": must be in [0, 1] (0: off)");
  if (group_threshold < 0)
    throw std::invalid_argument("NMS option group_threshold = " + std::to_string(group_threshold) +
                                ": must be >= 0");
  if (!(group_eps > 0 && group_eps < 2))
    throw std::invalid_argument("NMS option group_eps = " + std::to_string(group_eps) +
                                ": must be in (0, 2)");
}

namespace {

bool Before(const Detection& a, const Detection& b) {
  if (a.score != b.score) return a.score > b.score;
  if (a.box.y != b.box.y) return a.box.y < b.box.y;
  if (a.box.x != b.box.x) return a.box.x < b.box.x;
  return a.box.width < b.box.width;
}

// Intersection over the smaller box's area (0 for an empty box).
double IntersectionOverMin(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area(), smaller = std::min(a.area(), b.area());
  return smaller > 0 ? inter / smaller : 0.0;
}

std::vector<Detection> Greedy(std::vector<Detection> d, double thr, double min_thr) {
  std::sort(d.begin(), d.end(), Before);
  std::vector<Detection> kept;
  for (const auto& cand : d) {
    bool suppressed = false;
    for (const auto& k : kept)
      if (IntersectionOverUnion(cand.box, k.box) > thr ||
          (min_thr > 0 && IntersectionOverMin(cand.box, k.box) > min_thr)) {
        suppressed = true;
        break;
      }
    if (!suppressed) kept.push_back(cand);
  }
  return kept;
}

std::vector<Detection> Grouping(const std::vector<Detection>& d, const NmsOptions& o) {
  // cv::groupRectangles works on integer rectangles; keep sub-pixel boxes by scaling.
  constexpr double kScale = 16.0;
  std::vector<cv::Rect> rects;
  std::vector<double> weights;
  for (const auto& x : d) {
    rects.emplace_back(int(std::lround(x.box.x * kScale)), int(std::lround(x.box.y * kScale)),
                       int(std::lround(x.box.width * kScale)), int(std::lround(x.box.height * kScale)));
    weights.push_back(x.score);
  }
  std::vector<int> labels;
  cv::partition(rects, labels, cv::SimilarRects(o.group_eps));
  int nclasses = 0;
  for (int l : labels) nclasses = std::max(nclasses, l + 1);
  std::vector<cv::Rect2d> sum(nclasses);
  std::vector<int> count(nclasses, 0);
  std::vector<int> best(nclasses, -1);
  for (size_t i = 0; i < d.size(); ++i) {
    const int l = labels[i];
    sum[l].x += d[i].box.x;
    sum[l].y += d[i].box.y;
    sum[l].width += d[i].box.width;
    sum[l].height += d[i].box.height;
    ++count[l];
    if (best[l] < 0 || Before(d[i], d[best[l]])) best[l] = int(i);
  }
  std::vector<Detection> out;
  for (int l = 0; l < nclasses; ++l) {
    if (count[l] <= o.group_threshold) continue;
    Detection g = d[best[l]];
    g.box = cv::Rect2d(sum[l].x / count[l], sum[l].y / count[l], sum[l].width / count[l],
                       sum[l].height / count[l]);
    out.push_back(g);
  }
  std::sort(out.begin(), out.end(), Before);
  return out;
}

}  // namespace

std::vector<Detection> SuppressNonMaxima(std::vector<Detection> detections,
                                         const NmsOptions& options) {
  options.Validate();
  switch (options.method) {
    case NmsMethod::kNone:
      std::sort(detections.begin(), detections.end(), Before);
      return detections;
    case NmsMethod::kGreedyIoU:
      return Greedy(std::move(detections), options.iou_threshold, options.min_overlap_threshold);
    case NmsMethod::kOpenCvGrouping:
      return Grouping(detections, options);
  }
  return detections;
}

}  // namespace lookout::vision
