// `lookout detect` end to end with the shipped model: JSON lines, determinism across
// threads and runs, the rate line, and errors.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <set>
#include <tuple>
#include <sstream>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout {
namespace {

std::filesystem::path Model() {
  return std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models" / "inria_scene15_weighted.lkm";
}

std::filesystem::path Frames() {
  const auto dir = testing::ScratchDir("frames");
  cv::RNG rng(3);
  for (int i = 0; i < 3; ++i) {
    cv::Mat img(240, 320, CV_8UC3);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(img, img, {0, 0}, 2);
    for (int k = 0; k < 8; ++k)
      cv::rectangle(img, cv::Rect(rng.uniform(0, 300), rng.uniform(0, 120), 14, 110),
                    cv::Scalar::all(rng.uniform(0, 255)), cv::FILLED);
    cv::imwrite((dir / ("f" + std::to_string(i) + ".png")).string(), img);
  }
  std::ofstream(dir / "broken.png") << "not an image";
  return dir;
}

// The exact pyramid (--approximate-levels 0) in the next two tests: the shipped model
// accepts only a few windows of these noise frames, all at exact levels' scales
// (PedestrianDetectorTest holds the approximated default to the same thread independence).
TEST(DetectCommandTest, JsonLinesAreDeterministicAcrossThreadsAndRuns) {
  ASSERT_TRUE(std::filesystem::exists(Model())) << Model();
  const auto frames = Frames();
  const auto out = testing::ScratchDir("out");
  std::string jsonl[3];
  for (int run = 0; run < 3; ++run) {
    const auto j = out / ("d" + std::to_string(run) + ".jsonl");
    const auto r = testing::RunLookout("detect --model '" + Model().string() + "' --input '" +
                                       frames.string() + "' --jsonl '" + j.string() +
                                       "' --min-size 100 --approximate-levels 0 --threads " +
                                       (run == 1 ? "2" : "1"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // The broken file is reported and skipped; the last line is the rate.
    EXPECT_NE(r.output.find("broken.png: skipped"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("3 frames"), std::string::npos) << r.output;
    std::string last = r.output.substr(r.output.find_last_of('\n', r.output.size() - 2) + 1);
    EXPECT_TRUE(std::regex_match(last, std::regex("[0-9.]+ frames/s\n"))) << last;
    jsonl[run] = ReadFile(j);
  }
  EXPECT_EQ(jsonl[0], jsonl[1]);
  EXPECT_EQ(jsonl[0], jsonl[2]);
  std::istringstream lines(jsonl[0]);
  std::string line;
  int n = 0;
  size_t detections = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["frame"], n);
    EXPECT_EQ(j["width"], 320);
    for (const auto& d : j["detections"]) {
      // The window (64 x 128 scaled): people from 100 px, the window's aspect, inside the frame.
      const auto& w = d["window"];
      ASSERT_EQ(w.size(), 4u);
      EXPECT_GE(w[3].get<double>(), 100.0 * 0.99);
      EXPECT_NEAR(w[2].get<double>(), w[3].get<double>() / 2, 1.0);
      EXPECT_GE(w[0].get<double>(), 0.0);
      EXPECT_LE(w[0].get<double>() + w[2].get<double>(), 320.0 + 1e-6);
      // The reported box is the person in it (the default convention): the middle 0.75 of
      // the window's height, 0.41 as wide, about the window's centre. (The window is mapped
      // back by the level's rounded size, the person box by its exact factor: up to a
      // pixel apart.)
      EXPECT_NEAR(d["h"].get<double>(), 0.75 * w[3].get<double>(), 1.0);
      EXPECT_NEAR(d["w"].get<double>(), 0.41 * d["h"].get<double>(), 1e-6);
      EXPECT_NEAR(d["x"].get<double>() + d["w"].get<double>() / 2, w[0].get<double>() + w[2].get<double>() / 2, 1.0);
      EXPECT_NEAR(d["y"].get<double>() + d["h"].get<double>() / 2, w[1].get<double>() + w[3].get<double>() / 2, 1.0);
    }
    detections += j["detections"].size();
    ++n;
  }
  EXPECT_EQ(n, 3);
  // The loop above checks something: the upright bars of these frames draw detections
  // (4 with this model and seed).
  EXPECT_GT(detections, 0u);
}

// --weighted-score ranks the windows the weighted rule accepts; it never changes which
// windows those are. Without NMS the two scores give the same boxes with other scores.
// --jsonl -: the JSON lines, and only they, on stdout (the report lines go to stderr); the
// same lines as written to a file.
TEST(DetectCommandTest, DashWritesTheJsonLinesAloneToStdout) {
  const auto frames = Frames();
  const auto out = testing::ScratchDir("dash");
  const std::string args = "detect --model '" + Model().string() + "' --input '" + frames.string() +
                           "' --min-size 100 --threads 1 --jsonl ";
  const auto file = testing::RunLookout(args + "'" + (out / "d.jsonl").string() + "'");
  ASSERT_EQ(file.exit_code, 0) << file.output;
  const auto dash = testing::RunLookout(args + "- 2>'" + (out / "err").string() + "'; exit $?");
  ASSERT_EQ(dash.exit_code, 0) << dash.output;
  EXPECT_EQ(dash.output, ReadFile(out / "d.jsonl"));
  EXPECT_NE(ReadFile(out / "err").find("3 frames"), std::string::npos) << ReadFile(out / "err");
}

TEST(DetectCommandTest, WeightedScoreChangesTheRankingNotTheDecisions) {
  const auto frames = Frames();
  const auto out = testing::ScratchDir("score");
  nlohmann::json runs[2];
  const char* scores[2] = {"signed", "paper"};
  for (int i = 0; i < 2; ++i) {
    const auto j = out / (std::string(scores[i]) + ".jsonl");
    const auto r = testing::RunLookout("detect --model '" + Model().string() + "' --input '" +
                                       frames.string() + "' --jsonl '" + j.string() +
                                       "' --min-size 100 --approximate-levels 0 --nms none --weighted-score " +
                                       scores[i]);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find(std::string("weighted score: ") + scores[i]), std::string::npos) << r.output;
    std::istringstream lines(ReadFile(j));
    std::string line;
    while (std::getline(lines, line)) runs[i].push_back(nlohmann::json::parse(line));
  }
  ASSERT_EQ(runs[0].size(), 3u);
  ASSERT_EQ(runs[1].size(), 3u);
  size_t boxes = 0, differing = 0;
  for (int f = 0; f < 3; ++f) {
    const auto& a = runs[0][f]["detections"];
    const auto& b = runs[1][f]["detections"];
    ASSERT_EQ(a.size(), b.size()) << "frame " << f;
    // Same windows (compared as sets: the order follows the score).
    std::multiset<std::tuple<double, double, double, double>> sa, sb;
    for (const auto& d : a) sa.insert({d["x"].get<double>(), d["y"].get<double>(), d["w"].get<double>(), d["h"].get<double>()});
    for (const auto& d : b) sb.insert({d["x"].get<double>(), d["y"].get<double>(), d["w"].get<double>(), d["h"].get<double>()});
    EXPECT_EQ(sa, sb) << "frame " << f;
    std::multiset<double> ka, kb;
    for (const auto& d : a) ka.insert(d["score"].get<double>());
    for (const auto& d : b) kb.insert(d["score"].get<double>());
    differing += ka != kb;
    boxes += a.size();
  }
  ASSERT_GT(boxes, 0u) << "the test frames must hold windows the cascade accepts";
  EXPECT_GT(differing, 0u);
  // Bad names, and a score for a cascade evaluated by the classical rule, are usage errors.
  const std::string input = " --input '" + frames.string() + "'";
  auto r = testing::RunLookout("detect --model '" + Model().string() + "'" + input + " --weighted-score sideways");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sideways"), std::string::npos) << r.output;
  r = testing::RunLookout("detect --model '" + Model().string() + "'" + input + " --rule classical --weighted-score paper");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("classical rule"), std::string::npos) << r.output;
}

