// The one place that turns a user's choice ("--peer NAME" or "--model FILE") into a
// WindowScorer, so every tool (eval, mining, benchmarks) builds scorers the same way.
//
// Peers: "opencv-default" (LinearWindowScorer::OpenCvDefaultPeople) and "dt-svm" (the
// Dalal-Triggs HOG + linear SVM of models/dt-svm.lsvm, trained by `lookout train-svm`).
// Model files (cascades) are read by a loader that a higher module registers with
// SetModelLoader; until one is registered, MakeModelScorer says so plainly.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "datasets/window_scorer.h"

namespace lookout::datasets {

std::vector<std::string> PeerNames();  // {"opencv-default", "dt-svm"}

// `model_file` overrides the peer's default weights file (dt-svm only; empty: the
// shipped one, found by FindShippedModel). Throws std::invalid_argument for an unknown
// name, std::runtime_error naming the file for a missing or damaged model file.
std::unique_ptr<WindowScorer> MakePeerScorer(const std::string& name,
                                             const std::filesystem::path& model_file = {});

using ModelLoader = std::function<std::unique_ptr<WindowScorer>(const std::filesystem::path&)>;
// Registers the loader for --model files (replaces any earlier one). Not thread-safe:
// call at start-up.
void SetModelLoader(ModelLoader loader);
// Throws std::runtime_error when no loader is registered, or what the loader throws.
std::unique_ptr<WindowScorer> MakeModelScorer(const std::filesystem::path& model_file);

// A file shipped in the repository's models/ folder: searched in $LOOKOUT_MODELS, then
// beside the running program (../models, ../../models, ../share/lookout/models), then
// ./models. Throws std::runtime_error listing where it looked.
std::filesystem::path FindShippedModel(const std::string& file_name);

}  // namespace lookout::datasets
