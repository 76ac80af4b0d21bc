#include "datasets/sliding_window_detector.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lookout::datasets {

void DetectorOptions::Validate() const {
  pyramid.Validate();
  if (max_candidates < 1)
    throw std::invalid_argument("detector option max_candidates = " +
                                std::to_string(max_candidates) + ": must be at least 1");
  if (!(nms_iou > 0 && nms_iou <= 1))
    throw std::invalid_argument("detector option nms_iou = " + std::to_string(nms_iou) +
                                ": must be in (0, 1]");
  if (!(box_height_fraction > 0 && box_height_fraction <= 1))
    throw std::invalid_argument("detector option box_height_fraction: must be in (0, 1]");
  if (!(box_aspect > 0 && box_aspect <= 4))
    throw std::invalid_argument("detector option box_aspect: must be in (0, 4]");
}

double IntersectionOverUnion(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<Detection> NonMaximumSuppression(std::vector<Detection> d, double iou) {
  std::stable_sort(d.begin(), d.end(),
                   [](const Detection& a, const Detection& b) { return a.score > b.score; });
  std::vector<Detection> kept;
  for (const auto& c : d) {
    bool keep = true;
    for (const auto& k : kept)
      if (IntersectionOverUnion(c.box, k.box) > iou) {
        keep = false;
        break;
      }
    if (keep) kept.push_back(c);
  }
  return kept;
}

SlidingWindowDetector::SlidingWindowDetector(const scoring::WindowScorer& scorer,
                                             const DetectorOptions& options)
    : scorer_(scorer), options_(options), extractor_(scorer.Hog()) {
  options_.Validate();
}

std::vector<Detection> SlidingWindowDetector::Detect(const cv::Mat& image) const {
  const auto& hog = scorer_.Hog();
  std::vector<Detection> cand;
  std::vector<float> scores;
  hog::ForEachPyramidLevel(image, extractor_, options_.pyramid, [&](double s, const hog::HogGrid& g) {
    scorer_.ScoreWindows(g, &scores);
    const double bh = hog.window_height * options_.box_height_fraction / s;
    const double bw = bh * options_.box_aspect;
    for (int cy = 0; cy < g.windows_y(); ++cy)
      for (int cx = 0; cx < g.windows_x(); ++cx) {
        const float v = scores[size_t(cy) * g.windows_x() + cx];
        if (!(v >= options_.min_score)) continue;
        // Window corner in level pixels, then in the original image.
        const double x = (g.origin().x + cx * hog.cell_size) / s;
        const double y = (g.origin().y + cy * hog.cell_size) / s;
        const double cxw = x + hog.window_width / (2 * s), cyw = y + hog.window_height / (2 * s);
        cand.push_back({{cxw - bw / 2, cyw - bh / 2, bw, bh}, v});
      }
  });
  if (int(cand.size()) > options_.max_candidates) {
    std::nth_element(cand.begin(), cand.begin() + options_.max_candidates, cand.end(),
                     [](const Detection& a, const Detection& b) { return a.score > b.score; });
    cand.resize(options_.max_candidates);
  }
  return NonMaximumSuppression(std::move(cand), options_.nms_iou);
}

}  // namespace lookout::datasets
