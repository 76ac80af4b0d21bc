// The configuration of `lookout run`: which laser source, camera, detector and PTU the
// runtime wires together, and the pointing parameters. Read from YAML; every key is
// checked, an unknown key is an error naming it (and the file), so a misspelt option never
// silently falls back to a default.
//
// YAML layout (all keys optional; defaults shown in the struct below):
//   laser:    {source: simulator|log|hokuyo, scenario: static|moving|crowded|loop, seed: 1,
//              duration_s: 0, log: FILE, topic: NAME, device: /dev/ttyACM0, mount: [0, 0, 0],
//              timeout_ms: 200, max_silence_s: 5, rate_hz: 40, resolution_m: 0.03,
//              neighbour_radius: 1, track_gate_m: 0.25}
//   camera:   {source: simulated|video|index|none, video: FILE, index: 0,
//              people_crops: LIST, width: 572, height: 434, fov_deg: 60}
//   detector: {peer: opencv-default|dt-svm|none, model: FILE, scale_step: 1.1}
//   ptu:      {device: emulator|PATH, timeout_ms: 200, reconnect_interval_ms: 1000,
//              resolution_arcsec: 185.1428, speed_steps: 1800, acceleration_steps: 4000,
//              base_speed_steps: 1000}
//   pointing: {rule: paper|predictive, column_model: linear|pinhole, th_u_px: 40,
//              roi_detection: true, mount: [x, y, theta_deg], deadband_fraction: 0.3,
//              target_max_coast_s: 0.05, target_min_speed_mps: 0.3, target_min_span_s: 0.75,
//              target_switch_margin_m: 0, target_heir_gate_m: 0.5, anticipation_s: 0.6,
//              walker_memory_s: 8,
//              leave_for_next: true}
//   output:   {json: FILE, summary: FILE, render: DIR, render_every: 25}
#pragma once

#include <filesystem>
#include <string>

#include "detect/pointing/camera_geometry.h"
#include "detect/pointing/pan_planner.h"

namespace lookout::run {

struct RobotConfig {
  // laser
  std::string laser_source = "simulator";
  std::string scenario = "static";
  unsigned long seed = 1;
  double duration_s = 0;  // 0: the scenario's own
  std::string log;
  std::string log_topic;  // laser.topic: a ROS bag's LaserScan topic (empty: its only one)
  // laser.source hokuyo: a UTM-30LX (SCIP 2.0) on this serial device, e.g. /dev/ttyACM0 or
  // a `lookout laser-emulator` pseudo-terminal; each wait for a scan is bounded by
  // timeout_ms, and the run ends when no scan came for max_silence_s (or after duration_s,
  // when > 0, of laser time).
  std::string laser_device;
  // laser.mount [x, y, theta_deg]: the laser in the robot frame, for sources whose scans
  // do not carry it (hokuyo, ROS bags, FLASER logs); ROBOTLASER1 logs carry their own.
  Pose2D laser_mount;
  int laser_timeout_ms = 200;
  double laser_max_silence_s = 5;
  double laser_rate_hz = 40;
  // The runtime's grid: 3 cm cells, the 8 neighbours for the static filter and a 0.25 m
  // hysteresis gate (measured on the simulated scenarios: P/R >= 0.95 on both and ~2.5x
  // the speed of the paper's 1 cm, docs/GRID.md); resolution_m 0.01, neighbour_radius 2,
  // track_gate_m 0.3 are `lookout track`'s defaults.
  double grid_resolution_m = 0.03;
  int neighbour_radius = 1;
  double track_gate_m = 0.25;
  // camera
  std::string camera_source = "simulated";
  std::string video;
  int camera_index = 0;
  std::string people_crops;
  int width = 572;
  int height = 434;
  double fov_deg = 60;
  // detector
  std::string detector_peer = "opencv-default";
  std::string detector_model;
  double scale_step = 1.1;
  // ptu
  std::string ptu_device = "emulator";
  int ptu_timeout_ms = 200;
  int ptu_reconnect_interval_ms = 1000;
  double resolution_arcsec = 185.1428;
  double speed_steps = 1800;
  double acceleration_steps = 4000;
  double base_speed_steps = 1000;  // PB (the PTU-D46's default); 0: leave the unit's
  // pointing
  pointing::PointingRule rule = pointing::PointingRule::kPaper;
  pointing::ColumnModel column_model = pointing::ColumnModel::kLinear;
  double th_u_px = 40;
  bool roi_detection = true;
  Pose2D mount;
  double deadband_fraction = 0.3;
  double target_max_coast_s = 0.05;   // RuntimeOptions::target_max_coast_s
  double target_min_speed_mps = 0.3;  // RuntimeOptions::target_min_speed_mps
  double target_min_span_s = 0.75;    // RuntimeOptions::target_speed_min_span_s
  double target_switch_margin_m = 0.0;  // RuntimeOptions::target_switch_margin_m
  double target_heir_gate_m = 0.5;       // RuntimeOptions::target_heir_gate_m
  double anticipation_s = 0.6;          // RuntimeOptions::anticipation_s (predictive rule)
  double walker_memory_s = 8.0;         // WalkerMemoryOptions::hold_s; 0: no walker memory
                                        // (both rules: adoption; predictive: switches)
  bool leave_for_next = true;           // RuntimeOptions::leave_for_next (predictive rule)
  // output
  std::string json;
  std::string summary;
  std::string render;
  int render_every = 25;

  // Throws std::invalid_argument naming the field and the bad value.
  void Validate() const;
};

// Reads `path`. Throws std::runtime_error "FILE: ..." naming the unknown key or the key
// whose value is wrong (with its line), or when the file cannot be read or parsed.
RobotConfig ReadRobotConfig(const std::filesystem::path& path);
// The same from YAML text; `name` prefixes the messages.
RobotConfig ParseRobotConfig(const std::string& yaml, const std::string& name);

}  // namespace lookout::run
