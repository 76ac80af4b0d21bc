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

// People from this height (pixels of the frame) up: the first pyramid level enlarges the
// frame 128 / 98 = 1.31x, about the 1.3 of the earlier runtime detector, so that the
// laser-guided search's patches (a person scaled to 96 px, H96) are seen at scale ~1.
inline constexpr int kRuntimeMinObjectHeight = 98;

// The options of the runtime's detector: scale step detector.scale_step, people from
// kRuntimeMinObjectHeight, every other option the detector's default (windows the scorer
// accepts, the window as the box, greedy NMS at IoU 0.5, one thread).
vision::DetectorOptions RuntimeDetectorOptions(const RobotConfig& config);

// The detector `run` uses: vision::PedestrianDetector over the scorer of detector.model
// (scoring::MakeModelScorer), else detector.peer, else (both empty) the shipped runtime
// model; nullopt for peer "none" and no model.
// Throws what the scorer factory throws for a missing or damaged model file.
std::optional<vision::PedestrianDetector> MakeRuntimeDetector(const RobotConfig& config);

SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress = {});

}  // namespace lookout::run
