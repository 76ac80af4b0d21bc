// Turns a cascade model file into a datasets::WindowScorer (the weighted rule when the file
// holds a weighted cascade, the classical rule otherwise), and registers that as the
// loader behind datasets::MakeModelScorer, so that `eval --model`, the robot runtime's
// detector.model and every other user of the scorer factory read .lkm files.
#pragma once

#include <filesystem>
#include <memory>

#include "datasets/window_scorer.h"

namespace lookout::train {

// Throws cascade::ModelFileError naming the file when it cannot be read.
std::unique_ptr<datasets::WindowScorer> LoadCascadeScorer(const std::filesystem::path& file);

// datasets::SetModelLoader(LoadCascadeScorer). Call once at start-up (not thread-safe).
void RegisterCascadeModelLoader();

}  // namespace lookout::train
