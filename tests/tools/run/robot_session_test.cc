#include "tools/run/robot_session.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::run {
namespace {

// `lookout run` and `lookout detect` construct the same detector class: on the same frame,
// with detect's flags set to the runtime's options, they report the same boxes.
TEST(RobotSessionTest, RuntimeDetectorFindsTheBoxesOfLookoutDetect) {
  LOOKOUT_REQUIRE_DATA("pennfudan/PennFudanPed/JPEGImages/FudanPed00001.jpg");
  const auto frame_path = testing::DataRoot() / "pennfudan/PennFudanPed/JPEGImages/FudanPed00001.jpg";
  const auto model = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted_h992.lkm";
  RobotConfig config;
  config.detector_model = model.string();
  config.scale_step = 1.1;
  const auto detector = MakeRuntimeDetector(config);
  ASSERT_TRUE(detector.has_value());
  const cv::Mat frame = cv::imread(frame_path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(frame.empty());
  const auto runtime = detector->Detect(frame);
  ASSERT_FALSE(runtime.empty()) << "the runtime detector finds nobody in " << frame_path;

  const auto dir = testing::ScratchDir("detect");
  const auto r = testing::RunLookout("detect --input " + frame_path.string() + " --model " + model.string() +
                                     " --scale-step 1.1 --min-size " + std::to_string(kRuntimeMinObjectHeight) +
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

TEST(RobotSessionTest, NoModelAndPeerNoneMeansNoDetector) {
  RobotConfig config;
  config.detector_peer = "none";
  EXPECT_FALSE(MakeRuntimeDetector(config).has_value());
  config.detector_peer = "opencv-default";
  const auto peer = MakeRuntimeDetector(config);
  ASSERT_TRUE(peer.has_value());
  EXPECT_EQ(peer->scorer().Name(), "opencv-default");
  EXPECT_EQ(peer->options().min_object_height, kRuntimeMinObjectHeight);
  config.detector_model = (testing::ScratchDir("m") / "absent.lkm").string();
  EXPECT_THROW(MakeRuntimeDetector(config), std::exception);
}

}  // namespace
}  // namespace lookout::run
