// The Dalal-Triggs peer's trainer: a linear SVM on HOG windows (Dalal & Triggs, CVPR
// 2005, section 4: linear SVM, C = 0.01, one round of retraining on hard negatives).
//
// Solver: dual coordinate descent for the L1-loss (hinge) SVM of Hsieh, Chang, Lin,
// Keerthi, Sathiya (ICML 2008; the LIBLINEAR solver), without shrinking. The bias is a
// constant feature of value `bias_feature` (so it is lightly regularised, as in
// LIBLINEAR). Coordinates are visited in a permutation drawn each epoch from a generator
// seeded by `seed`: the same data and options give the same model, bit for bit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/progress.h"
#include "cascade/scoring/linear_window_scorer.h"
#include "datasets/list_file.h"
#include "datasets/window_sampler.h"

namespace lookout::train {

struct LinearSvmOptions {
  double c = 0.01;               // hinge-loss weight per sample (Dalal-Triggs: 0.01)
  double positive_weight = 1.0;  // C of positives = c * positive_weight
  double bias_feature = 1.0;     // value of the constant feature
  double tolerance = 1e-3;       // stop when max - min projected gradient < tolerance
  int max_epochs = 1000;
  uint64_t seed = 1;
  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

struct LinearSvmModel {
  std::vector<float> weights;
  float bias = 0;
  int epochs = 0;          // epochs run
  bool converged = false;  // tolerance reached before max_epochs
};

// Trains on rows x[i] (each `dims` floats) with labels y[i] in {-1, +1}.
// Requires x.size() == y.size() > 0 and both classes present (throws otherwise).
LinearSvmModel TrainLinearSvm(const std::vector<const float*>& x, const std::vector<int>& y,
                              int dims, const LinearSvmOptions& options);

// The whole Dalal-Triggs recipe on list files.
struct DalalTriggsOptions {
  hog::HogOptions hog;                         // lookout's default HOG
  datasets::CropOptions crops;                 // centred window; the crops are mirror pairs
  datasets::NegativeSampleOptions negatives;   // random negatives per image, seed
  int hard_per_image = 20;                     // hard negatives kept per image, at most
  int max_hard = 20000;                        // in all, the highest-scoring
  float hard_threshold = -1.f;                 // windows scoring above it are hard
  LinearSvmOptions svm;
  std::string name = "dt-svm";
  void Validate() const;
};

struct DalalTriggsResult {
  scoring::LinearWindowScorer scorer;
  int64_t positives = 0, random_negatives = 0, hard_negatives = 0;
  int64_t negative_windows_scanned = 0;     // windows searched for hard negatives
  int64_t hard_candidates = 0;              // windows scoring above hard_threshold
  LinearSvmModel first, second;             // the two trainings
  std::vector<std::string> skipped;         // images not read
  double seconds = 0;
};

DalalTriggsResult TrainDalalTriggs(const std::vector<datasets::ListEntry>& positives,
                                   const std::vector<datasets::ListEntry>& negatives,
                                   const DalalTriggsOptions& options,
                                   const ProgressCallback& progress = {});

}  // namespace lookout::train
