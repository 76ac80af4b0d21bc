#include "tools/run/robot_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::run {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseRobotConfig(yaml, "robot.yml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfigTest, ReadsEverySection) {
  const RobotConfig c = ParseRobotConfig(
      "laser: {source: simulator, scenario: moving, seed: 4, topic: /front_scan, mount: [0.25, 0, 180]}\n"
      "camera: {source: simulated, width: 320, height: 240, fov_deg: 50}\n"
      "detector: {peer: none}\n"
      "ptu: {device: emulator, timeout_ms: 50}\n"
      "pointing: {rule: predictive, column_model: pinhole, th_u_px: 25, mount: [0.1, 0, 90], walker_memory_s: 0}\n"
      "output: {render_every: 5}\n",
      "robot.yml");
  EXPECT_EQ(c.simulator.scenario, datasets::ScenarioKind::kMoving);
  EXPECT_EQ(c.simulator.seed, 4u);
  EXPECT_EQ(c.log_read.ros_topic, "/front_scan");
  EXPECT_DOUBLE_EQ(c.log_read.mount.x, 0.25);
  EXPECT_NEAR(c.log_read.mount.theta, M_PI, 1e-12);  // degrees in the file, radians inside
  EXPECT_EQ(c.camera.width, 320);
  EXPECT_NEAR(c.camera.fov_rad, 50 * M_PI / 180, 1e-15);
  EXPECT_EQ(c.detector_peer, "none");
  EXPECT_EQ(c.ptu.timeout_ms, 50);
  EXPECT_EQ(c.runtime.planner.rule, pointing::PointingRule::kPredictive);
  EXPECT_EQ(c.runtime.camera.column_model, pointing::ColumnModel::kPinhole);
  EXPECT_DOUBLE_EQ(c.runtime.th_u_px, 25);
  EXPECT_NEAR(c.runtime.camera.mount.theta, 1.5707963, 1e-6);
  EXPECT_FALSE(c.runtime.walker_memory);  // walker_memory_s 0: off
  EXPECT_EQ(c.render_every, 5);
}

std::string ExampleFile() {
  return ReadFile(std::filesystem::path(LOOKOUT_SOURCE_DIR) / "configs" / "robot.example.yml");
}

// configs/robot.example.yml is generated from the structs: `lookout run --print-config`
// (DumpRobotConfig(RobotConfig{})). Regenerate it with that command when a default moves.
TEST(RobotConfigTest, ExampleFileIsTheDumpOfTheDefaults) {
  EXPECT_EQ(ExampleFile(), DumpRobotConfig(RobotConfig{}))
      << "configs/robot.example.yml is stale: lookout run --print-config > configs/robot.example.yml";
  const auto r = testing::RunLookout("run --print-config");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, ExampleFile());
  // Every key of the table is in the file, once.
  for (const auto& k : RobotConfigKeys())
    EXPECT_EQ(ExampleFile().find("\n  " + k.key + ": ") != std::string::npos, !k.deprecated)
        << k.section << "." << k.key;
}

