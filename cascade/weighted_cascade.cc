#include "cascade/weighted_cascade.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace lookout::cascade {

float WeightedCascade::OmegaMax(const std::vector<Stage>& stages) {
  float w = 0.f;
  for (const Stage& s : stages) w += s.MaxOmega();
  return w;
}

WeightedCascade::WeightedCascade(ClassicalCascade classical, std::vector<float> beta)
    : classical_(std::move(classical)), beta_(std::move(beta)) {
  if (classical_.num_stages() == 0)
    throw std::invalid_argument("WeightedCascade: the cascade has no stage");
  if (beta_.size() != classical_.num_stages())
    throw std::invalid_argument("WeightedCascade: " + std::to_string(beta_.size()) +
                                " betas for " + std::to_string(classical_.num_stages()) +
                                " stages");
  for (size_t l = 0; l < beta_.size(); ++l)
    if (!std::isfinite(beta_[l]))
      throw std::invalid_argument("WeightedCascade: beta of stage " + std::to_string(l) +
                                  " is not finite");
  omega_max_ = OmegaMax(classical_.stages());
  if (!(omega_max_ > 0.f) || !std::isfinite(omega_max_))
    throw std::invalid_argument("WeightedCascade: omega_max must be positive and finite");
}

WeightedCascade WeightedCascade::WithProvenance(Provenance p) const {
  WeightedCascade w = *this;
  w.classical_ = classical_.WithProvenance(std::move(p));
  return w;
}

WeightedCascade WeightedCascade::WithOperatingMinScore(float min_score) const {
  const float L = static_cast<float>(num_stages());
  if (!std::isfinite(min_score) || min_score < L - 0.5f || min_score > L)
    throw std::invalid_argument("WeightedCascade: operating min score " + std::to_string(min_score) +
                                " outside the accepted windows' range [" +
                                std::to_string(L - 0.5f) + ", " + std::to_string(L) + "]");
  WeightedCascade w = *this;
  w.operating_min_score_ = min_score;
  return w;
}

WeightedCascade WeightedCascade::WithVerifier(ColourVerifier verifier) const {
  if (!(verifier.hog() == hog()))
    throw std::invalid_argument("WeightedCascade: the verifier's HOG options differ from the model's");
  WeightedCascade w = *this;
  w.verifier_ = std::move(verifier);
  w.operating_min_score_.reset();
  return w;
}

void WeightedCascade::Confidences(const float* d, std::vector<float>* c) const {
  c->resize(num_stages());
  float sum = 0.f;
  // Same operation order as CascadeEvaluator: omega summed per stage, then accumulated,
  // then divided, so calibration and detection see identical confidences.
  const float inv = 1.f / omega_max_;
  for (size_t l = 0; l < num_stages(); ++l) {
    sum += stages()[l].Omega(d);
    (*c)[l] = sum * inv;
  }
}

float WeightedCascade::SignedConfidence(const float* d) const {
  float sum = 0.f;
  for (const Stage& s : stages()) sum += s.Score(d);
  return sum / omega_max_;
}

size_t WeightedCascade::StagesPassed(const float* d) const {
  float sum = 0.f;
  const float inv = 1.f / omega_max_;
  for (size_t l = 0; l < num_stages(); ++l) {
    sum += stages()[l].Omega(d);
    if (sum * inv < beta_[l]) return l;
  }
  return num_stages();
}

}  // namespace lookout::cascade
