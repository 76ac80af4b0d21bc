// TrainCascade: the stage loop of SPEC §4 (3.2.2). For stage k: the positives the stages
// so far keep, and num_negatives windows the stages so far accept (NegativeMiner); Gentle
// AdaBoost adds stumps (StumpLearner) until the stage threshold alpha, set from the sorted
// positive scores to keep min_hit_rate, leaves a false-alarm rate <= max_false_alarm on the
// stage's negatives (or max_weak_per_stage is reached). After every stage the model
// (<output>/cascade.lkm), the table (<output>/stages.csv) and the checkpoint
// (<output>/checkpoint.json) are written atomically.
//
// Stops early, with the stages so far saved and a message saying what happened and what to
// do, when the negative images cannot supply num_negatives accepted windows, or when the
// acceptance ratio falls below min_acceptance_ratio.
//
// Deterministic: the same data, options and seed give the same cascade whatever the thread
// count, and a resumed run gives the same cascade as an uninterrupted one (tested).
// Reports progress through `progress`, and each finished stage through `on_stage`; never
// prints. Uses options.threads TBB threads (0: all).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cascade/classical_cascade.h"
#include "common/progress.h"
#include "train/stage_stats.h"
#include "train/train_options.h"
#include "train/training_data.h"

namespace lookout::train {

enum class StopReason { kCompleted, kNegativesExhausted, kAcceptanceBelowBound };

struct TrainResult {
  cascade::ClassicalCascade cascade;
  std::vector<StageStats> stages;   // every stage of the cascade, resumed ones included
  StopReason stop = StopReason::kCompleted;
  std::string message;              // one paragraph: how training ended
  int resumed_stages = 0;           // stages taken from the checkpoint
  double seconds = 0;               // wall time of this run (not of resumed stages)
  std::filesystem::path model_path;
};

struct TrainCallbacks {
  ProgressCallback progress;
  std::function<void(const StageStats&)> on_stage;
};

// Requires options.output_dir. With resume = false, refuses an output folder that already
// holds a checkpoint; with resume = true, continues from it and refuses when its options or
// data differ (std::runtime_error naming what differs).
TrainResult TrainCascade(const TrainOptions& options, const TrainingData& data, bool resume,
                         const TrainCallbacks& callbacks = {});

}  // namespace lookout::train
