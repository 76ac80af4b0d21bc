// StumpLearner: the weak learner of Gentle AdaBoost (SPEC §4): over presorted feature
// columns, the regression stump h(x) = v1 if x_f <= theta else v2 minimising the weighted
// squared error sum_i w_i (y_i - h(x_i))^2, searched over every feature and every split
// between distinct values. For a split with left sums W_L = sum w, S_L = sum w y (right
// likewise), the best outputs are v1 = S_L / W_L, v2 = S_R / W_R and the error is
// sum w - (S_L^2 / W_L + S_R^2 / W_R), so the search maximises the bracket.
//
// The columns are sorted once per stage (the samples are fixed while a stage is boosted).
// FindBest runs over features in parallel (TBB), each feature's scan sequential, and picks
// the best feature serially (ties: lowest index), so the result does not depend on the
// number of threads. Not thread-safe to mutate; FindBest is const.
#pragma once

#include <cstdint>
#include <vector>

#include "cascade/stump.h"

namespace lookout::train {

class StumpLearner {
 public:
  // `samples`: n rows of `dims` floats (row-major). Sorts every column (parallel).
  StumpLearner(const std::vector<const float*>& samples, int dims);

  int num_samples() const { return n_; }
  int dims() const { return dims_; }

  // Best stump for weights w_i > 0 and labels y_i in {-1, +1} (both of size n).
  // Returns a stump with v1 == v2 == weighted mean of y when no feature has two distinct values.
  cascade::Stump FindBest(const std::vector<double>& w, const std::vector<int8_t>& y) const;

  // h(x_i) of `stump` for every sample i (read from the sorted column).
  void Eval(const cascade::Stump& stump, std::vector<float>* h) const;

 private:
  int n_ = 0, dims_ = 0;
  std::vector<float> sorted_;     // dims x n: column f sorted ascending
  std::vector<uint32_t> order_;   // dims x n: the sample index of each sorted value
};

}  // namespace lookout::train