// The example file read back gives the components' own defaults: each part of RobotConfig
// is the component's options struct, and the run's presets differ from it only where named.
TEST(RobotConfigTest, ExampleFileReadsAsTheStructDefaults) {
  const RobotConfig c = ParseRobotConfig(ExampleFile(), "robot.example.yml");
  // The simulator, the laser sources, the camera, the PTU driver, the runtime: their own.
  const datasets::SimulatorOptions sim;
  EXPECT_EQ(c.simulator.scenario, sim.scenario);
  EXPECT_EQ(c.simulator.seed, sim.seed);
  EXPECT_EQ(c.simulator.duration_s, sim.duration_s);
  EXPECT_EQ(c.simulator.laser.rate_hz, sim.laser.rate_hz);
  const datasets::LaserLogReadOptions read;
  EXPECT_EQ(c.log_read.ros_topic, read.ros_topic);
  EXPECT_EQ(c.log_read.mount.x, read.mount.x);
  EXPECT_EQ(c.log_read.mount.y, read.mount.y);
  EXPECT_EQ(c.log_read.mount.theta, read.mount.theta);
  const devices::HokuyoDriverOptions hokuyo;
  EXPECT_EQ(c.hokuyo.device, hokuyo.device);
  EXPECT_EQ(c.hokuyo.timeout_ms, hokuyo.timeout_ms);
  EXPECT_EQ(c.live.max_silence_s, LiveScanOptions{}.max_silence_s);
  const SimulatedCameraOptions camera;
  EXPECT_EQ(c.camera.width, camera.width);
  EXPECT_EQ(c.camera.height, camera.height);
  EXPECT_EQ(c.camera.fov_rad, camera.fov_rad);  // exactly: 60 deg writes and reads as 60
  const devices::PtuDriverOptions ptu;
  EXPECT_EQ(c.ptu.device, "emulator");  // EmulatedPtu(): the driver's defaults on the emulator
  EXPECT_EQ(EmulatedPtu().device, "emulator");
  EXPECT_EQ(c.ptu.timeout_ms, ptu.timeout_ms);
  EXPECT_EQ(c.ptu.reconnect_interval_ms, ptu.reconnect_interval_ms);
  EXPECT_EQ(c.ptu.resolution_arcsec, ptu.resolution_arcsec);
  EXPECT_EQ(c.ptu.pan_speed_steps, ptu.pan_speed_steps);
  EXPECT_EQ(c.ptu.pan_acceleration_steps, ptu.pan_acceleration_steps);
  EXPECT_EQ(c.ptu.pan_base_speed_steps, ptu.pan_base_speed_steps);
  const pointing::RuntimeOptions rt;
  EXPECT_EQ(c.runtime.planner.rule, rt.planner.rule);
  EXPECT_EQ(c.runtime.planner.deadband_fraction, rt.planner.deadband_fraction);
  EXPECT_EQ(c.runtime.camera.column_model, rt.camera.column_model);
  EXPECT_EQ(c.runtime.camera.mount.x, rt.camera.mount.x);
  EXPECT_EQ(c.runtime.camera.mount.theta, rt.camera.mount.theta);
  EXPECT_EQ(c.runtime.th_u_px, rt.th_u_px);
  EXPECT_EQ(c.runtime.roi_detection, rt.roi_detection);
  EXPECT_EQ(c.runtime.target_max_coast_s, rt.target_max_coast_s);
  EXPECT_EQ(c.runtime.target_min_speed_mps, rt.target_min_speed_mps);
  EXPECT_EQ(c.runtime.target_speed_min_span_s, rt.target_speed_min_span_s);
  EXPECT_EQ(c.runtime.target_switch_margin_m, rt.target_switch_margin_m);
  EXPECT_EQ(c.runtime.target_heir_gate_m, rt.target_heir_gate_m);
  EXPECT_EQ(c.runtime.anticipation_s, rt.anticipation_s);
  EXPECT_EQ(c.runtime.walker_memory, rt.walker_memory);
  EXPECT_EQ(c.runtime.memory.hold_s, rt.memory.hold_s);
  EXPECT_EQ(c.runtime.leave_for_next, rt.leave_for_next);
  EXPECT_EQ(c.runtime.target_choice, rt.target_choice);
  EXPECT_EQ(c.runtime.target_min_person_score, rt.target_min_person_score);
  EXPECT_EQ(c.runtime.target_person_memory_s, rt.target_person_memory_s);
  EXPECT_TRUE(c.leg_model.empty());
  EXPECT_EQ(c.grid.legs.add_legs, grid::PersonLegOptions{}.add_legs);
  // The grid: the RuntimeGrid() preset, which is the grid's and the detector's own
  // defaults but for the three measured runtime choices.
  const GridLaserSourceOptions preset = RuntimeGrid();
  EXPECT_EQ(c.grid.grid.resolution_m, preset.grid.resolution_m);
  EXPECT_EQ(c.grid.objects.static_neighbour_radius, preset.objects.static_neighbour_radius);
  EXPECT_EQ(c.grid.objects.track_gate_m, preset.objects.track_gate_m);
  EXPECT_EQ(c.grid.objects.blob_min_cells, grid::MovingObjectOptions{}.blob_min_cells);
  EXPECT_EQ(c.grid.objects.recede_max_m, grid::MovingObjectOptions{}.recede_max_m);
  // A person's two legs are one target in the runtime (docs/POINTING.md, "Session 19");
  // lookout track's default keeps them apart.
  EXPECT_EQ(c.grid.evidence.merge_distance_m, preset.evidence.merge_distance_m);
  EXPECT_EQ(c.grid.evidence.merge_distance_m, 0.4);
  EXPECT_EQ(c.grid.evidence.merge_max_extent_m, 0.5);
  EXPECT_EQ(grid::ObjectEvidenceOptions{}.merge_distance_m, 0.0);
  EXPECT_EQ(c.grid.evidence.coast_report_s, grid::ObjectEvidenceOptions{}.coast_report_s);
  EXPECT_EQ(c.grid.evidence.coast_min_returns, grid::ObjectEvidenceOptions{}.coast_min_returns);
  EXPECT_EQ(c.grid.matcher.min_translation_m, grid::ScanMatcherOptions{}.min_translation_m);
  EXPECT_EQ(c.grid.matcher.min_rotation_deg, grid::ScanMatcherOptions{}.min_rotation_deg);
  EXPECT_TRUE(c.grid.self_filter.boxes.empty());  // no body known: nothing dropped
  EXPECT_FALSE(c.grid.matcher.predict_unexplained_motion);
  EXPECT_EQ(preset.grid.resolution_m, 0.03);
  EXPECT_EQ(preset.objects.static_neighbour_radius, 1);
  EXPECT_EQ(preset.objects.track_gate_m, 0.25);
  const grid::OccupancyGridOptions g;
  EXPECT_EQ(preset.grid.history_scans, g.history_scans);
  EXPECT_EQ(preset.grid.p_occ, g.p_occ);
  EXPECT_EQ(preset.objects.ratio_n, grid::MovingObjectOptions{}.ratio_n);
  // And through the table: every key of the file writes as the default's.
  const RobotConfig d;
  for (const auto& k : RobotConfigKeys()) EXPECT_EQ(k.write(c), k.write(d)) << k.section << "." << k.key;
}

