// WindowScorer: the one interface through which the detector, evaluation and negative
// mining see a window classifier — the cascade models, the linear-SVM peers. A scorer
// reads HOG features from a dense grid computed with its own options (Hog()).
#pragma once

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <span>
#include <string>
#include <vector>

#include "cascade/cascade_evaluator.h"
#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"
#include "hogcore/window_channels.h"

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

  // Beyond the grid: a scorer may re-rank the windows it accepted with what the grid does not
  // hold, the colours of the image (a model's colour verification stage,
  // cascade/colour_verifier.h). Where Verifies(), callers pass the windows of one grid that
  // score >= DecisionThreshold() to Verify: `cells[i]` is window i's top-left cell in `grid`
  // (the grid it was scored on), `windows[i]` its rectangle in the image `colour` was built
  // from, `scores[i]` its grid score on entry and its final score on return, still >=
  // DecisionThreshold(). Const and thread-safe.
  virtual bool Verifies() const { return false; }
  virtual void Verify(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                      const hog::WindowColour& colour, std::span<const cv::Rect2d> windows,
                      std::span<float> scores) const {}
  // An upper bound of the final score of an accepted window of grid score `score`, so that a
  // caller may skip verifying windows that cannot reach its floor.
  virtual float MaxVerifiedScore(float score) const { return score; }
};

}  // namespace lookout::scoring
