// CascadeWindowScorer: a cascade (classical or weighted rule) as a WindowScorer, for the
// detector, evaluation (DET curves, FPPW) and mining. Scores are CascadeEvaluator's
// stage-ordered scores (cascade/cascade_evaluator.h): a window rejected at stage e scores
// in [e, e + 0.5), an accepted one in [L - 0.5, L), so rejected windows stay ordered by how
// far they got and by their margin there; DecisionThreshold() = L - 0.5.
// A weighted model with a colour verification stage verifies (WindowScorer::Verify) under
// the signed score: an accepted window's final score is the signed sum with the verifier's
// sum as one more stage, mapped affinely onto [L - 0.5, L] over the larger range
//   final = L - 0.5 + 0.5 * ((R - R_min) + (v - v_min)) / ((R_max - R_min) + (v_max - v_min))
// (R the cascade's signed sum, v the verifier's), so the ranking is that of R + v.
// Immutable; ScoreWindows and Verify are const and thread-safe.
#pragma once

#include <optional>
#include <string>

#include "cascade/cascade_evaluator.h"
#include "cascade/scoring/window_scorer.h"

namespace lookout::scoring {

class CascadeWindowScorer : public WindowScorer {
 public:
  CascadeWindowScorer(const cascade::ClassicalCascade& cascade, std::string name);
  // `score`: how the weighted rule ranks the windows it accepts (decisions do not change).
  CascadeWindowScorer(const cascade::WeightedCascade& cascade, std::string name,
                      cascade::WeightedScore score = cascade::WeightedScore::kSignedConfidence);

  std::string Name() const override { return name_; }
  const hog::HogOptions& Hog() const override { return evaluator_.hog(); }
  void ScoreWindows(const hog::HogGrid& grid, std::vector<float>* scores) const override;
  float DecisionThreshold() const override { return evaluator_.DecisionThreshold(); }
  // The weighted model's operating point, for the signed score it was chosen on; the
  // decision threshold otherwise.
  float DefaultMinScore() const override { return default_min_score_; }

  const cascade::CascadeEvaluator* Cascade() const override { return &evaluator_; }

  bool Verifies() const override { return verifier_.has_value(); }
  void Verify(const hog::HogGrid& grid, std::span<const cv::Point> cells,
              const hog::WindowColour& colour, std::span<const cv::Rect2d> windows,
              std::span<float> scores) const override;
  float MaxVerifiedScore(float score) const override;
  // The final score of an accepted window of grid score `score` and verifier sum `sum`.
  float VerifiedScore(float score, float sum) const;
  const cascade::CascadeEvaluator& evaluator() const { return evaluator_; }

 private:
  cascade::CascadeEvaluator evaluator_;
  std::string name_;
  float default_min_score_;
  std::optional<cascade::ColourVerifier> verifier_;  // only under the signed score
};

}  // namespace lookout::scoring
