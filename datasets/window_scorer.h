// WindowScorer: the one interface through which evaluation (and negative mining) sees a
// window classifier — the cascade models, the linear-SVM peers. A scorer reads HOG
// features from a dense grid computed with its own options (Hog()).
#pragma once

#include <string>
#include <vector>

#include "hogcore/hog_grid.h"
#include "hogcore/hog_options.h"

namespace lookout::datasets {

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
};

}  // namespace lookout::datasets
