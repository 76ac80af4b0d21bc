// Beta calibration: converts a trained classical cascade into the weighted cascade of
// SPEC §4 (Eq. 6-8) by choosing the per-stage thresholds beta_l on a set of positive
// windows so that the whole weighted cascade keeps a target hit rate H on that set.
//
// Rule: direct backward pruning (Zhang & Viola 2007). The last threshold beta_L is the
// confidence C_L of the positive at rank ceil(H * n) from the top, so the final hit rate
// is H (ties keep more); each earlier beta_l is the lowest C_l among the positives that
// beta_L keeps, so no kept positive is rejected early and every stage rejects as many
// windows as it can without losing one. The achieved hit rate is measured and reported.
// Default target: the classical cascade's own hit rate on the same positives.
#pragma once

#include <vector>

#include "cascade/classical_cascade.h"
#include "cascade/weighted_cascade.h"

namespace lookout::train {

struct BetaCalibration {
  int positives = 0;
  double classical_hit_rate = 0;    // share of the positives the classical rule accepts
  double target_hit_rate = 0;
  double achieved_hit_rate = 0;     // share the weighted rule accepts
  std::vector<float> beta;
  std::vector<int> rejected;        // positives rejected at each stage (weighted rule)
  std::string Summary() const;      // one line for the provenance
};

// `positives`: count rows of DescriptorSize() floats. target_hit_rate in (0, 1], or <= 0
// for the classical cascade's measured hit rate. Requires >= 1 stage and >= 1 positive
// (throws std::invalid_argument).
cascade::WeightedCascade CalibrateWeightedCascade(const cascade::ClassicalCascade& classical,
                                                  const float* positives, int count,
                                                  double target_hit_rate,
                                                  BetaCalibration* report);

}  // namespace lookout::train
