#include "cascade/stage.h"

#include <algorithm>
#include <stdexcept>

namespace lookout::cascade {

Stage::Stage(std::vector<Stump> stumps, float alpha) : stumps_(std::move(stumps)), alpha_(alpha) {
  if (stumps_.empty()) throw std::invalid_argument("Stage: a stage needs at least one stump");
}

Stage::Stage(std::vector<Split> splits, std::vector<Stump> leaves, float alpha)
    : stumps_(std::move(leaves)), splits_(std::move(splits)), alpha_(alpha) {
  if (splits_.empty()) throw std::invalid_argument("Stage: a stage needs at least one tree");
  if (stumps_.size() != 2 * splits_.size())
    throw std::invalid_argument("Stage: " + std::to_string(splits_.size()) + " trees need " +
                                std::to_string(2 * splits_.size()) + " leaf stumps, not " +
                                std::to_string(stumps_.size()));
}

float Stage::Score(const float* d) const {
  // Summed in weak-classifier order, in float, exactly as CascadeEvaluator does, so that
  // training, evaluation and detection agree to the bit.
  float r = 0.f;
  for (size_t j = 0; j < size(); ++j) {
    const Stump& s = Leaf(j, d);
    r += s.Eval(d[s.feature]);
  }
  return r;
}

float Stage::MaxOmega() const {
  float w = 0.f;
  if (!trees()) {
    for (const Stump& s : stumps_) w += s.PositiveValue();
    return w;
  }
  for (size_t j = 0; j < splits_.size(); ++j)
    w += std::max(stumps_[2 * j].PositiveValue(), stumps_[2 * j + 1].PositiveValue());
  return w;
}

void Stage::ScoreRange(double* lo, double* hi) const {
  const size_t step = trees() ? 2 : 1;
  for (size_t j = 0; j < stumps_.size(); j += step) {
    float l = std::min(stumps_[j].v1, stumps_[j].v2), h = std::max(stumps_[j].v1, stumps_[j].v2);
    if (step == 2) {
      l = std::min({l, stumps_[j + 1].v1, stumps_[j + 1].v2});
      h = std::max({h, stumps_[j + 1].v1, stumps_[j + 1].v2});
    }
    *lo += l;
    *hi += h;
  }
}

float Stage::Omega(const float* d) const {
  float w = 0.f;
  for (size_t j = 0; j < size(); ++j) {
    const Stump& s = Leaf(j, d);
    if (s.PositiveDecision(d[s.feature])) w += s.PositiveValue();
  }
  return w;
}

}  // namespace lookout::cascade
