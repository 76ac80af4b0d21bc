// `lookout run`: the command's flags, outputs and exit codes (the session itself is
// tests/tools/run/robot_session_test.cc).
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

TEST(RunCommandTest, ShortStaticScenarioWritesSummaryAndJsonLines) {
  const auto dir = testing::ScratchDir("run");
  const auto r = testing::RunLookout(
      "run --scenario static --duration 2 --quiet --summary '" + (dir / "s.json").string() +
      "' --jsonl '" + (dir / "c.jsonl").string() + "' --ptu emulator");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = ReadFile(dir / "s.json");
  for (const char* key : {"target_correct_fraction", "target_in_view_fraction",
                          "identified_fraction", "cycles", "realtime_factor"})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  EXPECT_NE(summary.find("\"identified_fraction\": null"), std::string::npos);  // no crops
  const std::string lines = ReadFile(dir / "c.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 80);  // 2 s at 40 Hz
}

// Issue 19's target choice end to end: the crowded scenario with the shipped leg model,
// once with --target-choice nearest and once with person. The tracks are the same in both
// runs (the choice does not feed back into the laser side); wherever the targets differ,
// the person run's is person-like and no nearer to the robot than the nearest run's.
TEST(RunCommandTest, PersonTargetChoiceTakesAPersonLikeTrackOverTheNearest) {
  const auto dir = testing::ScratchDir("person_choice");
  const std::string model = (std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "legs_v1.lkleg").string();
  std::vector<nlohmann::json> cycles[2];
  for (int person = 0; person < 2; ++person) {
    const std::string name = person ? "person" : "nearest";
    const auto r = testing::RunLookout("run --scenario crowded --duration 10 --quiet --peer none --leg-model '" + model +
                                       "' --target-choice " + name + " --summary '" + (dir / (name + ".json")).string() +
                                       "' --jsonl '" + (dir / (name + ".jsonl")).string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto s = nlohmann::json::parse(ReadFile(dir / (name + ".json")));
    EXPECT_EQ(s.at("target_choice"), name);
    EXPECT_EQ(s.at("leg_model"), model);
    EXPECT_GT(s.at("person_like_target_cycles").get<int>(), 0);
    std::istringstream in(ReadFile(dir / (name + ".jsonl")));
    for (std::string line; std::getline(in, line);) cycles[person].push_back(nlohmann::json::parse(line));
  }
  ASSERT_EQ(cycles[0].size(), 400u);  // 10 s at 40 Hz
  ASSERT_EQ(cycles[1].size(), cycles[0].size());
  const auto range = [](const nlohmann::json& c) {
    const auto& t = c.at("target");
    return std::hypot(t.at("x").get<double>() - c.at("robot")[0].get<double>(),
                      t.at("y").get<double>() - c.at("robot")[1].get<double>());
  };
  int differ = 0;
  for (size_t i = 0; i < cycles[0].size(); ++i) {
    const auto& n = cycles[0][i];
    const auto& p = cycles[1][i];
    ASSERT_EQ(n.at("tracks").size(), p.at("tracks").size()) << i;
    for (const auto& tr : p.at("tracks")) ASSERT_TRUE(tr.contains("person_score")) << i;
    if (!p.at("target").is_null()) {
      // person_like is the score against the threshold (0, the default).
      const auto& score = p.at("target").at("person_score");
      EXPECT_EQ(p.at("target").at("person_like").get<bool>(), !score.is_null() && score.get<double>() >= 0) << i;
    }
    if (n.at("target").is_null() || p.at("target").is_null() ||
        n.at("target").at("id") == p.at("target").at("id"))
      continue;
    ++differ;
    EXPECT_TRUE(p.at("target").at("person_like").get<bool>()) << i;
    EXPECT_GE(range(p) + 1e-9, range(n)) << i;
  }
  EXPECT_GT(differ, 10);  // 36 cycles when written
}

// Ctrl-C on a live run: `lookout run --jsonl F` on a live laser (the emulated UTM-30LX
// of `lookout laser-emulator`, streaming the moving scenario in real time, for as long as
// it runs) is sent SIGINT once N cycles are in F. The run ends cleanly (exit 0): F holds
// only whole lines, each one JSON object, cycles 0, 1, 2, ... with none missing, at least
// the N seen before the signal, and the summary is written and counts exactly those.
TEST(RunCommandTest, SigintEndsALiveRunWithCompleteLinesAndTheSummary) {
  const auto dir = testing::ScratchDir("sigint");
  const pid_t laser = testing::SpawnLookout(
      {"laser-emulator", "--scenario", "moving", "--path-file", (dir / "pty").string()}, dir / "laser.log");
  ASSERT_GT(laser, 0);
  std::string device;
  for (int i = 0; i < 400 && device.empty(); ++i) {
    std::ifstream in(dir / "pty");
    std::getline(in, device);
    if (device.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  ASSERT_FALSE(device.empty()) << "the laser emulator wrote no pseudo-terminal path";
  WriteFileAtomically(dir / "robot.yml", "laser: {source: hokuyo, device: " + device +
                                             "}\ncamera: {source: none}\ndetector: {peer: none}\n");
  const auto jsonl = dir / "c.jsonl", summary = dir / "s.json";
  const pid_t run = testing::SpawnLookout({"run", "--config", (dir / "robot.yml").string(), "--quiet", "--jsonl",
                                           jsonl.string(), "--summary", summary.string()},
                                          dir / "run.log");
  ASSERT_GT(run, 0);
  constexpr long kSeen = 30;  // about 0.75 s of scans at 40 Hz
  long seen = 0;
  for (int i = 0; i < 3000 && seen < kSeen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(jsonl);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    seen = std::count(text.begin(), text.end(), '\n');
  }
  ASSERT_EQ(::kill(run, SIGINT), 0);
  const int code = testing::WaitForExit(run, 30);
  ::kill(laser, SIGTERM);
  testing::WaitForExit(laser, 10);
  const std::string log = ReadFile(dir / "run.log");
  ASSERT_GE(seen, kSeen) << "the run wrote too few lines in 30 s: " << log;
  ASSERT_EQ(code, 0) << log;

  const std::string text = ReadFile(jsonl);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the last line is cut off";
  std::istringstream in(text);
  std::string line;
  long lines = 0;
  while (std::getline(in, line)) {
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(line)) << "line " << lines << ": " << line;
    ASSERT_TRUE(j.is_object());
    EXPECT_EQ(j.at("cycle").get<long>(), lines);
    EXPECT_TRUE(j.contains("tracks"));
    ++lines;
  }
  EXPECT_GE(lines, kSeen);
  const auto s = nlohmann::json::parse(ReadFile(summary));
  EXPECT_EQ(s.at("cycles").get<long>(), lines);
  EXPECT_EQ(s.at("interrupted"), true);
  EXPECT_GT(s.at("laser_seconds").get<double>(), 0.0);
  EXPECT_NE(log.find("interrupted after " + std::to_string(lines) + " cycles"), std::string::npos) << log;
}

// An uninterrupted run says so; '-' sends the JSON lines to stdout (and the summary, which
// stdout then cannot carry, to stderr).
TEST(RunCommandTest, DashWritesTheJsonLinesToStdout) {
  const auto dir = testing::ScratchDir("dash");
  const auto r = testing::RunLookout("run --scenario static --duration 1 --quiet --ptu emulator --jsonl - --summary '" +
                                     (dir / "s.json").string() + "' 2>'" + (dir / "err").string() +
                                     "'; exit $?");  // RunLookout's 2>&1 then applies to `exit`
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(r.output);
  std::string line;
  long lines = 0;
  while (std::getline(in, line)) {
    ASSERT_TRUE(nlohmann::json::accept(line)) << line;
    ++lines;
  }
  EXPECT_EQ(lines, 40);  // 1 s at 40 Hz, nothing else on stdout
  EXPECT_NE(ReadFile(dir / "err").find("\"cycles\": 40"), std::string::npos) << "no summary on stderr";
  const auto s = nlohmann::json::parse(ReadFile(dir / "s.json"));
  EXPECT_EQ(s.at("cycles"), 40);
  EXPECT_EQ(s.at("interrupted"), false);
}

// A bundle carries the settings a model was evaluated with: `run --bundle` decides exactly
// as the same model and settings given separately (a --config file and --model).
TEST(RunCommandTest, BundleGivesTheSameOutputsAsItsSettingsGivenSeparately) {
  const auto dir = testing::ScratchDir("bundle");
  const std::string settings =
      "laser: {resolution_m: 0.05, track_gate_m: 0.3}\n"
      "camera: {width: 480, fov_deg: 55}\n"
      "detector: {scale_step: 1.15, max_candidates: 2000}\n"
      "ptu: {speed_steps: 1500, acceleration_steps: 3000}\n"
      "pointing: {rule: predictive, th_u_px: 30, anticipation_s: 0.5}\n";
  WriteFileAtomically(dir / "settings.yml", settings);
  // The emulated PTU answers on a pseudo-terminal and the driver times out in real time:
  // on a starved machine (a soak beside it) a 200 ms reply timeout made the two runs'
  // ptu_ok differ. Neither timeout nor interval is a bundled setting, so both runs get
  // generous ones.
  const std::string machine = "laser: {scenario: moving}\nptu: {timeout_ms: 5000}\n";
  WriteFileAtomically(dir / "machine.yml", machine);
  WriteFileAtomically(dir / "robot.yml", settings + machine);
  const std::string model =
      (std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted_h992.lkm").string();
  ASSERT_EQ(testing::RunLookout("export --quiet --model '" + model + "' --config '" + (dir / "settings.yml").string() +
                                "' --output '" + (dir / "b.lkb").string() + "'").exit_code, 0);
  // With people in the frames when the crops are there, so that the detector's boxes count.
  const auto crops = testing::DataRoot() / "inria-person/pos_val.lst";
  const std::string common = " --duration 4 --quiet" +
      (std::filesystem::exists(crops) ? " --people-crops '" + crops.string() + "'" : std::string());
  const auto bundled = testing::RunLookout("run --config '" + (dir / "machine.yml").string() + "' --bundle '" +
                                           (dir / "b.lkb").string() + "'" + common +
                                           " --jsonl '" + (dir / "a.jsonl").string() + "' --summary '" +
                                           (dir / "a.json").string() + "'");
  ASSERT_EQ(bundled.exit_code, 0) << bundled.output;
  EXPECT_NE(bundled.output.find("note: bundle " + (dir / "b.lkb").string() + ": pointing.rule = predictive (was paper)"),
            std::string::npos) << bundled.output;
  const auto separate = testing::RunLookout("run --config '" + (dir / "robot.yml").string() + "' --model '" + model +
                                            "'" + common + " --jsonl '" + (dir / "b.jsonl").string() +
                                            "' --summary '" + (dir / "b.json").string() + "'");
  ASSERT_EQ(separate.exit_code, 0) << separate.output;
  EXPECT_EQ(ReadFile(dir / "a.jsonl"), ReadFile(dir / "b.jsonl"));  // every cycle, boxes included
  auto a = nlohmann::json::parse(ReadFile(dir / "a.json")), b = nlohmann::json::parse(ReadFile(dir / "b.json"));
  for (auto* s : {&a, &b})
    for (const char* k : {"wall_seconds", "laser_seconds", "camera_seconds", "detect_seconds", "realtime_factor", "notes"})
      s->erase(k);  // timings and the emulator's pseudo-terminal
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["rule"], "predictive");
  // The settings it printed are the bundle's, over the scenario's defaults.
  const auto printed = testing::RunLookout("run --scenario moving --print-config --bundle '" + (dir / "b.lkb").string() + "'");
  EXPECT_NE(printed.output.find("  th_u_px: 30 "), std::string::npos) << printed.output;
  EXPECT_NE(printed.output.find("  max_candidates: 2000 "), std::string::npos);
}

TEST(RunCommandTest, UsageErrorsExitWithTwo) {
  EXPECT_EQ(testing::RunLookout("run").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --rule sideways").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --config x.yml").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --bundle b.lkb --peer dt-svm").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("run --scenario static --bundle absent.lkb").exit_code, 1);
}

}  // namespace
}  // namespace lookout
