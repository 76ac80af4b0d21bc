#include "train/stage_booster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lookout::train {

float StageThreshold(std::vector<float> scores, double d) {
  if (scores.empty()) throw std::invalid_argument("StageThreshold: no scores");
  const size_t n = scores.size();
  // Keep at least ceil(d n) scores; the epsilon stops 0.999 * 1000 rounding up to 1000.
  size_t keep = static_cast<size_t>(std::ceil(d * double(n) - 1e-9));
  keep = std::clamp<size_t>(keep, 1, n);
  std::nth_element(scores.begin(), scores.begin() + (n - keep), scores.end());
  return scores[n - keep];
}

StageBooster::StageBooster(const std::vector<const float*>& samples, int num_positives, int dims,
                           double min_hit_rate, int tree_depth)
    : learner_(samples, dims), np_(num_positives), nn_(samples.size() - num_positives),
      d_(min_hit_rate), depth_(tree_depth) {
  if (tree_depth != 1 && tree_depth != 2)
    throw std::invalid_argument("StageBooster: tree depth " + std::to_string(tree_depth) +
                                " (1 or 2 expected)");
  if (num_positives <= 0 || np_ >= samples.size())
    throw std::invalid_argument("StageBooster: needs positives and negatives");
  const size_t n = samples.size();
  y_.resize(n);
  w_.resize(n);
  score_.assign(n, 0.f);
  // Half the weight to each class, so the imbalance of the counts does not bias the first
  // stumps.
  for (size_t i = 0; i < n; ++i) {
    y_[i] = i < np_ ? 1 : -1;
    w_[i] = i < np_ ? 0.5 / double(np_) : 0.5 / double(nn_);
  }
}

void StageBooster::AddWeak() {
  const cascade::Stump s = learner_.FindBest(w_, y_);
  learner_.Eval(s, &h_);
  const size_t n = w_.size();
  if (depth_ == 2) {
    // The root split is the stump's; each side's leaf is fitted on that side alone. h_ holds
    // v1 on the low side and v2 on the high side; a stump with no split (v1 == v2) sends
    // every sample low.
    std::vector<uint8_t> low(n);
    for (size_t i = 0; i < n; ++i) low[i] = s.v1 == s.v2 || h_[i] == s.v1;
    cascade::Stump leaf[2];
    for (int side = 0; side < 2; ++side) {
      wside_.assign(n, 0.0);
      for (size_t i = 0; i < n; ++i)
        if (low[i] == (side == 0)) wside_[i] = w_[i];
      leaf[side] = learner_.FindBest(wside_, y_);
    }
    learner_.Eval(leaf[0], &h_);
    learner_.Eval(leaf[1], &h2_);
    for (size_t i = 0; i < n; ++i)
      if (!low[i]) h_[i] = h2_[i];
    splits_.push_back({s.feature, s.threshold});
    stumps_.push_back(leaf[0]);
    stumps_.push_back(leaf[1]);
  } else {
    stumps_.push_back(s);
  }
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    score_[i] += h_[i];
    w_[i] *= std::exp(-double(y_[i]) * double(h_[i]));
    sum += w_[i];
  }
  for (double& wi : w_) wi /= sum;
  alpha_ = StageThreshold({score_.begin(), score_.begin() + np_}, d_);
  size_t fa = 0, hits = 0;
  for (size_t i = 0; i < np_; ++i) hits += score_[i] >= alpha_;
  for (size_t i = np_; i < n; ++i) fa += score_[i] >= alpha_;
  hit_rate_ = double(hits) / double(np_);
  false_alarm_ = double(fa) / double(nn_);
}

}  // namespace lookout::train
