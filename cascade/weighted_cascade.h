// WeightedCascade: the paper's weighted form of a trained cascade (SPEC §4, Eq. 6-8).
//   omega_max = sum over every stump of every stage of its positive-decision value (Eq. 7)
//   omega_i   = sum of the positive-decision values of stage i's stumps that gave the
//               positive decision for the window (Eq. 8)
//   C_l       = (1 / omega_max) * sum_{i<=l} omega_i (Eq. 6), in [0, 1], non-decreasing in l
// A window is rejected at the first stage l with C_l < beta_l; the final C is its score.
// The positive-decision value of a stump is its larger output clipped at 0
// (Stump::PositiveValue; SPEC names it v2). The stages' alphas are kept but unused by
// this rule. The betas come from calibration on positives (train/beta_calibration.h).
// An immutable value; thread-safe.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "cascade/classical_cascade.h"
#include "cascade/colour_verifier.h"

namespace lookout::cascade {

class WeightedCascade {
 public:
  WeightedCascade() = default;
  // Computes omega_max from the stages. Requires beta.size() == classical.num_stages(),
  // at least one stage, omega_max > 0 and finite betas (throws std::invalid_argument).
  WeightedCascade(ClassicalCascade classical, std::vector<float> beta);

  const ClassicalCascade& classical() const { return classical_; }
  const hog::HogOptions& hog() const { return classical_.hog(); }
  const std::vector<Stage>& stages() const { return classical_.stages(); }
  const std::vector<float>& beta() const { return beta_; }
  float omega_max() const { return omega_max_; }
  size_t num_stages() const { return classical_.num_stages(); }
  const Provenance& provenance() const { return classical_.provenance(); }
  WeightedCascade WithProvenance(Provenance p) const;

  // omega_max of Eq. 7 for a set of stages (summed in stage and stump order, in float).
  static float OmegaMax(const std::vector<Stage>& stages);

  // Writes C_1..C_L of a descriptor (no early rejection) into `confidences`.
  void Confidences(const float* descriptor, std::vector<float>* confidences) const;
  // The signed confidence S = (1 / omega_max) * sum_l r_l: Eq. 6 with every stump's output
  // (rejection outputs v1 included), the score CascadeEvaluator ranks accepted windows by
  // with WeightedScore::kSignedConfidence. Stage sums in stage order, in float.
  float SignedConfidence(const float* descriptor) const;
  // Number of stages passed under the weighted rule (num_stages() when accepted).
  size_t StagesPassed(const float* descriptor) const;

  // The model's operating point (beyond the paper): the lowest score, on CascadeEvaluator's
  // signed stage-ordered scale ([L - 0.5, L] for accepted windows), at which a detector
  // reports a window by default; unset: every accepted window. It changes which windows are
  // reported, never a decision or a ranking: a model whose betas keep many windows (SPEC's
  // target hit rate) can rank well and still report few (`lookout convert
  // --operating-neg-list`, train/operating_point.h).
  const std::optional<float>& operating_min_score() const { return operating_min_score_; }
  // Requires a finite score in [L - 0.5, L] (throws std::invalid_argument otherwise).
  WeightedCascade WithOperatingMinScore(float min_score) const;

  // The colour verification stage (cascade/colour_verifier.h), when the model has one: it
  // re-ranks accepted windows with their colours (scoring::CascadeWindowScorer::Verify);
  // decisions are the cascade's. Requires verifier.hog() == hog() (throws
  // std::invalid_argument). Attaching one clears the operating point, which was chosen on
  // the unverified scores (`lookout train-verifier` chooses it again).
  const std::optional<ColourVerifier>& verifier() const { return verifier_; }
  WeightedCascade WithVerifier(ColourVerifier verifier) const;

  bool SameClassifier(const WeightedCascade& o) const {
    return classical_.SameClassifier(o.classical_) && beta_ == o.beta_ &&
           omega_max_ == o.omega_max_ && verifier_ == o.verifier_;
  }
  bool operator==(const WeightedCascade&) const = default;

 private:
  ClassicalCascade classical_;
  std::vector<float> beta_;
  float omega_max_ = 0.f;
  std::optional<float> operating_min_score_;
  std::optional<ColourVerifier> verifier_;
};

}  // namespace lookout::cascade
