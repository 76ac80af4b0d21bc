// ColourVerifier: the colour verification stage of a weighted cascade (beyond the paper;
// docs/EVALUATION.md, session 14). One boosted stage over a window's HOG (from the grid
// it was scored on) and its cells' L*u*v* colours (hogcore/window_channels.h), learned on
// the windows the cascade accepts on negative photographs (`lookout train-verifier`). It
// never rejects: it re-ranks the windows the cascade accepted, its sum counting as one more
// stage of the signed sum the weighted rule ranks by (cascade/cascade_evaluator.h), so no
// weight is tuned.
// An immutable value; thread-safe.
#pragma once

#include "cascade/stage.h"
#include "hogcore/hog_options.h"

namespace lookout::cascade {

class ColourVerifier {
 public:
  ColourVerifier() = default;
  // Requires every feature of `stage` (splits and stumps) below
  // hog::WindowChannelsDescriptorSize(hog) and a valid `hog` (throws std::invalid_argument).
  ColourVerifier(const hog::HogOptions& hog, Stage stage);

  const hog::HogOptions& hog() const { return hog_; }
  const Stage& stage() const { return stage_; }
  int descriptor_size() const;

  // The stage's sum for a descriptor of descriptor_size() values.
  float Sum(const float* descriptor) const { return stage_.Score(descriptor); }
  // Bounds of Sum over every descriptor: the weak classifiers' smallest and largest leaf
  // outputs, summed.
  float min_sum() const { return min_sum_; }
  float max_sum() const { return max_sum_; }

  bool operator==(const ColourVerifier&) const = default;

 private:
  hog::HogOptions hog_;
  Stage stage_;
  float min_sum_ = 0.f, max_sum_ = 0.f;
};

}  // namespace lookout::cascade
