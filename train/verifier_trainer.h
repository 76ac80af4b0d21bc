// TrainVerifier: learns a weighted cascade's colour verification stage
// (cascade/colour_verifier.h; beyond the paper, docs/TRAINING.md "Session 14").
//
// Negatives are the hard cases the cascade leaves: every window it accepts on negative
// photographs, over a pyramid scanned as the image-level evaluation scans (from scale 1,
// `scale_step`, INTER_AREA when shrinking), at most `max_negatives` of them drawn at random
// (seeded). Positives are the crops' windows (centred, the INRIA H96 layout, on the crop's
// grid as the window evaluation scores them). Each window is described by its HOG from the
// grid it was scored on and its cells' colours (hogcore/window_channels.h), and one
// Gentle-AdaBoost stage of `weak` weak classifiers is boosted on them (StageBooster:
// depth-2 trees by default).
//
// Operating point: when the model has one, every `operating_every`-th negative photograph
// (list order, from the last of each group) is kept out of the mining, and the new floor is
// set on those photographs so that the verified model reports as many of their windows as
// the unverified one did (the pyramid of train::ChooseOperatingPoint, step 1.25). Without a
// held-out photograph (operating_every 0) the verified model has no operating point.
// Deterministic for a seed; parallel over photographs (TBB). Not thread-safe to share the
// progress callback.
#pragma once

#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "cascade/weighted_cascade.h"
#include "common/progress.h"

namespace lookout::train {

struct VerifierTrainOptions {
  int weak = 400;             // weak classifiers of the stage, in [1, 10000] (400: val, docs/TRAINING.md)
  int tree_depth = 2;         // 1 (stumps) or 2
  int max_negatives = 40000;  // >= 1
  double scale_step = 1.05;   // mining pyramid, in (1, 4]
  int operating_every = 5;    // 0 (none) or >= 2
  uint64_t seed = 1;
  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

struct VerifierTrainResult {
  cascade::WeightedCascade model;     // the input model with its verifier
  int positives = 0;
  int mining_images = 0, operating_images = 0;
  int64_t negatives_accepted = 0;     // windows the cascade accepted on the mining photographs
  int negatives_used = 0;             // of them, described and learned from
  double false_alarm = 0;             // the stage's share of negatives scoring >= its alpha
  int hog_leaves = 0, channel_leaves = 0;  // leaf stumps on HOG and on the colour cells
  bool has_operating_point = false;
  int64_t operating_reported = 0;     // windows reported on the held-out photographs (both models)
  float operating_min_score = 0.f;
  std::string Summary() const;        // a paragraph for the provenance notes
};

// `positives`: crops holding the model's window centred (8-bit, grey or BGR); `negatives`:
// photographs without people, in list order. Requires a model without a verifier, at least
// one positive and two negative photographs (throws std::invalid_argument), and a negative
// window accepted by the cascade (std::runtime_error: nothing to learn from).
VerifierTrainResult TrainVerifier(const cascade::WeightedCascade& model,
                                  const std::vector<cv::Mat>& positives,
                                  const std::vector<cv::Mat>& negatives,
                                  const VerifierTrainOptions& options,
                                  const ProgressCallback& progress = {});

}  // namespace lookout::train
