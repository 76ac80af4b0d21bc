// One `lookout run`: builds the sources a RobotConfig names (simulator or log through the
// grid, simulated camera / video / camera index, the detector, the emulated PTU on a
// pseudo-terminal running on the simulation's clock, or a serial device), runs the
// RobotRuntime, and writes the per-cycle JSON lines (streamed, common/output_stream.h), the
// summary JSON and the renders (through WriteFileAtomically).
//
// Thread safety: one session at a time per thread; it starts the emulator's thread itself.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "tools/run/grid_laser_source.h"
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

// The options of the runtime's detector: config.detector (RuntimeDetector() unless the
// configuration or a bundle says otherwise) on one thread. With the defaults, `lookout
// detect --scale-step 1.1 --first-scale 1.3 --interpolation area --max-candidates 5000
// --box person` gives the same boxes (RobotSessionTest).
vision::DetectorOptions RuntimeDetectorOptions(const RobotConfig& config);

// The detector `run` uses: vision::PedestrianDetector over the scorer of detector.model
// (scoring::MakeModelScorer), else the model of detector.bundle (its settings are
// ResolveBundle's), else detector.peer, else (all empty) the shipped runtime model;
// nullopt for peer "none" and no model.
// Throws what the scorer factory throws for a missing or damaged model file.
std::optional<vision::PedestrianDetector> MakeRuntimeDetector(const RobotConfig& config);

// Runs the session. The per-cycle JSON lines (config.json; "-": standard output) are
// written and flushed cycle by cycle as the loop goes, so an interrupted run keeps every
// cycle it ran, each line whole; the summary (config.summary, "-": standard output) is
// written at the end, also when `stop` (polled before each cycle and while a live laser is
// silent; e.g. a flag that the tool's SIGINT handler sets) ended the run early: its
// "cycles" then counts the lines written and "interrupted" is true.
//
// `hooks` (optional) is for a host that owns inputs and outputs itself (the ROS node,
// ros/lookout_node.cc): its scans and camera replace the configuration's laser and camera
// sources, and on_cycle sees every cycle with the laser side (its grid) after the JSON
// line is written.
struct SessionHooks {
  ScanProvider laser;                              // set: replaces laser.source
  std::unique_ptr<pointing::CameraSource> camera;  // set: replaces camera.source
  std::function<void(const pointing::CycleRecord&, const GridLaserSource&)> on_cycle;
};
SessionResult RunRobotSession(const RobotConfig& config, const ProgressCallback& progress = {},
                              const std::function<bool()>& stop = {}, SessionHooks* hooks = nullptr);

}  // namespace lookout::run
