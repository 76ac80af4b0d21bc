// One `lookout run`: builds the sources a RobotConfig names (simulator or log through the
// grid, simulated camera / video / camera index, the detector, the emulated PTU on a
// pseudo-terminal running on the simulation's clock, or a serial device), runs the
// RobotRuntime, and writes the per-cycle JSON lines, the summary JSON and the renders
// (all through WriteFileAtomically).
//
// Thread safety: one session at a time per thread; it starts the emulator's thread itself.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/progress.h"
#include "tools/run/robot_config.h"
#include "detect/pointing/robot_runtime.h"

namespace lookout::run {

struct SessionResult {
  pointing::RuntimeSummary summary;
  nlohmann::json summary_json;       // what --summary writes
  std::vector<std::string> notes;    // e.g. "no person crops: frames have no people"
  int renders = 0;
};

SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress = {});

}  // namespace lookout::run
