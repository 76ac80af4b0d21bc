// The configuration of `lookout run`: which laser source, camera, detector and PTU the
// runtime wires together, and the pointing parameters.
//
// One home for every default: the parts of RobotConfig are the components' own options
// structs (the simulator's, the grid's, the PTU driver's, the runtime's...), whose
// defaults are the ones that hold; the run's own choices where they differ from a
// component's (the runtime grid) are named presets, RuntimeGrid(). RobotConfigKeys()
// binds each YAML key to its field: ParseRobotConfig reads through it, DumpRobotConfig
// writes through it (`lookout run --print-config`), and configs/robot.example.yml is that
// dump of RobotConfig{} (a test keeps the committed file equal to it).
//
// YAML: sections laser, camera, detector, ptu, pointing, output; every key optional; an
// unknown key is an error naming it and its line, so a misspelt option never silently
// falls back to a default. Angles are degrees in YAML (radians in the structs).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "datasets/laser_log_reader.h"
#include "datasets/simulator.h"
#include "detect/devices/hokuyo_driver.h"
#include "detect/devices/ptu_driver.h"
#include "detect/pointing/robot_runtime.h"
#include "detect/vision/pedestrian_detector.h"
#include "tools/run/grid_laser_source.h"
#include "tools/run/simulated_camera.h"

namespace YAML {
class Node;
}

namespace lookout::run {

// The runtime's grid: 3 cm cells, the 8 neighbours for the static filter and a 0.25 m
// hysteresis gate (measured on the simulated scenarios: P/R >= 0.95 on both and ~2.5x the
// speed of the paper's 1 cm, docs/GRID.md); the other fields are the grid's and the
// detector's own defaults (`lookout track`'s: 1 cm, radius 2, gate 0.3).
GridLaserSourceOptions RuntimeGrid();
// The PTU of a run without hardware: the driver's defaults on the emulated unit
// (device "emulator", which the session starts on the run's clock).
devices::PtuDriverOptions EmulatedPtu();
// The runtime's detector: the pyramid and boxes of the runtime's detector before the
// one-detector redesign, so that `run` decides exactly as before (issue 13): scale step
// 1.1, levels from 1.3x (people from 128 / 1.3 = 98 px, so that the laser-guided search's
// patches, a person scaled to 96 px, are seen at scale ~1), INTER_AREA when shrinking, the
// 5000 best windows to NMS, the INRIA person box (its centre column is what fusion
// compares). Every other field is the detector's default (greedy NMS at IoU 0.5, one thread).
vision::DetectorOptions RuntimeDetector();

// The runtime's fusion model, in models/ (found by scoring::FindShippedModel): the
// detector of a run whose detector.model and detector.peer are both empty. The same
// cascade as the detector default with beta calibrated to the classical hit rate (SPEC
// §4's default), a higher-recall operating point: in `lookout run` the laser has already
// found the object and the search is a small strip, so a miss costs more than a false
// alarm. Measured: identified 1.00 against 0.59 on the static scenario (docs/POINTING.md).
inline constexpr const char* kRuntimeModelFile = "inria_scene15_weighted_h992.lkm";
std::filesystem::path ShippedRuntimeModel();

struct RobotConfig {
  // laser
  std::string laser_source = "simulator";   // simulator | log | hokuyo
  // laser.scenario, seed, duration_s (0: the scenario's own; hokuyo: 0 = no limit of
  // laser time) and rate_hz (the simulated laser's, and a log's replay rate).
  datasets::SimulatorOptions simulator;
  std::string log;                          // laser.log (source: log)
  // laser.topic (a ROS bag's LaserScan topic, empty: its only one) and laser.mount
  // [x, y, theta_deg]: the laser in the robot frame for sources whose scans do not carry
  // it (hokuyo, ROS bags, FLASER logs; ROBOTLASER1 logs carry their own).
  datasets::LaserLogReadOptions log_read;
  // laser.device, timeout_ms: a UTM-30LX (SCIP 2.0) on this serial device, each wait
  // for a scan bounded by timeout_ms; the run ends when no scan came for
  // live.max_silence_s (laser.max_silence_s).
  devices::HokuyoDriverOptions hokuyo;
  LiveScanOptions live;
  GridLaserSourceOptions grid = RuntimeGrid();  // laser.resolution_m, neighbour_radius, track_gate_m, merge_*, scan_matching, legs
  // laser.leg_model: a leg classifier (.lkleg) that RunRobotSession loads into
  // grid.legs.model, so that every frame carries its objects' person_score (what
  // pointing.target_choice person reads); empty: off.
  std::string leg_model;
  // camera
  std::string camera_source = "simulated";  // simulated | video | index | none
  std::string video;
  int camera_index = 0;
  std::string people_crops;
  SimulatedCameraOptions camera;            // width, height, fov_deg (mount: pointing.mount)
  // detector: a cascade model (empty: the shipped runtime model, models/
  // inria_scene15_weighted_h992.lkm, that `lookout run` resolves), a bundle's model
  // (`lookout export`, tools/run/bundle.h; ApplyBundle also sets the bundled keys), or a
  // peer instead (opencv-default | dt-svm; none: no detector). At most one of the three.
  std::string detector_model;
  std::string detector_bundle;
  std::string detector_peer;
  // The detector's options (scale_step, stride, first_scale, ..., nms); threads is not a
  // key (the runtime's detector runs on one thread, beside the laser loop).
  vision::DetectorOptions detector = RuntimeDetector();
  // ptu: device (emulator: the emulated unit on the run's clock) and the driver's options
  devices::PtuDriverOptions ptu = EmulatedPtu();
  // pointing: the runtime's own options (rule, column model, Th_u, target choice, mount...)
  pointing::RuntimeOptions runtime;
  // output
  std::string json;     // per-cycle JSON lines (output.jsonl)
  std::string summary;  // the summary JSON document
  std::string render;   // folder of renders
  int render_every = 25;

