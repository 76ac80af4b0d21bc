// StageBooster: Gentle AdaBoost for one stage (SPEC §4, 3.2.2) on fixed samples
// (positives first, then negatives). Each AddWeak() fits the least-squares stump under the
// current weights (StumpLearner), adds its responses to the samples' scores (in float, in
// stump order: exactly Stage::Score), updates w_i <- w_i exp(-y_i h(x_i)) and normalises the
// weights to sum 1; then sets the stage threshold alpha from the sorted positive scores so
// that at least ceil(d * n_pos) positives pass (score >= alpha), and measures the
// false-alarm rate on the negatives. Each class starts with half the total weight.
// With tree_depth 2 each weak classifier is a depth-2 tree (cascade/stage.h): the root is
// the least-squares stump's split, and each side gets its own least-squares stump fitted on
// that side's samples alone (the other side's weights set to 0), Dollár's boosted trees.
// Not thread-safe; uses TBB inside AddWeak.
#pragma once

#include <cstdint>
#include <vector>

#include "cascade/stage.h"
#include "train/stump_learner.h"

namespace lookout::train {

class StageBooster {
 public:
  // `samples`: num_positives positive rows, then negatives; rows of `dims` floats that
  // must outlive the booster. Requires at least one sample of each class.
  // tree_depth is 1 (stumps) or 2 (throws std::invalid_argument otherwise).
  StageBooster(const std::vector<const float*>& samples, int num_positives, int dims,
               double min_hit_rate, int tree_depth = 1);

  // Adds one weak classifier (a stump, or a tree: one split and two leaf stumps).
  void AddWeak();

  // The stumps (depth 1) or the trees' leaf stumps, two per tree (depth 2).
  const std::vector<cascade::Stump>& stumps() const { return stumps_; }
  const std::vector<cascade::Split>& splits() const { return splits_; }
  // The number of weak classifiers added.
  size_t size() const { return depth_ == 2 ? splits_.size() : stumps_.size(); }
  float alpha() const { return alpha_; }
  double false_alarm() const { return false_alarm_; }
  double hit_rate() const { return hit_rate_; }
  const std::vector<double>& weights() const { return w_; }
  const std::vector<float>& scores() const { return score_; }
  cascade::Stage MakeStage() const {
    return depth_ == 2 ? cascade::Stage(splits_, stumps_, alpha_) : cascade::Stage(stumps_, alpha_);
  }

 private:
  StumpLearner learner_;
  size_t np_, nn_;
  double d_;
  std::vector<int8_t> y_;
  std::vector<double> w_;
  int depth_ = 1;
  std::vector<float> score_, h_, h2_;
  std::vector<double> wside_;
  std::vector<cascade::Stump> stumps_;
  std::vector<cascade::Split> splits_;
  float alpha_ = 0.f;
  double false_alarm_ = 1.0, hit_rate_ = 1.0;
};

// The stage threshold: the largest alpha that keeps at least ceil(d * n) of the scores
// (score >= alpha passes). Requires a non-empty `scores`.
float StageThreshold(std::vector<float> scores, double min_hit_rate);

}  // namespace lookout::train
