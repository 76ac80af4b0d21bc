// `lookout eval` end to end on small datasets the test writes itself.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "common/atomic_file.h"
#include "datasets/window_sampler.h"
#include "hogcore/image_pyramid.h"
#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

cv::Mat Noise(int w, int h, uint32_t seed) {
  cv::Mat m(h, w, CV_8UC3);
  cv::RNG(seed).fill(m, cv::RNG::UNIFORM, 0, 255);
  return m;
}

// Runs `command` (which writes its --json to `json`) and expects the JSON of `earlier`,
// the seconds apart.
void ExpectSameRunWithOneThread(const std::string& command, const std::filesystem::path& json,
                                nlohmann::json earlier) {
  const auto again = testing::RunLookout(command);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  auto j = nlohmann::json::parse(ReadFile(json));
  j.erase("seconds");
  earlier.erase("seconds");
  EXPECT_EQ(j, earlier);
}

std::filesystem::path WriteWindowSet() {
  const auto dir = testing::ScratchDir("set");
  std::ofstream pos(dir / "pos.lst"), neg(dir / "neg.lst");
  for (int i = 0; i < 3; ++i) {
    cv::imwrite((dir / ("p" + std::to_string(i) + ".png")).string(), Noise(96, 160, i));
    pos << "p" << i << ".png\n";
  }
  for (int i = 0; i < 2; ++i) {
    cv::imwrite((dir / ("n" + std::to_string(i) + ".png")).string(), Noise(200, 200, 5 + i));
    neg << "n" << i << ".png\n";
  }
  neg << "no_such_image.png\n";
  return dir;
}

