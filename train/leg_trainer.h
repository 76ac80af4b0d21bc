// Training the person-likeness (leg) classifier of laser segments (detect/grid/
// leg_classifier.h) with the project's Gentle AdaBoost (StageBooster over the segment
// features as float rows).
//
// Samples, as leg_tracker's training bags label them (docs/GRID.md, "Leg classifier"):
//  - a labelled log (positive_N, static sensor, leg centroids inside a marked box): a
//    segment whose centroid lies within label_radius_m of a labelled leg of its scan is a
//    positive; one outside the labels' bounding box grown by box_margin_m is a negative;
//    the rest (inside the box, no label near) are left out (counted as ignored);
//  - a negative log (no people): every segment is a negative.
// The labels' frame is the ground truth's: the laser frame (segment.centroid_laser) or the
// global frame (segment.centroid).
//
// Thread safety: plain functions; TrainLegModel uses TBB inside the booster.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "datasets/laser_ground_truth.h"
#include "datasets/laser_log_reader.h"
#include "detect/grid/leg_classifier.h"
#include "detect/grid/leg_features.h"

namespace lookout::train {

struct LegTrainOptions {
  grid::LegSegmentOptions segments;
  double label_radius_m = 0.1;  // a segment this close to a labelled leg is a positive
  double box_margin_m = 0.3;    // the labels' box grown by this: inside it, unlabelled segments are left out
  int rounds = 100;             // stumps (Gentle AdaBoost rounds)

  void Validate() const;  // throws std::invalid_argument naming the field and value
};

struct LegSamples {
  std::vector<grid::LegFeatures> positives, negatives;
  int64_t ignored = 0;     // inside a labelled box but near no label
  int64_t scans = 0;       // scans read
  int64_t labels = 0;      // labelled legs in those scans
  int64_t labels_matched = 0;  // labels with a segment within label_radius_m

  void Append(const LegSamples& other);
};

// The samples of one labelled log (ground truth of leg centroids; see above).
LegSamples LabelledLogSamples(const datasets::LaserLog& log, const datasets::GroundTruth& truth,
                              const LegTrainOptions& options);
// Every segment of a log without people, as negatives.
LegSamples NegativeLogSamples(const datasets::LaserLog& log, const LegTrainOptions& options);

// Gentle AdaBoost over the samples: options.rounds stumps, decision threshold 0 (the sign).
// Requires positives and negatives. The provenance fields are left for the caller.
grid::LegModel TrainLegModel(const LegSamples& samples, const LegTrainOptions& options);

struct LegEvaluation {
  int64_t true_positives = 0, false_negatives = 0, true_negatives = 0, false_positives = 0;
  double accuracy = 0;      // (tp + tn) / all
  double hit_rate = 0;      // tp / positives
  double false_alarm = 0;   // fp / negatives
  double balanced_accuracy = 0;  // (hit rate + 1 - false alarm) / 2
  std::string Summary() const;   // one line
};
LegEvaluation EvaluateLegModel(const grid::LegModel& model, const LegSamples& samples);

// Leave-one-log-out: for each labelled log i, a model trained on the other labelled logs
// and `negatives` (logs without people, never evaluated on), evaluated on log i's samples.
struct LegHoldOut {
  grid::LegModel model;
  LegEvaluation evaluation;
};
std::vector<LegHoldOut> LeaveOneLogOut(const std::vector<LegSamples>& labelled, const LegSamples& negatives,
                                       const LegTrainOptions& options);

}  // namespace lookout::train