// --save-frames: the chosen frames of a video, annotated, as JPEG beside detections.avi;
// a bad list or no --out is a usage error.
TEST(DetectCommandTest, SaveFramesWritesTheChosenFramesOfAVideo) {
  const auto dir = testing::ScratchDir("video");
  const std::string video = (dir / "v.avi").string();
  {
    cv::VideoWriter w(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {320, 240});
    ASSERT_TRUE(w.isOpened());
    cv::RNG rng(4);
    for (int i = 0; i < 5; ++i) {
      cv::Mat img(240, 320, CV_8UC3);
      rng.fill(img, cv::RNG::UNIFORM, 0, 256);
      w.write(img);
    }
  }
  const std::string args = "detect --model '" + Model().string() + "' --input '" + video +
                           "' --threads 1 --out '" + (dir / "out").string() + "'";
  const auto r = testing::RunLookout(args + " --save-frames 1,3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "detections.avi"));
  EXPECT_FALSE(cv::imread((dir / "out" / "frame_000001.det.jpg").string()).empty());
  EXPECT_EQ(cv::imread((dir / "out" / "frame_000003.det.jpg").string()).size(), cv::Size(320, 240));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "frame_000000.det.jpg"));
  const auto bad = testing::RunLookout(args + " --save-frames 1,x");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("'x' is not a frame number"), std::string::npos) << bad.output;
  EXPECT_EQ(testing::RunLookout("detect --input '" + video + "' --save-frames 1").exit_code, 2);
}

TEST(DetectCommandTest, BadModelOrInputFailsNamingIt) {
  const auto dir = testing::ScratchDir("bad");
  WriteFileAtomically(dir / "fake.lkm", std::string_view("LOOKOUT-CASCADE-MODEL 99\n"));
  cv::imwrite((dir / "a.png").string(), cv::Mat(200, 200, CV_8UC3, cv::Scalar::all(7)));
  auto r = testing::RunLookout("detect --model '" + (dir / "fake.lkm").string() + "' --input '" +
                               (dir / "a.png").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("fake.lkm"), std::string::npos) << r.output;
  r = testing::RunLookout("detect --model '" + Model().string() + "' --input '" +
                          (dir / "nothing-here.avi").string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("nothing-here.avi"), std::string::npos) << r.output;
  r = testing::RunLookout("detect --model '" + Model().string() + "' --input x --stride 12");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("stride"), std::string::npos) << r.output;
  r = testing::RunLookout("detect --input x --size 572by434");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace lookout
