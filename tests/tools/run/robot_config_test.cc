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
      "pointing: {rule: predictive, column_model: pinhole, th_u_px: 25, mount: [0.1, 0, 90]}\n"
      "output: {render_every: 5}\n",
      "robot.yml");
  EXPECT_EQ(c.scenario, "moving");
  EXPECT_EQ(c.seed, 4u);
  EXPECT_EQ(c.log_topic, "/front_scan");
  EXPECT_DOUBLE_EQ(c.laser_mount.x, 0.25);
  EXPECT_NEAR(c.laser_mount.theta, M_PI, 1e-12);
  EXPECT_EQ(c.width, 320);
  EXPECT_EQ(c.detector_peer, "none");
  EXPECT_EQ(c.ptu_timeout_ms, 50);
  EXPECT_EQ(c.rule, pointing::PointingRule::kPredictive);
  EXPECT_EQ(c.column_model, pointing::ColumnModel::kPinhole);
  EXPECT_DOUBLE_EQ(c.th_u_px, 25);
  EXPECT_NEAR(c.mount.theta, 1.5707963, 1e-6);
  EXPECT_EQ(c.render_every, 5);
}

// configs/robot.example.yml documents every key with its default: it must parse, and the
// values it shows must be the defaults (except the few it sets on purpose).
TEST(RobotConfigTest, ExampleConfigParsesAndShowsTheDefaults) {
  const RobotConfig c =
      ReadRobotConfig(std::filesystem::path(LOOKOUT_SOURCE_DIR) / "configs" / "robot.example.yml");
  const RobotConfig d;
  EXPECT_EQ(c.scenario, "moving");
  EXPECT_EQ(c.rule, pointing::PointingRule::kPredictive);
  EXPECT_EQ(c.detector_model, "models/inria_scene15_weighted_h992.lkm");
  EXPECT_EQ(c.summary, "run-summary.json");
  EXPECT_EQ(c.laser_source, d.laser_source);
  EXPECT_DOUBLE_EQ(c.laser_rate_hz, d.laser_rate_hz);
  EXPECT_EQ(c.laser_timeout_ms, d.laser_timeout_ms);
  EXPECT_DOUBLE_EQ(c.laser_mount.x, d.laser_mount.x);
  EXPECT_DOUBLE_EQ(c.laser_mount.theta, d.laser_mount.theta);
  EXPECT_DOUBLE_EQ(c.laser_max_silence_s, d.laser_max_silence_s);
  EXPECT_DOUBLE_EQ(c.grid_resolution_m, d.grid_resolution_m);
  EXPECT_EQ(c.neighbour_radius, d.neighbour_radius);
  EXPECT_DOUBLE_EQ(c.track_gate_m, d.track_gate_m);
  EXPECT_EQ(c.width, d.width);
  EXPECT_EQ(c.height, d.height);
  EXPECT_DOUBLE_EQ(c.fov_deg, d.fov_deg);
  EXPECT_DOUBLE_EQ(c.scale_step, d.scale_step);
  EXPECT_EQ(c.ptu_device, d.ptu_device);
  EXPECT_EQ(c.ptu_timeout_ms, d.ptu_timeout_ms);
  EXPECT_DOUBLE_EQ(c.speed_steps, d.speed_steps);
  EXPECT_DOUBLE_EQ(c.acceleration_steps, d.acceleration_steps);
  EXPECT_DOUBLE_EQ(c.base_speed_steps, d.base_speed_steps);
  EXPECT_EQ(c.column_model, d.column_model);
  EXPECT_DOUBLE_EQ(c.th_u_px, d.th_u_px);
  EXPECT_EQ(c.roi_detection, d.roi_detection);
  EXPECT_DOUBLE_EQ(c.deadband_fraction, d.deadband_fraction);
  EXPECT_DOUBLE_EQ(c.target_max_coast_s, d.target_max_coast_s);
  EXPECT_DOUBLE_EQ(c.target_min_speed_mps, d.target_min_speed_mps);
  EXPECT_DOUBLE_EQ(c.target_min_span_s, d.target_min_span_s);
  EXPECT_DOUBLE_EQ(c.target_switch_margin_m, d.target_switch_margin_m);
  EXPECT_DOUBLE_EQ(c.target_heir_gate_m, d.target_heir_gate_m);
  EXPECT_DOUBLE_EQ(c.anticipation_s, d.anticipation_s);
  EXPECT_DOUBLE_EQ(c.walker_memory_s, d.walker_memory_s);
  EXPECT_EQ(c.leave_for_next, d.leave_for_next);
  EXPECT_EQ(c.render_every, d.render_every);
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
  EXPECT_NE(ErrorOf("laser: {source: lidar}\n").find("expected simulator, log or hokuyo"), std::string::npos);
  EXPECT_NE(ErrorOf("laser: {source: hokuyo, device: /dev/null, timeout_ms: 0}\n").find("laser.timeout_ms"),
            std::string::npos);
  EXPECT_NE(ErrorOf("laser: [1, 2\n").find("robot.yml"), std::string::npos);
  // The scenario names are the simulator's own (datasets::ParseScenarioKind).
  const std::string scenario = ErrorOf("laser: {scenario: corridor}\n");
  EXPECT_NE(scenario.find("laser.scenario = corridor"), std::string::npos) << scenario;
  EXPECT_NE(scenario.find("static, moving, crowded or loop"), std::string::npos) << scenario;
  EXPECT_EQ(ErrorOf("laser: {scenario: loop}\n"), "");
}

}  // namespace
}  // namespace lookout::run
