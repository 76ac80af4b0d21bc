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
                           double min_hit_rate)
    : learner_(samples, dims), np_(num_positives), nn_(samples.size() - num_positives),
      d_(min_hit_rate) {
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

const cascade::Stump& StageBooster::AddWeak() {
  const cascade::Stump s = learner_.FindBest(w_, y_);
  learner_.Eval(s, &h_);
  const size_t n = w_.size();
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    score_[i] += h_[i];
    w_[i] *= std::exp(-double(y_[i]) * double(h_[i]));
    sum += w_[i];
  }
  for (double& wi : w_) wi /= sum;
  stumps_.push_back(s);
  alpha_ = StageThreshold({score_.begin(), score_.begin() + np_}, d_);
  size_t fa = 0, hits = 0;
  for (size_t i = 0; i < np_; ++i) hits += score_[i] >= alpha_;
  for (size_t i = np_; i < n; ++i) fa += score_[i] >= alpha_;
  hit_rate_ = double(hits) / double(np_);
  false_alarm_ = double(fa) / double(nn_);
  return stumps_.back();
}

}  // namespace lookout::train