TEST(EvalCommandTest, WindowLevelWritesJsonPlotAndCsv) {
  const auto d = WriteWindowSet();
  const auto r = testing::RunLookout(
      "eval --peer opencv-default --pos-list " + (d / "pos.lst").string() + " --pos-root " +
      d.string() + " --neg-list " + (d / "neg.lst").string() + " --neg-root " + d.string() +
      " --json " + (d / "r.json").string() + " --plot " + (d / "det.png").string() +
      " --threads 2 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no_such_image.png (list line 3)"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(ReadFile(d / "r.json"));
  EXPECT_EQ(j["positives"], 3);
  EXPECT_EQ(j["images"], 2);
  EXPECT_EQ(j["skipped_images"], 1);
  EXPECT_EQ(j["negative_windows"],
            2 * hog::CountPyramidWindows({200, 200}, hog::HogOptions::OpenCvCompatible(), kProtocolPyramid));
  // A stricter FPPW never lowers the miss rate.
  double previous = 0.0;
  for (const char* k : {"1e-2", "1e-3", "1e-4", "1e-5"}) {
    ASSERT_TRUE(j["miss_rate_at_fppw"][k].is_number()) << k;
    const double mr = j["miss_rate_at_fppw"][k].get<double>();
    EXPECT_GE(mr, previous) << k;
    EXPECT_LE(mr, 1.0) << k;
    previous = mr;
  }
  // 2 x 3,000-odd windows: 1e-2 and 1e-3 are reachable, 1e-4 and 1e-5 are not.
  EXPECT_EQ(j["unreachable_fppw"], nlohmann::json::array({"1e-4", "1e-5"}));
  // The DET curve: FPPW rises, the miss rate falls, along the points; it starts at the
  // strictest threshold and ends having accepted everything (miss rate 0).
  const auto& curve = j["det_curve"];
  ASSERT_GE(curve.size(), 2u);
  for (size_t i = 1; i < curve.size(); ++i) {
    EXPECT_GE(curve[i][0].get<double>(), curve[i - 1][0].get<double>()) << i;
    EXPECT_LE(curve[i][1].get<double>(), curve[i - 1][1].get<double>()) << i;
  }
  EXPECT_EQ(curve.back()[1].get<double>(), 0.0);
  EXPECT_FALSE(cv::imread((d / "det.png").string()).empty());
  EXPECT_TRUE(std::filesystem::exists(d / "det.csv"));
  // Exactly reproducible, whatever the thread count.
  ExpectSameRunWithOneThread(
      "eval --peer opencv-default --pos-list " + (d / "pos.lst").string() + " --pos-root " +
      d.string() + " --neg-list " + (d / "neg.lst").string() + " --neg-root " + d.string() +
      " --json " + (d / "r1.json").string() + " --threads 1 --quiet", d / "r1.json", j);
}

TEST(EvalCommandTest, ImageLevelOnAnnotationFile) {
  const auto d = testing::ScratchDir("img");
  cv::imwrite((d / "a.png").string(), Noise(160, 200, 1));
  std::ofstream(d / "a.csv") << "image,x,y,width,height,label\na.png,40,40,40,100,person\n"
                                "b.png,,,,,\n";
  const auto r = testing::RunLookout("eval --peer opencv-default --annotations " +
                                     (d / "a.csv").string() + " --json " +
                                     (d / "r.json").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(ReadFile(d / "r.json"));
  EXPECT_EQ(j["images"], 1);  // b.png is missing: reported, counted, left out
  EXPECT_EQ(j["skipped_images"], 1);
  EXPECT_EQ(j["positives"], 1);
  EXPECT_EQ(j["detections"].get<int64_t>(), j["true_positives"].get<int64_t>() +
                                                j["false_positives"].get<int64_t>() +
                                                j["ignored_detections"].get<int64_t>());
  EXPECT_LE(j["true_positives"].get<int64_t>(), 1);
  // Noise has no person: the detections the curve counts raise FPPI and never the recall
  // beyond the one person; FPPI is over 1 image.
  const auto& curve = j["det_curve"];
  ASSERT_FALSE(curve.empty());
  for (size_t i = 1; i < curve.size(); ++i) {
    EXPECT_GE(curve[i][0].get<double>(), curve[i - 1][0].get<double>()) << i;
    EXPECT_LE(curve[i][1].get<double>(), curve[i - 1][1].get<double>()) << i;
  }
  EXPECT_DOUBLE_EQ(curve.back()[0].get<double>(), double(j["false_positives"].get<int64_t>()));
  // The log-average miss rate is the geometric mean of the 9 reference points' miss rates.
  const auto& ref = j["reference_points"];
  ASSERT_EQ(ref.size(), 9u);
  double log_sum = 0;
  for (const auto& p : ref) log_sum += std::log(std::max(1e-10, p[1].get<double>()));
  EXPECT_NEAR(j["log_average_miss_rate"].get<double>(), std::exp(log_sum / 9), 1e-12);
  // The contract's keys (issue 14), each the reference point at that FPPI.
  for (const char* k : {"1e-2", "1e-1", "1"}) EXPECT_TRUE(j["miss_rate_at_fppi"].contains(k)) << k;
  EXPECT_EQ(j["miss_rate_at_fppi"]["1"], ref[8][1]);
  EXPECT_EQ(j["miss_rate_at_fppi"]["1e-2"], ref[0][1]);
  EXPECT_EQ(j["min_height"], 50);  // the reasonable subset by default
  EXPECT_EQ(j["pyramid"]["interpolation"], "area");
  const auto bad = testing::RunLookout("eval --peer opencv-default --annotations " +
                                       (d / "a.csv").string() + " --interpolation cubic --quiet");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--interpolation 'cubic'"), std::string::npos) << bad.output;
  // The same ground truth as a PASCAL v1 list (boxes counted from (1, 1), as Penn-Fudan's)
  // gives the same evaluation.
  std::ofstream(d / "a.txt") << "Image filename : \"a.png\"\n# Top left pixel co-ordinates : (1, 1)\n"
                                "Bounding box for object 1 \"PASperson\" (Xmin, Ymin) - (Xmax, Ymax) : "
                                "(41, 41) - (80, 140)\n";
  std::ofstream(d / "b.txt") << "Image filename : \"b.png\"\n";
  std::ofstream(d / "a.lst") << "a.txt\nb.txt\n";
  const auto lst = testing::RunLookout("eval --peer opencv-default --annotations " +
                                       (d / "a.lst").string() + " --json " + (d / "lst.json").string() +
                                       " --quiet");
  ASSERT_EQ(lst.exit_code, 0) << lst.output;
  auto jl = nlohmann::json::parse(ReadFile(d / "lst.json"));
  for (const char* k : {"log_average_miss_rate", "miss_rate_at_fppi", "det_curve", "images", "positives",
                        "true_positives", "false_positives"})
    EXPECT_EQ(jl[k], j[k]) << k;
  // Exactly reproducible, whatever the thread count.
  ExpectSameRunWithOneThread("eval --peer opencv-default --annotations " +
                                         (d / "a.csv").string() + " --json " +
                                         (d / "r1.json").string() + " --threads 1 --quiet", d / "r1.json", j);
}

// A hand-computed case: one person, no detector output beyond a score floor above every
// window: no detection, miss rate 1 everywhere, LAMR 1.
TEST(EvalCommandTest, ImageLevelWithNoDetectionMissesEveryone) {
  const auto d = testing::ScratchDir("none");
  cv::imwrite((d / "a.png").string(), Noise(160, 200, 2));
  std::ofstream(d / "a.csv") << "image,x,y,width,height,label\na.png,40,40,40,100,person\n";
  const auto r = testing::RunLookout("eval --peer opencv-default --annotations " + (d / "a.csv").string() +
                                     " --min-score 1e9 --json " + (d / "r.json").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(ReadFile(d / "r.json"));
  EXPECT_EQ(j["detections"], 0);
  EXPECT_EQ(j["true_positives"], 0);
  EXPECT_EQ(j["log_average_miss_rate"].get<double>(), 1.0);
  for (const auto& p : j["reference_points"]) EXPECT_EQ(p[1].get<double>(), 1.0);
}

// --weighted-score reaches the cascade's evaluator: the JSON names the score the scorer
// uses (null for a peer) and the paper score's curve says so; misuse is a usage error.
TEST(EvalCommandTest, WeightedScoreIsTheEvaluatorsAndMisuseIsAUsageError) {
  const auto d = WriteWindowSet();
  const std::filesystem::path models = std::filesystem::path(LOOKOUT_SOURCE_DIR) / "models";
  const std::string lists = " --pos-list " + (d / "pos.lst").string() + " --pos-root " +
                            d.string() + " --neg-list " + (d / "neg.lst").string() +
                            " --neg-root " + d.string() + " --quiet --threads 1";
  const std::string weighted = " --model '" + (models / "inria_scene15_weighted.lkm").string() + "'";
  for (const std::string score : {"", "signed", "paper"}) {
    const auto json = d / ("w" + score + ".json");
    const auto r = testing::RunLookout("eval" + weighted + lists + " --json " + json.string() +
                                       (score.empty() ? "" : " --weighted-score " + score));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(ReadFile(json));
    EXPECT_EQ(j["weighted_score"], score.empty() ? "signed" : score);
    EXPECT_EQ(j["label"].get<std::string>().find("paper score") != std::string::npos, score == "paper");
  }
  const auto peer = d / "peer.json";
  ASSERT_EQ(testing::RunLookout("eval --peer opencv-default" + lists + " --json " + peer.string()).exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(ReadFile(peer))["weighted_score"].is_null());

  auto r = testing::RunLookout("eval" + weighted + lists + " --weighted-score sideways");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("sideways"), std::string::npos) << r.output;
  r = testing::RunLookout("eval --peer opencv-default" + lists + " --weighted-score paper");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--weighted-score goes with --model"), std::string::npos) << r.output;
  r = testing::RunLookout("eval --model '" + (models / "inria_scene15_cascade.lkm").string() + "'" + lists +
                          " --weighted-score paper");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("inria_scene15_cascade.lkm holds a classical cascade"), std::string::npos) << r.output;
}

TEST(EvalCommandTest, UsageErrorsAndUnreadableModels) {
  const auto d = WriteWindowSet();
  const std::string lists = " --pos-list " + (d / "pos.lst").string() + " --pos-root " +
                            d.string() + " --neg-list " + (d / "neg.lst").string() +
                            " --neg-root " + d.string();
  EXPECT_EQ(testing::RunLookout("eval" + lists).exit_code, 2);
  EXPECT_EQ(testing::RunLookout("eval --peer nobody" + lists).exit_code, 2);
  EXPECT_EQ(testing::RunLookout("eval --peer dt-svm --model m.lkm" + lists).exit_code, 2);
  EXPECT_EQ(testing::RunLookout("eval --peer dt-svm --pos-list x").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("eval --peer dt-svm --bogus 1" + lists).exit_code, 2);
  const auto m = testing::RunLookout("eval --model no-such-cascade.lkm" + lists);
  EXPECT_EQ(m.exit_code, 1);
  EXPECT_NE(m.output.find("no-such-cascade.lkm"), std::string::npos) << m.output;
  const auto notmodel = testing::RunLookout("eval --model " + (d / "pos.lst").string() + lists);
  EXPECT_EQ(notmodel.exit_code, 1);
  EXPECT_NE(notmodel.output.find("pos.lst"), std::string::npos) << notmodel.output;
  const auto bad = testing::RunLookout("eval --peer dt-svm --peer-model " + (d / "pos.lst").string() + lists);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("pos.lst:1:"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace lookout::datasets
