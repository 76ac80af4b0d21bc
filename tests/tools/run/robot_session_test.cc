#include "tools/run/robot_session.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "common/atomic_file.h"
#include "datasets/simulator.h"
#include "detect/devices/emulation/hokuyo_emulator.h"
#include "tests/test_support.h"

namespace lookout::run {
namespace {

// A real log's scans carry the recording's epoch time: the loop (and the emulated unit on
// the laser's clock) runs on it and ends with the log.
TEST(RobotSessionTest, LogSourceWithEpochTimestampsRunsToItsEnd) {
  const auto dir = testing::ScratchDir("log");
  std::string log;
  for (int k = 0; k < 30; ++k) {
    log += "ROBOTLASER1 0 -1.570796 3.141593 0.017453 30.0 0.01 0 181";
    for (int i = 0; i < 181; ++i) log += " " + std::to_string(4.0 + 0.01 * (i % 7) + (k > 15 && i == 90 ? -1.5 : 0.0));
    log += " 0 0 0 0 0 0 0 0 0 0 0 0 " + std::to_string(1483992048.5 + 0.1 * k) + " host 0\n";
  }
  WriteFileAtomically(dir / "epoch.robotlaser1.log", log);
  WriteFileAtomically(dir / "robot.yml", "laser: {source: log, log: '" + (dir / "epoch.robotlaser1.log").string() +
                                             "', rate_hz: 10}\ncamera: {source: none}\ndetector: {peer: none}\n");
  const auto r = testing::RunLookout("run --config '" + (dir / "robot.yml").string() + "' --quiet --summary '" +
                                     (dir / "s.json").string() + "' --jsonl '" + (dir / "c.jsonl").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(ReadFile(dir / "s.json").find("\"cycles\": 30"), std::string::npos) << ReadFile(dir / "s.json");
  const std::string lines = ReadFile(dir / "c.jsonl");
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 30);
  EXPECT_NE(lines.find("\"t\":1483992048.5"), std::string::npos) << lines.substr(0, 300);
}

// laser.source hokuyo: the runtime on a live UTM-30LX, here the emulated one on a
// pseudo-terminal serving the static scenario's scans in real time. The walker is tracked
// from the streamed scans. The run ends after 40 scans handled (a count: a slow host, e.g.
// under the sanitizers, skips more of the streamed scans (the driver keeps the newest) but
// handles as many), with 60 s of laser time as a generous deadline.
TEST(RobotSessionTest, HokuyoSourceRunsOnTheStreamedScans) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kStatic;
  so.duration_s = 120;
  datasets::Simulator sim(so);
  std::mutex mu;
  devices::HokuyoEmulatorOptions eo;
  eo.source = [&](double, LaserScan* scan) {
    std::lock_guard lock(mu);
    datasets::SimulatedScan s;
    if (!sim.Next(&s)) return false;
    *scan = s.scan;
    return true;
  };
  devices::HokuyoEmulator emulator(eo);
  emulator.Start();
  RobotConfig c;
  c.laser_source = "hokuyo";
  c.hokuyo.device = emulator.slave_path();
  c.simulator.duration_s = 60.0;  // the deadline
  c.live.max_scans = 40;           // the condition
  c.camera_source = "none";
  c.detector_peer = "none";
  const auto dir = testing::ScratchDir("hokuyo");
  c.json = (dir / "c.jsonl").string();
  const SessionResult r = RunRobotSession(c);
  emulator.Stop();
  EXPECT_EQ(r.summary.cycles, 40);
  const std::string lines = ReadFile(dir / "c.jsonl");
  EXPECT_NE(lines.find("\"tracks\":[{"), std::string::npos) << "no track from the streamed scans";
  // One cycle per streamed scan, none handled twice: the scans' times strictly increase,
  // and they span at least the 39 scan periods between the first and the last.
  std::vector<double> times;
  std::istringstream in(lines);
  for (std::string line; std::getline(in, line);) times.push_back(nlohmann::json::parse(line).at("t").get<double>());
  ASSERT_EQ(times.size(), 40u);
  for (size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]) << i;
  EXPECT_GE(times.back() - times.front(), 39 * 0.025 * 0.9);
  std::string notes;
  for (const auto& n : r.notes) notes += n + "\n";
  EXPECT_NE(notes.find("UTM-30LX (SCIP 2.0) on " + c.hokuyo.device), std::string::npos) << notes;
  EXPECT_NE(notes.find(" 0 checksum errors"), std::string::npos) << notes;
}

