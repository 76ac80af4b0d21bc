#include "cascade/scoring/cascade_window_scorer.h"

#include <stdexcept>

namespace lookout::scoring {

CascadeWindowScorer::CascadeWindowScorer(const cascade::ClassicalCascade& c, std::string name)
    : evaluator_(c), name_(std::move(name)), default_min_score_(evaluator_.DecisionThreshold()) {}

CascadeWindowScorer::CascadeWindowScorer(const cascade::WeightedCascade& c, std::string name,
                                         cascade::WeightedScore score)
    : evaluator_(c, score), name_(std::move(name)),
      default_min_score_(score == cascade::WeightedScore::kSignedConfidence && c.operating_min_score()
                             ? *c.operating_min_score()
                             : evaluator_.DecisionThreshold()) {}

void CascadeWindowScorer::ScoreWindows(const hog::HogGrid& grid, std::vector<float>* scores) const {
  if (!(grid.options() == evaluator_.hog()))
    throw std::invalid_argument("CascadeWindowScorer " + name_ + ": grid HOG options [" +
                                grid.options().ToString() + "] differ from the model's [" +
                                evaluator_.hog().ToString() + "]");
  evaluator_.EvaluateAll(grid, scores);
}

}  // namespace lookout::scoring
