#include "cascade/stage.h"

#include <stdexcept>

namespace lookout::cascade {

Stage::Stage(std::vector<Stump> stumps, float alpha) : stumps_(std::move(stumps)), alpha_(alpha) {
  if (stumps_.empty()) throw std::invalid_argument("Stage: a stage needs at least one stump");
}

float Stage::Score(const float* d) const {
  // Summed in stump order, in float, exactly as CascadeEvaluator does, so that training,
  // evaluation and detection agree to the bit.
  float r = 0.f;
  for (const Stump& s : stumps_) r += s.Eval(d[s.feature]);
  return r;
}

float Stage::MaxOmega() const {
  float w = 0.f;
  for (const Stump& s : stumps_) w += s.PositiveValue();
  return w;
}

float Stage::Omega(const float* d) const {
  float w = 0.f;
  for (const Stump& s : stumps_)
    if (s.PositiveDecision(d[s.feature])) w += s.PositiveValue();
  return w;
}

}  // namespace lookout::cascade
