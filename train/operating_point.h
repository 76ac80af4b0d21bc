// Operating point of a weighted cascade (beyond the paper): the score floor at which it
// reports, on a set of negative images, no more windows than the classical rule it came
// from accepts. A weighted cascade whose betas keep SPEC's target hit rate ranks windows
// better than the classical rule but accepts many more (docs/TRAINING.md); with this floor
// it reports as few as the classical rule by default, with the ranking unchanged.
//
// Windows: every cell-aligned window of each image's pyramid (scale 1, then divided by
// `scale_step` while a window fits: the pyramid of train::MeasureRejection). Scores: the
// weighted rule's signed stage-ordered score (CascadeEvaluator, WeightedScore::
// kSignedConfidence). Deterministic; parallel over images (TBB); thread-safe.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "cascade/classical_cascade.h"
#include "cascade/weighted_cascade.h"

namespace lookout::train {

struct OperatingPoint {
  int64_t windows = 0;
  int64_t classical_accepted = 0;   // windows the classical rule accepts
  int64_t weighted_accepted = 0;    // windows the weighted rule accepts
  int64_t reported = 0;             // windows scoring >= min_score (<= classical_accepted
                                    // unless the weighted rule accepts fewer)
  float min_score = 0.f;            // in [L - 0.5, L]
  std::string Summary() const;      // one line for the provenance
};

// The lowest floor with reported <= classical_accepted: just above the weighted scores'
// (classical_accepted + 1)-th largest, or L - 0.5 (every accepted window) when the weighted
// rule accepts no more than the classical one. Requires weighted.classical() to hold
// `classical`'s stages, >= 1 image and scale_step > 1 (throws std::invalid_argument).
OperatingPoint ChooseOperatingPoint(const cascade::ClassicalCascade& classical,
                                    const cascade::WeightedCascade& weighted,
                                    const std::vector<cv::Mat>& images, double scale_step = 1.25);

}  // namespace lookout::train
