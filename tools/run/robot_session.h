// One `lookout run`: builds the sources a RobotConfig names (simulator or log through the
// grid, simulated camera / video / camera index, the detector, the emulated PTU on a
// pseudo-terminal running on the simulation's clock, or a serial device), runs the
// RobotRuntime, and writes the per-cycle JSON lines, the summary JSON and the renders
// (all through WriteFileAtomically).
//
// Thread safety: one session at a time per thread; it starts the emulator's thread itself.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "tools/run/robot_config.h"
#include "detect/pointing/robot_runtime.h"
#include "detect/vision/pedestrian_detector.h"

namespace lookout::run {

struct SessionResult {
  pointing::RuntimeSummary summary;
  nlohmann::json summary_json;       // what --summary writes
  std::vector<std::string> notes;    // e.g. "no person crops: frames have no people"
  int renders = 0;
};

// The options of the runtime's detector: scale step detector.scale_step, and the pyramid
// and boxes of the runtime's detector before the one-detector redesign, so that `run`
// decides exactly as before (issue 13: identical run fractions): levels from 1.3x (people
// from 128 / 1.3 = 98 px, so that the laser-guided search's patches, a person scaled to
// 96 px, are seen at scale ~1), INTER_AREA when shrinking, the 5000 best windows to NMS,
// the INRIA person box (its centre column is what fusion compares). Every other option is
// the detector's default (windows the scorer accepts, early rejection, greedy NMS at IoU
// 0.5, one thread). `lookout detect --scale-step S --first-scale 1.3 --interpolation area
// --max-candidates 5000 --box person` gives the same boxes (RobotSessionTest).
vision::DetectorOptions RuntimeDetectorOptions(const RobotConfig& config);

// The detector `run` uses: vision::PedestrianDetector over the scorer of detector.model
// (scoring::MakeModelScorer), else detector.peer, else (both empty) the shipped runtime
// model; nullopt for peer "none" and no model.
// Throws what the scorer factory throws for a missing or damaged model file.
std::optional<vision::PedestrianDetector> MakeRuntimeDetector(const RobotConfig& config);

SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress = {});

}  // namespace lookout::run
