// WindowScorer: the one interface through which the detector, evaluation and negative
// mining see a window classifier — the cascade models, the linear-SVM peers. A scorer
// reads HOG features from a dense grid computed with its own options (Hog()).
#pragma once

#include <string>
#include <vector>

#include "cascade/cascade_evaluator.h"
#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"

namespace lookout::scoring {

class WindowScorer {
 public:
  virtual ~WindowScorer() = default;

  // Short name for tables and plot legends, e.g. "opencv-default", "cascade-28".
  virtual std::string Name() const = 0;

  // The HOG configuration (window size included) of the grids ScoreWindows accepts.
  virtual const hog::HogOptions& Hog() const = 0;

  // Writes one score per window of `grid`, scores[cy * grid.windows_x() + cx];
  // higher means more person-like; the decision threshold is the scorer's own
  // DecisionThreshold(). Requires grid.options() == Hog(). Const and thread-safe.
  virtual void ScoreWindows(const hog::HogGrid& grid, std::vector<float>* scores) const = 0;

  // The score at or above which the scorer calls a window a person.
  virtual float DecisionThreshold() const { return 0.f; }
  // The lowest score a detector reports by default: the model's operating point where it
  // carries one (cascade::WeightedCascade::operating_min_score), else DecisionThreshold().
  virtual float DefaultMinScore() const { return DecisionThreshold(); }

  // The cascade behind the scorer, or null. When there is one, ScoreWindows' scores are
  // its stage-ordered scores, and a caller may evaluate windows through it directly
  // (early rejection, CascadeEvaluator::EvaluateMany) with the same scores.
  virtual const cascade::CascadeEvaluator* Cascade() const { return nullptr; }
};

}  // namespace lookout::scoring