TEST(RobotConfigTest, DumpReadsBackAsTheSameConfig) {
  RobotConfig c = ParseRobotConfig(
      "laser: {source: log, log: 'a b.log', mount: [0.1, -0.2, 33.5], rate_hz: 10, resolution_m: 0.05,\n"
      "        self_boxes: [[-0.6, 0.45, -0.4, 0.6], [-0.15, -0.15, 0, 0]], match_predict_motion: true,\n"
      "        merge_distance_m: 0.4, merge_max_extent_m: 0.5, coast_report_s: 0}\n"
      "camera: {source: video, video: v.avi, fov_deg: 72.5}\n"
      "detector: {peer: dt-svm}\n"
      "pointing: {rule: predictive, walker_memory_s: 3, leave_for_next: false, roi_detection: false,\n"
      "           target_choice: person, target_min_person_score: -0.25, target_person_memory_s: 0.5}\n"
      "output: {json: \"c.jsonl\"}\n",  // the old spelling of output.jsonl still reads
      "robot.yml");
  const std::string dump = DumpRobotConfig(c);
  const RobotConfig back = ParseRobotConfig(dump, "dump.yml");
  EXPECT_EQ(DumpRobotConfig(back), dump);
  EXPECT_EQ(back.log, "a b.log");
  EXPECT_EQ(back.log_read.mount.theta, c.log_read.mount.theta);
  EXPECT_TRUE(back.grid.matcher.predict_unexplained_motion);
  EXPECT_EQ(back.grid.evidence.merge_distance_m, 0.4);
  EXPECT_EQ(back.grid.evidence.merge_max_extent_m, 0.5);
  EXPECT_EQ(back.grid.evidence.coast_report_s, 0.0);
  ASSERT_EQ(back.grid.self_filter.boxes.size(), 2u);
  EXPECT_EQ(back.grid.self_filter.boxes[0].x_min, -0.6);
  EXPECT_EQ(back.grid.self_filter.boxes[0].y_max, 0.6);
  EXPECT_EQ(back.grid.self_filter.boxes[1].x_max, 0.0);
  EXPECT_NE(dump.find("  self_boxes: [[-0.6, 0.45, -0.4, 0.6], [-0.15, -0.15, 0, 0]]"), std::string::npos) << dump;
  EXPECT_EQ(back.camera.fov_rad, c.camera.fov_rad);
  EXPECT_EQ(back.runtime.memory.hold_s, 3);
  EXPECT_FALSE(back.runtime.leave_for_next);
  EXPECT_EQ(back.runtime.target_choice, pointing::TargetChoice::kPersonLikely);
  EXPECT_EQ(back.runtime.target_min_person_score, -0.25);
  EXPECT_EQ(back.runtime.target_person_memory_s, 0.5);
  EXPECT_NE(dump.find("  target_choice: person"), std::string::npos) << dump;
  EXPECT_NE(dump.find("  mount: [0.1, -0.2, 33.5]"), std::string::npos) << dump;
  EXPECT_NE(dump.find("  fov_deg: 72.5"), std::string::npos) << dump;
  EXPECT_EQ(back.json, "c.jsonl");
  EXPECT_NE(dump.find("  jsonl: c.jsonl"), std::string::npos) << dump;
}