// `lookout run` and `lookout detect` construct the same detector class: on the same frame,
// with detect's flags set to the runtime's options, they report the same boxes.
TEST(RobotSessionTest, RuntimeDetectorFindsTheBoxesOfLookoutDetect) {
  LOOKOUT_REQUIRE_DATA("pennfudan/PennFudanPed/JPEGImages/FudanPed00001.jpg");
  const auto frame_path = testing::DataRoot() / "pennfudan/PennFudanPed/JPEGImages/FudanPed00001.jpg";
  const auto model = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted_h992.lkm";
  RobotConfig config;
  config.detector_model = model.string();
  config.detector.scale_step = 1.1;
  const auto detector = MakeRuntimeDetector(config);
  ASSERT_TRUE(detector.has_value());
  const cv::Mat frame = cv::imread(frame_path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(frame.empty());
  const auto runtime = detector->Detect(frame);
  ASSERT_FALSE(runtime.empty()) << "the runtime detector finds nobody in " << frame_path;

  const auto dir = testing::ScratchDir("detect");
  const auto r = testing::RunLookout("detect --input " + frame_path.string() + " --model " + model.string() +
                                     " --scale-step 1.1 --first-scale 1.3 --interpolation area --max-candidates 5000 --box person" +
                                     " --threads 1 --jsonl " + (dir / "d.jsonl").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto line = nlohmann::json::parse(ReadFile(dir / "d.jsonl"));
  const auto& dets = line.at("detections");
  ASSERT_EQ(dets.size(), runtime.size());
  for (size_t i = 0; i < runtime.size(); ++i) {
    EXPECT_EQ(dets[i].at("x").get<double>(), runtime[i].box.x) << i;
    EXPECT_EQ(dets[i].at("y").get<double>(), runtime[i].box.y) << i;
    EXPECT_EQ(dets[i].at("w").get<double>(), runtime[i].box.width) << i;
    EXPECT_EQ(dets[i].at("h").get<double>(), runtime[i].box.height) << i;
    EXPECT_EQ(dets[i].at("score").get<float>(), runtime[i].score) << i;
  }
}

// The cycle lines carry each detector box with the window it came from (issue 14's box
// convention): `boxes` are the INRIA H96 person boxes, `windows` (same order) the detector's
// 64 x 128 windows they sit in.
TEST(RobotSessionTest, CycleLinesGiveEachBoxItsWindow) {
  LOOKOUT_REQUIRE_DATA("inria-person/pos_val.lst");
  RobotConfig c;
  c.simulator.duration_s = 4.0;
  c.people_crops = (testing::DataRoot() / "inria-person/pos_val.lst").string();
  const auto dir = testing::ScratchDir("windows");
  c.json = (dir / "c.jsonl").string();
  RunRobotSession(c);
  std::istringstream in(ReadFile(dir / "c.jsonl"));
  int boxes = 0;
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    if (!j.at("camera_frame").get<bool>()) continue;
    const auto& b = j.at("boxes");
    const auto& w = j.at("windows");
    ASSERT_EQ(b.size(), w.size()) << line.substr(0, 200);
    for (size_t i = 0; i < b.size(); ++i, ++boxes) {
      const double bx = b[i][0], by = b[i][1], bw = b[i][2], bh = b[i][3];
      const double wx = w[i][0], wy = w[i][1], ww = w[i][2], wh = w[i][3];
      // Integer pixels, each mapped back from the laser-guided patch (up to ~3 image pixels a
      // patch pixel): 2 pixels plus 3 % of the window.
      const double tol = 2.0 + 0.03 * wh;
      EXPECT_NEAR(ww, wh / 2, tol);        // the 64 x 128 window
      EXPECT_NEAR(bh, 0.75 * wh, tol);     // the person: the middle 0.75 of its height,
      EXPECT_NEAR(bw, 0.41 * bh, tol);     // 0.41 as wide,
      EXPECT_NEAR(bx + bw / 2, wx + ww / 2, tol);  // about the window's centre
      EXPECT_NEAR(by + bh / 2, wy + wh / 2, tol);
      EXPECT_GT(wh, 0.0);
    }
  }
  EXPECT_GT(boxes, 0) << "the simulated camera's people were never detected";
}

TEST(RobotSessionTest, NoModelAndPeerNoneMeansNoDetector) {
  RobotConfig config;
  config.detector_peer = "none";
  EXPECT_FALSE(MakeRuntimeDetector(config).has_value());
  config.detector_peer = "opencv-default";
  const auto peer = MakeRuntimeDetector(config);
  ASSERT_TRUE(peer.has_value());
  EXPECT_EQ(peer->scorer().Name(), "opencv-default");
  EXPECT_EQ(peer->options().first_scale, 1.3);
  EXPECT_EQ(peer->options().box, vision::BoxConvention::kPersonInWindow);
  config.detector_model = (testing::ScratchDir("m") / "absent.lkm").string();
  EXPECT_THROW(MakeRuntimeDetector(config), std::exception);
}

}  // namespace
}  // namespace lookout::run
