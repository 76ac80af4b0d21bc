// Turns a cascade model file into a datasets::WindowScorer (the weighted rule when the file
// holds a weighted cascade, the classical rule otherwise), and registers that as the
// loader behind datasets::MakeModelScorer, so that `eval --model`, the robot runtime's
// detector.model and every other user of the scorer factory read .lkm files.
#pragma once

#include <filesystem>
#include <memory>

#include "cascade/cascade_evaluator.h"
#include "datasets/window_scorer.h"

namespace lookout::train {

// Throws cascade::ModelFileError naming the file when it cannot be read. `score` applies
// to a weighted cascade (a classical one has a single score).
std::unique_ptr<datasets::WindowScorer> LoadCascadeScorer(
    const std::filesystem::path& file,
    cascade::WeightedScore score = cascade::WeightedScore::kSignedConfidence);

// datasets::SetModelLoader(LoadCascadeScorer). Call once at start-up (not thread-safe).
void RegisterCascadeModelLoader();

}  // namespace lookout::train
