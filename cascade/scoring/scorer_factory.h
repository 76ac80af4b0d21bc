// The one place that turns a user's choice ("--peer NAME" or "--model FILE") into a
// WindowScorer, so every tool (detect, eval, run, mining, benchmarks) builds scorers the
// same way. Plain functions: loading a model needs no registration at start-up.
//
// Peers: "opencv-default" (LinearWindowScorer::OpenCvDefaultPeople) and "dt-svm" (the
// Dalal-Triggs HOG + linear SVM of models/dt-svm.lsvm, trained by `lookout train-svm`).
// Model files: cascades (.lkm, docs/MODEL_FORMAT.md) as a CascadeWindowScorer, the
// weighted rule for a weighted file and the classical rule otherwise.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cascade/cascade_evaluator.h"
#include "cascade/scoring/window_scorer.h"

namespace lookout::scoring {

std::vector<std::string> PeerNames();  // {"opencv-default", "dt-svm"}

// `model_file` overrides the peer's default weights file (dt-svm only; empty: the
// shipped one, found by FindShippedModel). Throws std::invalid_argument for an unknown
// name, std::runtime_error naming the file for a missing or damaged model file.
std::unique_ptr<WindowScorer> MakePeerScorer(const std::string& name,
                                             const std::filesystem::path& model_file = {});

// The cascade of a model file as a scorer named after the file's stem. `score` applies to
// a weighted cascade (a classical one has a single score). Throws cascade::ModelFileError
// naming the file when it cannot be read.
std::unique_ptr<WindowScorer> MakeModelScorer(
    const std::filesystem::path& model_file,
    cascade::WeightedScore score = cascade::WeightedScore::kSignedConfidence);

// A file shipped in the repository's models/ folder: searched in $LOOKOUT_MODELS, then
// beside the running program (../models, ../../models, ../share/lookout/models), then
// ./models. Throws std::runtime_error listing where it looked.
std::filesystem::path FindShippedModel(const std::string& file_name);

}  // namespace lookout::scoring
