// Checkpoint: the state of a training run after its last finished stage, written
// atomically to <output>/checkpoint.json after every stage (the stages themselves are in
// <output>/cascade.lkm, written just before). Training is deterministic given the data,
// the options and the stages so far, so this is all a resume needs; a run killed at any
// point loses at most the stage in progress.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "train/stage_stats.h"

namespace lookout::train {

struct Checkpoint {
  std::string options;           // TrainOptions::Canonical()
  uint64_t options_hash = 0;
  uint64_t data_hash = 0;        // TrainingData::hash
  int stages_done = 0;
  double expected_acceptance = 1.0;  // product of the stages' false-alarm rates
  std::vector<StageStats> stats;
  bool finished = false;
  std::string stop_message;      // why training ended (when finished)

  static std::filesystem::path PathIn(const std::filesystem::path& dir) {
    return dir / "checkpoint.json";
  }
  void Save(const std::filesystem::path& dir) const;
  // Throws std::runtime_error naming the file and what is wrong.
  static Checkpoint Load(const std::filesystem::path& dir);
};

}  // namespace lookout::train
