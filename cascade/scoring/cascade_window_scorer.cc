#include "cascade/scoring/cascade_window_scorer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "hogcore/window_channels.h"

namespace lookout::scoring {

CascadeWindowScorer::CascadeWindowScorer(const cascade::ClassicalCascade& c, std::string name)
    : evaluator_(c), name_(std::move(name)), default_min_score_(evaluator_.DecisionThreshold()) {}

CascadeWindowScorer::CascadeWindowScorer(const cascade::WeightedCascade& c, std::string name,
                                         cascade::WeightedScore score)
    : evaluator_(c, score), name_(std::move(name)),
      default_min_score_(score == cascade::WeightedScore::kSignedConfidence && c.operating_min_score()
                             ? *c.operating_min_score()
                             : evaluator_.DecisionThreshold()) {
  if (score == cascade::WeightedScore::kSignedConfidence) verifier_ = c.verifier();
}

float CascadeWindowScorer::VerifiedScore(float score, float sum) const {
  const double base = evaluator_.DecisionThreshold();
  const double range = evaluator_.signed_range();
  const double vrange = double(verifier_->max_sum()) - verifier_->min_sum();
  const double r = 2.0 * (double(score) - base) * range;  // R - R_min
  const double v = std::clamp(double(sum), double(verifier_->min_sum()), double(verifier_->max_sum()));
  return float(base + 0.5 * (r + v - verifier_->min_sum()) / (range + vrange));
}

float CascadeWindowScorer::MaxVerifiedScore(float score) const {
  if (!verifier_) return score;
  return std::nextafter(VerifiedScore(score, verifier_->max_sum()), 1e30f);
}

void CascadeWindowScorer::Verify(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                                 const hog::WindowColour& colour, std::span<const cv::Rect2d> windows,
                                 std::span<float> scores) const {
  if (!verifier_) return;
  if (windows.size() != scores.size() || cells.size() != scores.size())
    throw std::invalid_argument("CascadeWindowScorer::Verify: cells, windows and scores differ in size");
  if (!(grid.options() == evaluator_.hog()))
    throw std::invalid_argument("CascadeWindowScorer::Verify: grid HOG options differ from the model's");
  thread_local std::vector<float> d;
  d.resize(size_t(verifier_->descriptor_size()));
  for (size_t i = 0; i < scores.size(); ++i) {
    if (!(scores[i] >= evaluator_.DecisionThreshold())) continue;
    hog::DescribeWindowChannels(grid, cells[i], colour, windows[i], d.data());
    scores[i] = VerifiedScore(scores[i], verifier_->Sum(d.data()));
  }
}

void CascadeWindowScorer::ScoreWindows(const hog::HogGrid& grid, std::vector<float>* scores) const {
  if (!(grid.options() == evaluator_.hog()))
    throw std::invalid_argument("CascadeWindowScorer " + name_ + ": grid HOG options [" +
                                grid.options().ToString() + "] differ from the model's [" +
                                evaluator_.hog().ToString() + "]");
  evaluator_.EvaluateAll(grid, scores);
}

}  // namespace lookout::scoring
