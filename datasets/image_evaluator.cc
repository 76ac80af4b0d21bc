#include "datasets/image_evaluator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "datasets/window_sampler.h"

namespace lookout::datasets {

void ImageEvalOptions::Validate() const {
  if (!(iou_threshold > 0 && iou_threshold <= 1))
    throw std::invalid_argument("image evaluation option iou_threshold = " +
                                std::to_string(iou_threshold) + ": must be in (0, 1]");
  if (!(aspect >= 0 && aspect <= 4))
    throw std::invalid_argument("image evaluation option aspect = " + std::to_string(aspect) +
                                ": must be in [0, 4] (0: off)");
  if (!(min_height >= 0 && std::isfinite(min_height)))
    throw std::invalid_argument("image evaluation option min_height = " +
                                std::to_string(min_height) + ": must be >= 0 (0: off)");
}

namespace {

// Whether an annotated person counts (is found or missed) rather than being ignored.
bool Counted(const cv::Rect2d& person, const ImageEvalOptions& o) {
  return person.height >= o.min_height;
}

}  // namespace

cv::Rect2d StandardiseAspect(const cv::Rect2d& b, double aspect) {
  if (aspect <= 0) return b;
  const double w = aspect * b.height;
  return {b.x + (b.width - w) / 2, b.y, w, b.height};
}

std::vector<int> MatchDetections(const AnnotatedImage& truth,
                                 const std::vector<Detection>& detections,
                                 const ImageEvalOptions& o) {
  std::vector<cv::Rect2d> gt, ignore = truth.ignore;
  for (const auto& b : truth.boxes)
    (Counted(b, o) ? gt : ignore).push_back(StandardiseAspect(b, o.aspect));
  std::vector<size_t> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return detections[a].score > detections[b].score;
  });
  std::vector<bool> matched(gt.size(), false);
  std::vector<int> label(detections.size(), 0);
  for (const size_t d : order) {
    const cv::Rect2d box = StandardiseAspect(detections[d].box, o.aspect);
    // People first (bbGt sorts ignored ground truth last and stops at it once a person
    // matched): the unmatched person of highest IoU at or above the threshold.
    double best = o.iou_threshold;
    int best_g = -1;
    for (size_t g = 0; g < gt.size(); ++g) {
      if (matched[g]) continue;
      const double v = IntersectionOverUnion(box, gt[g]);
      if (v >= best) {
        best = v;
        best_g = int(g);
      }
    }
    if (best_g >= 0) {
      matched[size_t(best_g)] = true;
      label[d] = 1;
      continue;
    }
    // Ignore regions may absorb any number of detections; their overlap is measured on
    // the detection's own area, since a region may be far larger than a person.
    for (const auto& r : ignore) {
      if (box.area() <= 0) break;
      if ((box & r).area() / box.area() >= o.iou_threshold) {
        label[d] = -1;
        break;
      }
    }
  }
  return label;
}

ImageEvalResult EvaluateDetections(const std::vector<AnnotatedImage>& truth,
                                   const std::vector<std::vector<Detection>>& detections,
                                   const ImageEvalOptions& o) {
  o.Validate();
  if (truth.size() != detections.size())
    throw std::invalid_argument("EvaluateDetections: " + std::to_string(truth.size()) +
                                " images but detections for " +
                                std::to_string(detections.size()));
  ImageEvalResult r;
  r.images = int(truth.size());
  struct Scored {
    float score;
    int label;
  };
  std::vector<Scored> all;
  for (size_t i = 0; i < truth.size(); ++i) {
    for (const auto& b : truth[i].boxes) r.ground_truth += Counted(b, o);
    const auto labels = MatchDetections(truth[i], detections[i], o);
    for (size_t d = 0; d < labels.size(); ++d) {
      all.push_back({detections[i][d].score, labels[d]});
      r.detections++;
      if (labels[d] == 1) r.true_positives++;
      else if (labels[d] == 0) r.false_positives++;
      else r.ignored_detections++;
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Scored& a, const Scored& b) { return a.score > b.score; });
  const double npos = double(r.ground_truth), nimg = double(std::max(1, r.images));
  int64_t tp = 0, fp = 0;
  for (const auto& s : all) {
    if (s.label < 0) continue;
    (s.label == 1 ? tp : fp)++;
    r.curve.push_back({double(fp) / nimg, npos > 0 ? 1.0 - double(tp) / npos : 1.0});
  }
  // compRoc's reference points: the recall of the last point with FPPI <= ref, 0 (miss
  // rate 1) before the first point.
  double log_sum = 0;
  for (int k = 0; k < 9; ++k) {
    const double ref = std::pow(10.0, -2.0 + 0.25 * k);
    double miss = 1.0;
    for (const auto& p : r.curve) {
      if (p.false_positives <= ref * (1 + 1e-12)) miss = p.miss_rate;
      else break;  // FPPI never falls along the curve
    }
    r.reference.push_back({ref, miss});
    log_sum += std::log(std::max(1e-10, miss));
  }
  r.log_average_miss_rate = std::exp(log_sum / 9.0);
  return r;
}

ImageEvalResult EvaluateImages(const std::string& name, const ImageDetector& detector,
                               const std::vector<AnnotatedImage>& truth,
                               const ImageEvalOptions& options,
                               const ProgressCallback& progress) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::vector<Detection>> found(truth.size());
  std::vector<std::string> err(truth.size());
  const size_t chunk = 8;
  for (size_t b = 0; b < truth.size(); b += chunk) {
    const size_t e = std::min(truth.size(), b + chunk);
    tbb::parallel_for(b, e, [&](size_t i) {
      const cv::Mat img = ReadImageForHog(truth[i].path);
      if (img.empty()) {
        err[i] = "missing or unreadable image";
        return;
      }
      try {
        found[i] = detector(img);
      } catch (const std::exception& ex) {
        err[i] = ex.what();
      }
    });
    if (progress) progress({"detecting with " + name, int64_t(e), int64_t(truth.size())});
  }
  std::vector<AnnotatedImage> kept_truth;
  std::vector<std::vector<Detection>> kept_found;
  std::vector<std::string> skipped;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (!err[i].empty()) {
      skipped.push_back(truth[i].path.string() +
                        (truth[i].source.empty() ? "" : " (" + truth[i].source + ")") + ": " +
                        err[i]);
      continue;
    }
    kept_truth.push_back(truth[i]);
    kept_found.push_back(std::move(found[i]));
  }
  ImageEvalResult r = EvaluateDetections(kept_truth, kept_found, options);
  r.scorer = name;
  r.skipped = std::move(skipped);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace lookout::datasets
