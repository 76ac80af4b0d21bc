// Command-line flags for the runtime detector (detect and bench detect share them).
#pragma once

#include <memory>
#include <string>

#include "cascade/cascade_evaluator.h"
#include "cascade/model_file.h"
#include "detect/vision/pedestrian_detector.h"
#include "tools/command.h"

namespace lookout::tools {

// The model shipped in models/ and used when --model is not given.
inline constexpr const char* kDefaultModelFile = "inria_trees_verified.lkm";
// The runtime's fusion model is run::kRuntimeModelFile (tools/run/robot_config.h).

// --model, --rule, --weighted-score, --scale-step, --stride, --min-size, --max-size, --nms, --nms-iou,
// --group-threshold, --threads.
void AddDetectorFlags(po::options_description& options);

// The model file named by --model, or the shipped default.
std::string ModelPath(const po::variables_map& vm);

// The detector options the flags describe (bad --nms: UsageError; the values are
// validated when a detector is built).
vision::DetectorOptions DetectorOptionsFromFlags(const po::variables_map& vm);

// --interpolation as given: "linear" or "area" (anything else: UsageError naming it);
// also for `eval`, whose default is "area".
hog::PyramidInterpolation ParseInterpolationFlag(const po::variables_map& vm);

// --weighted-score as given (bad name: UsageError naming it); also for `eval`, whose
// cascade adapter takes the score before it knows whether the model is weighted.
cascade::WeightedScore ParseWeightedScoreFlag(const po::variables_map& vm);

// --weighted-score (bad name: UsageError; given explicitly for a cascade evaluated with the
// classical rule, `weighted` false: UsageError naming model_file).
cascade::WeightedScore WeightedScoreFromFlags(const po::variables_map& vm, bool weighted,
                                              const std::string& model_file);

// Loads the model and builds the detector the flags describe (bad values: UsageError;
// unreadable model: the ModelFileError naming the file).
vision::PedestrianDetector MakeDetector(const po::variables_map& vm,
                                        cascade::CascadeRule* rule_used = nullptr);

}  // namespace lookout::tools