// `run --scenario S` is RobotConfig{} with laser.scenario S: the same grid preset, the
// same (shipped) detector as `run --config` with a file that names only the scenario.
TEST(RobotConfigTest, ScenarioAndConfigStartFromTheSameDefaults) {
  const auto dir = testing::ScratchDir("presets");
  WriteFileAtomically(dir / "robot.yml", "laser: {scenario: moving}\n");
  const auto scenario = testing::RunLookout("run --scenario moving --print-config");
  const auto config = testing::RunLookout("run --config '" + (dir / "robot.yml").string() + "' --print-config");
  ASSERT_EQ(scenario.exit_code, 0) << scenario.output;
  ASSERT_EQ(config.exit_code, 0) << config.output;
  EXPECT_EQ(scenario.output, config.output);
  EXPECT_NE(scenario.output.find("  scenario: moving"), std::string::npos) << scenario.output;
  EXPECT_NE(scenario.output.find("  resolution_m: 0.03"), std::string::npos) << scenario.output;
  const RobotConfig s = SimulatedRobot("moving");
  EXPECT_EQ(DumpRobotConfig(s), scenario.output);
  EXPECT_TRUE(s.detector_model.empty() && s.detector_peer.empty());  // the shipped runtime model
  // Flags override either: the printed config shows them.
  const auto o = testing::RunLookout("run --scenario loop --rule predictive --no-roi --walker-memory 0 --print-config");
  EXPECT_NE(o.output.find("  rule: predictive"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("  roi_detection: false"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("  walker_memory_s: 0"), std::string::npos) << o.output;
}

TEST(RobotConfigTest, UnknownKeysAreErrorsNamingTheKeyAndLine) {
  EXPECT_NE(ErrorOf("laser: {source: simulator}\npointing:\n  th_u: 3\n").find("unknown key 'pointing.th_u'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: simulator}\npointing:\n  th_u: 3\n").find("robot.yml:3"),
            std::string::npos);
  EXPECT_NE(ErrorOf("lazer: {}\n").find("unknown key 'lazer'"), std::string::npos);
}

TEST(RobotConfigTest, BadValuesNameTheField) {
  EXPECT_NE(ErrorOf("pointing: {rule: sideways}\n").find("pointing.rule"), std::string::npos);
  EXPECT_NE(ErrorOf("pointing: {th_u_px: -1}\n").find("pointing.th_u_px"), std::string::npos);
  EXPECT_NE(ErrorOf("camera: {width: wide}\n").find("camera.width"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: log}\n").find("laser.log"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: hokuyo}\n").find("laser.device"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {merge_distance_m: -0.1}\n").find("laser.merge_distance_m = -0.1"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {merge_max_extent_m: 0}\n").find("laser.merge_max_extent_m = 0"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {coast_report_s: -1}\n").find("laser.coast_report_s = -1"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {coast_min_returns: 0}\n").find("laser.coast_min_returns = 0"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: lidar}\n").find("expected simulator, log or hokuyo"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: hokuyo, device: /dev/null, timeout_ms: 0}\n").find("laser.timeout_ms"),
            std::string::npos);
  EXPECT_NE(ErrorOf("laser: [1, 2\n").find("robot.yml"), std::string::npos);
  // The body boxes: four numbers each, min below max.
  const std::string boxes = ErrorOf("laser:\n  self_boxes: [[0, 0, 1]]\n");
  EXPECT_NE(boxes.find("robot.yml:2"), std::string::npos) << boxes;
  EXPECT_NE(boxes.find("laser.self_boxes[0] must be [x0, y0, x1, y1]"), std::string::npos) << boxes;
  const std::string order = ErrorOf("laser: {self_boxes: [[0, 0.5, 1, 0.2]]}\n");
  EXPECT_NE(order.find("boxes[0].y_max = 0.2: must be > y_min"), std::string::npos) << order;
  EXPECT_NE(ErrorOf("laser: {self_boxes: 3}\n").find("laser.self_boxes"), std::string::npos);
  // The scenario names are the simulator's own (datasets::ParseScenarioKind).
  const std::string scenario = ErrorOf("laser: {scenario: corridor}\n");
  EXPECT_NE(scenario.find("laser.scenario = corridor"), std::string::npos) << scenario;
  EXPECT_NE(scenario.find("static, moving, crowded or loop"), std::string::npos) << scenario;
  EXPECT_EQ(ErrorOf("laser: {scenario: loop}\n"), "");
  // The target choice (issue 19).
  const std::string choice = ErrorOf("pointing: {target_choice: legs}\n");
  EXPECT_NE(choice.find("pointing.target_choice = legs"), std::string::npos) << choice;
  EXPECT_NE(choice.find("expected nearest or person"), std::string::npos) << choice;
  EXPECT_NE(ErrorOf("pointing: {target_person_memory_s: -1}\n").find("pointing.target_person_memory_s"),
            std::string::npos);
  EXPECT_NE(ErrorOf("pointing: {target_min_person_score: .inf}\n").find("pointing.target_min_person_score"),
            std::string::npos);
}

}  // namespace
}  // namespace lookout::run