  // Throws std::invalid_argument naming the field (its YAML key) and the bad value.
  void Validate() const;
};

// `lookout run --scenario S`: the simulated robot (simulator, its camera, the emulated
// PTU, the shipped runtime model) — RobotConfig{} with laser.scenario S.
RobotConfig SimulatedRobot(const std::string& scenario);

// One YAML key: where it lives and how its value reads and writes.
struct RobotConfigKey {
  std::string section;  // laser, camera, detector, ptu, pointing, output
  std::string key;      // e.g. resolution_m
  std::string comment;  // one line for the example file: meaning, unit, choices
  std::function<void(RobotConfig&, const YAML::Node&)> read;  // throws std::invalid_argument
  std::function<std::string(const RobotConfig&)> write;       // YAML flow text of the value
  // An old spelling, read for one release and never written (output.json: output.jsonl).
  bool deprecated = false;
  // A setting a model is evaluated with, which `lookout export` writes into a bundle and
  // ApplyBundle sets (grid, camera geometry, detector options, PTU, pointing and fusion);
  // the others name the site (sources, devices, outputs) and stay the run's own.
  bool bundled = false;
};
const std::vector<RobotConfigKey>& RobotConfigKeys();

// Reads `path`. Throws std::runtime_error "FILE: ..." naming the unknown key or the key
// whose value is wrong (with its line), or when the file cannot be read or parsed.
RobotConfig ReadRobotConfig(const std::filesystem::path& path);
// The same from YAML text; `name` prefixes the messages.
RobotConfig ParseRobotConfig(const std::string& yaml, const std::string& name);
// Every key of `config` as YAML, one commented line each, in RobotConfigKeys() order;
// ParseRobotConfig(DumpRobotConfig(c)) == c.
std::string DumpRobotConfig(const RobotConfig& config);

}  // namespace lookout::run
