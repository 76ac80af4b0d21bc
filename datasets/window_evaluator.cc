#include "datasets/window_evaluator.h"

#include <opencv2/core.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <span>

namespace lookout::datasets {

namespace {

// A verifying scorer's final scores for the accepted windows of one pyramid level of an
// image (level `scale`: window (cx, cy) covers the image's pixels from cell (cx, cy) / scale;
// `colour` built on the image).
void VerifyLevel(const scoring::WindowScorer& scorer, const hog::WindowColour& colour, double scale,
                 const hog::HogGrid& g, std::vector<float>* scores) {
  const float threshold = scorer.DecisionThreshold();
  std::vector<size_t> idx;
  std::vector<cv::Point> cells;
  std::vector<cv::Rect2d> windows;
  std::vector<float> accepted;
  for (size_t k = 0; k < scores->size(); ++k) {
    if (!((*scores)[k] >= threshold)) continue;
    const int cx = int(k % size_t(g.windows_x())), cy = int(k / size_t(g.windows_x()));
    cells.emplace_back(cx, cy);
    windows.push_back(g.WindowInSource(cells.back(), scale));
    accepted.push_back((*scores)[k]);
    idx.push_back(k);
  }
  if (idx.empty()) return;
  scorer.Verify(g, cells, colour, windows, accepted);
  for (size_t j = 0; j < idx.size(); ++j) (*scores)[idx[j]] = accepted[j];
}

}  // namespace

WindowEvalResult EvaluateWindows(const scoring::WindowScorer& scorer,
                                 const std::vector<ListEntry>& positives,
                                 const std::vector<ListEntry>& negatives,
                                 const WindowEvalOptions& options,
                                 const ProgressCallback& progress) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const hog::HogExtractor extractor(scorer.Hog());
  const bool verifies = scorer.Verifies();
  const float threshold = scorer.DecisionThreshold();
  WindowEvalResult r;
  r.scorer = scorer.Name();
  const int64_t total = int64_t(positives.size() + negatives.size());

  // Positives: the crop's grid is placed so that its window is on the lattice; the
  // scorer scores the grid and we read that one window's score.
  const int per = options.crops.mirror ? 2 : 1;
  std::vector<std::vector<float>> pos(positives.size());
  const auto pos_err = ForEachListImage(
      positives, 64,
      [&](size_t i, cv::Mat& img) {
        std::vector<float> scores;
        for (int m = 0; m < per; ++m) {
          if (m == 1) cv::flip(img, img, 1);
          const CropGrid g = ComputeCropGrid(img, extractor, options.crops);
          scorer.ScoreWindows(g.grid, &scores);
          float score = scores[size_t(g.cy) * g.grid.windows_x() + g.cx];
          if (verifies && score >= threshold) {
            const cv::Point off = CropWindowOffset(img.size(), scorer.Hog(), options.crops);
            const cv::Rect2d window(off.x, off.y, scorer.Hog().window_width, scorer.Hog().window_height);
            const cv::Point cell(g.cx, g.cy);
            scorer.Verify(g.grid, std::span(&cell, 1), hog::WindowColour(img), std::span(&window, 1),
                          std::span(&score, 1));
          }
          pos[i].push_back(score);
        }
      },
      [&](int64_t done) {
        if (progress) progress({"evaluating " + r.scorer, done, total});
      });
  for (size_t i = 0; i < positives.size(); ++i) {
    if (!pos_err[i].empty()) {
      r.skipped.push_back(positives[i].path.string() + " (list line " +
                          std::to_string(positives[i].line) + "): " + pos_err[i]);
      continue;
    }
    ++r.positive_images;
    r.positive_scores.insert(r.positive_scores.end(), pos[i].begin(), pos[i].end());
  }

  // Negatives: every window of every level.
  std::vector<std::vector<float>> neg(negatives.size());
  const auto neg_err = ForEachListImage(
      negatives, 16,
      [&](size_t i, cv::Mat& img) {
        std::vector<float> scores;
        std::optional<hog::WindowColour> colour;
        if (verifies) colour.emplace(img);
        hog::ForEachPyramidLevel(img, extractor, options.pyramid, [&](double scale, const hog::HogGrid& g) {
          scorer.ScoreWindows(g, &scores);
          if (verifies) VerifyLevel(scorer, *colour, scale, g, &scores);
          neg[i].insert(neg[i].end(), scores.begin(), scores.end());
        });
      },
      [&](int64_t done) {
        if (progress) progress({"evaluating " + r.scorer, int64_t(positives.size()) + done, total});
      });
  for (size_t i = 0; i < negatives.size(); ++i) {
    if (!neg_err[i].empty()) {
      r.skipped.push_back(negatives[i].path.string() + " (list line " +
                          std::to_string(negatives[i].line) + "): " + neg_err[i]);
      continue;
    }
    ++r.negative_images;
    r.negative_scores.insert(r.negative_scores.end(), neg[i].begin(), neg[i].end());
    std::vector<float>().swap(neg[i]);
  }
  std::sort(r.negative_scores.begin(), r.negative_scores.end(), std::greater<float>());
  r.positives = int64_t(r.positive_scores.size());
  r.negative_windows = int64_t(r.negative_scores.size());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

FppwPoint MissRateAtFppw(const WindowEvalResult& r, double fppw) {
  FppwPoint p;
  p.fppw = fppw;
  const int64_t n = r.negative_windows;
  if (n == 0 || r.positives == 0) return p;
  // Allowed false positives; the small slack keeps 1e-3 * 1000 from rounding to 0.999.
  const int64_t k = int64_t(std::floor(fppw * double(n) * (1 + 1e-12)));
  p.reachable = k >= 1;
  if (k >= n) {
    p.threshold = -std::numeric_limits<float>::max();
    p.miss_rate = 0;
    return p;
  }
  const float t = r.negative_scores[size_t(k)];  // the (k+1)-th highest
  // Ties: every negative equal to t must be rejected too, so a positive needs > t.
  int64_t missed = 0;
  for (float s : r.positive_scores) missed += s <= t;
  p.threshold = t;
  p.miss_rate = double(missed) / double(r.positives);
  return p;
}

std::vector<DetPoint> WindowDetCurve(const WindowEvalResult& r) {
  std::vector<DetPoint> curve;
  if (r.positives == 0 || r.negative_windows == 0) return curve;
  std::vector<float> pos = r.positive_scores;
  std::sort(pos.begin(), pos.end(), std::greater<float>());
  const auto& neg = r.negative_scores;  // descending
  const double P = double(pos.size()), N = double(neg.size());
  curve.push_back({0.0, 1.0});
  size_t j = 0;  // negatives with score >= current threshold
  for (size_t i = 0; i < pos.size(); ++i) {
    if (i + 1 < pos.size() && pos[i + 1] == pos[i]) continue;  // one corner per score
    while (j < neg.size() && neg[j] >= pos[i]) ++j;
    curve.push_back({double(j) / N, 1.0 - double(i + 1) / P});
  }
  return curve;
}

}  // namespace lookout::datasets
