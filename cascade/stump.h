// Stump: the weak classifier of the cascade (SPEC §4), a regression stump on one HOG
// feature of the detection window:
//   h(x) = v1 if x[feature] <= threshold, else v2.
// Fitted by weighted least squares in Gentle AdaBoost (train/stump_learner.h).
// A plain value; freely copyable and thread-safe.
#pragma once

namespace lookout::cascade {

struct Stump {
  int feature = 0;         // index into the window descriptor, 0 <= feature < 3780 (default HOG)
  float threshold = 0.f;   // theta
  float v1 = 0.f;          // output when x[feature] <= threshold
  float v2 = 0.f;          // output when x[feature] >  threshold

  float Eval(float x) const { return x <= threshold ? v1 : v2; }

  // Whether the stump's decision for `x` is the positive one: the branch with the larger
  // output (SPEC §4 names it v2; a Gentle-AdaBoost stump may have either branch larger).
  bool PositiveDecision(float x) const { return (x <= threshold) == (v1 > v2); }
  // The positive-decision value used by the weighted cascade (Eq. 7-8): the larger output,
  // clipped at 0 so that a positive decision never lowers the confidence.
  float PositiveValue() const {
    const float p = v1 > v2 ? v1 : v2;
    return p > 0.f ? p : 0.f;
  }

  bool operator==(const Stump&) const = default;
};

}  // namespace lookout::cascade
