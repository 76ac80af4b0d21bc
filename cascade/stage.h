// Stage: one strong classifier of the cascade (SPEC §4, Eq. 5): the score of a window is
// the sum of its weak classifiers' responses, r = sum_j h_j(x), and the window passes the
// stage when r >= alpha. An immutable value; thread-safe.
//
// A weak classifier is either a stump (the paper's, depth 1) or, beyond the paper, a
// depth-2 tree (Dollár's boosted trees): a root split on one feature chooses one of two
// stumps, h(x) = x[split.feature] <= split.threshold ? low(x) : high(x). A stage holds one
// kind only. For trees stumps() holds the two leaf stumps of tree j at 2j (low side) and
// 2j + 1 (high side).
//
// Weighted rule (Eq. 7-8) with trees: the tree's positive decision and value are those of
// the stump its split chooses; its share of omega_max is the larger of its two stumps'
// positive values, so C stays in [0, 1]. For stumps both reduce to the paper's.
#pragma once

#include <cstddef>
#include <vector>

#include "cascade/stump.h"

namespace lookout::cascade {

// The root split of a depth-2 tree.
struct Split {
  int feature = 0;
  float threshold = 0.f;
  bool Low(float x) const { return x <= threshold; }
  bool operator==(const Split&) const = default;
};

class Stage {
 public:
  Stage() = default;
  // A stage of stumps. Requires at least one stump (throws std::invalid_argument otherwise).
  Stage(std::vector<Stump> stumps, float alpha);
  // A stage of depth-2 trees: splits[j] chooses leaves[2j] (low) or leaves[2j + 1] (high).
  // Requires at least one split and leaves.size() == 2 * splits.size() (throws otherwise).
  Stage(std::vector<Split> splits, std::vector<Stump> leaves, float alpha);

  // The stumps (depth 1) or the trees' leaf stumps (depth 2, two per tree).
  const std::vector<Stump>& stumps() const { return stumps_; }
  // The trees' root splits; empty for a stage of stumps.
  const std::vector<Split>& splits() const { return splits_; }
  bool trees() const { return !splits_.empty(); }
  float alpha() const { return alpha_; }
  // The number of weak classifiers (stumps or trees).
  size_t size() const { return trees() ? splits_.size() : stumps_.size(); }

  // The stump that weak classifier j applies to a descriptor: the stump itself, or the
  // leaf its tree's split chooses.
  const Stump& Leaf(size_t j, const float* descriptor) const {
    if (splits_.empty()) return stumps_[j];
    return stumps_[2 * j + (splits_[j].Low(descriptor[splits_[j].feature]) ? 0 : 1)];
  }

  // Score of a descriptor (all features of the window, index = feature).
  float Score(const float* descriptor) const;
  bool Passes(const float* descriptor) const { return Score(descriptor) >= alpha_; }

  // Adds to *lo and *hi the smallest and largest score the stage can give: each weak
  // classifier's smallest and largest output (over both leaves of a tree), summed in order
  // in double. The signed score's range (CascadeEvaluator) and the verifier's bounds.
  void ScoreRange(double* lo, double* hi) const;

  // Sum of the weak classifiers' positive-decision values (one stage's share of omega_max,
  // Eq. 7).
  float MaxOmega() const;
  // omega_i of Eq. 8: the sum of the positive-decision values of the weak classifiers that
  // gave the positive decision for this descriptor.
  float Omega(const float* descriptor) const;

  bool operator==(const Stage&) const = default;

 private:
  std::vector<Stump> stumps_;
  std::vector<Split> splits_;
  float alpha_ = 0.f;
};

}  // namespace lookout::cascade
