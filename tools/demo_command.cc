// `lookout demo`: the main job on built-in defaults, what the README's first command runs.
// Each stage writes its pictures and a line of summary under --out.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>

#include "cascade/model_file.h"
#include "common/atomic_file.h"
#include "common/image_file.h"
#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/scorer_factory.h"
#include "tools/run/robot_config.h"
#include "tools/run/robot_session.h"
#include "detect/vision/pedestrian_detector.h"
#include "tools/detector_flags.h"
#include "hogcore/hog_extractor.h"
#include "hogcore/hog_render.h"
#include "tools/command.h"

namespace {

using lookout::WriteImageAtomically;

// Stage 1: HOG of one frame of the video, as a picture of its cell histograms.
void HogStage(const std::string& video, const std::filesystem::path& out) {
  cv::VideoCapture cap(video);
  cv::Mat frame;
  for (int i = 0; i < 30 && cap.isOpened(); ++i) cap.read(frame);
  if (frame.empty()) throw std::runtime_error(video + ": cannot read a frame (install opencv-doc)");
  cv::resize(frame, frame, {572, 434});
  const lookout::hog::HogExtractor hog;
  const cv::Mat cells = hog.CellHistograms(frame);
  const cv::Mat glyphs = lookout::hog::RenderCellHistograms(cells, hog.options().bins, {8, 0.6f});
  cv::Mat left = frame(cv::Rect(0, 0, glyphs.cols, glyphs.rows)).clone(), both;
  cv::hconcat(left, glyphs, both);
  WriteImageAtomically(out / "hog_cells.png", both);
  const auto grid = hog.Compute(frame);
  std::printf("hog: frame 30 of %s at 572x434: %d x %d cells, %d x %d windows of 64x128 "
              "-> %s\n",
              video.c_str(), grid.cells_x(), grid.cells_y(), grid.windows_x(), grid.windows_y(),
              (out / "hog_cells.png").c_str());
}

// Stage 2: the shipped model on the first frames of the video at the paper's 572x434,
// one thread: an annotated video, a few annotated stills and the rate.
nlohmann::json DetectStage(const std::string& video, const std::filesystem::path& out, int frames) {
  const auto model_path = lookout::scoring::FindShippedModel(lookout::tools::kDefaultModelFile);
  const lookout::cascade::Model model = lookout::cascade::LoadModel(model_path);
  // vtest.avi's people are 60-90 px tall at 572x434, below the 128-px window: look for
  // people from 72 px (the first level is upsampled 1.78x). The model's own rule and
  // operating point, and the detector's greedy NMS, as `lookout detect --min-size 72`
  // (docs/DETECTION.md shows these frames).
  lookout::vision::DetectorOptions options;
  options.min_object_height = 72;
  std::shared_ptr<const lookout::scoring::WindowScorer> scorer;
  if (model.weighted)
    scorer = std::make_shared<lookout::scoring::CascadeWindowScorer>(*model.weighted, model_path.stem().string());
  else
    scorer = std::make_shared<lookout::scoring::CascadeWindowScorer>(model.classical, model_path.stem().string());
  const lookout::vision::PedestrianDetector detector(scorer, options);
  cv::VideoCapture cap(video);
  cv::VideoWriter writer;
  const auto avi = (out / "detections.avi").string();
  cv::Mat frame;
  int n = 0;
  int64_t dets = 0;
  double detect_s = 0;
  while (n < frames && cap.read(frame)) {
    cv::resize(frame, frame, {572, 434}, 0, 0, cv::INTER_AREA);
    const auto t0 = std::chrono::steady_clock::now();
    const auto found = detector.Detect(frame);
    detect_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    dets += int64_t(found.size());
    for (const auto& d : found) cv::rectangle(frame, d.box, cv::Scalar(0, 255, 0), 2);
    if (!writer.isOpened() &&
        !writer.open(avi, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, frame.size()))
      throw std::runtime_error(avi + ": cannot open video for writing");
    writer.write(frame);
    if (n % 50 == 0) WriteImageAtomically(out / ("detections_" + std::to_string(n) + ".png"), frame);
    ++n;
  }
  if (n == 0) throw std::runtime_error(video + ": no frame");
  std::printf("detect: %d frames of %s at 572x434 with %s: %lld detections, %.1f frames/s "
              "(1 thread, %s rule, people from 72 px) -> %s\n",
              n, video.c_str(), model_path.filename().c_str(), (long long)dets, n / detect_s,
              model.weighted ? "weighted" : "classical", avi.c_str());
  return {{"model", model_path.string()}, {"frames", n}, {"detections", dets},
          {"frames_per_second", n / detect_s}, {"video", avi}};
}

// Stage 3: the robot loop on the simulated paper scenarios, emulated PTU, shipped model.
nlohmann::json RunStage(const std::string& scenario, const std::filesystem::path& out,
                        const std::string& crops) {
  lookout::run::RobotConfig c = lookout::run::SimulatedRobot(scenario);
  c.people_crops = crops;
  c.runtime.planner.rule = lookout::pointing::PointingRule::kPredictive;
  c.render = (out / ("run_" + scenario)).string();
  c.summary = (out / ("run_" + scenario + ".summary.json")).string();
  c.json = (out / ("run_" + scenario + ".jsonl")).string();
  c.Validate();
  const auto r = lookout::run::RunRobotSession(c);
  std::printf("run %s: %d cycles, target correct %.3f, in view %.3f, realtime x%.2f -> %s\n",
              scenario.c_str(), r.summary_json.value("cycles", 0),
              r.summary_json.value("target_correct_fraction", 0.0),
              r.summary_json.value("target_in_view_fraction", 0.0),
              r.summary_json.value("realtime_factor", 0.0), c.render.c_str());
  for (const auto& note : r.notes) std::printf("  note: %s\n", note.c_str());
  return r.summary_json;
}

}  // namespace

LOOKOUT_COMMAND(Demo, "demo", "the main job on built-in defaults (what the README runs)") {
  namespace po = lookout::tools::po;
  std::string video, out;
  po::options_description opts("options");
  opts.add_options()
      ("video", po::value(&video)->default_value("/usr/share/doc/opencv-doc/examples/data/vtest.avi"),
       "FILE: camera video (Debian's opencv-doc sample)")
      ("out", po::value(&out)->default_value("demo-out"), "DIR: folder for pictures and summaries")
      ("frames", po::value<int>()->default_value(200), "video frames to run the detector on [frames]")
      ("people-crops", po::value<std::string>()->default_value(""),
       "FILE: person crop list for the simulated camera (default: the shared val crops if present)");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "demo [--out DIR] [--frames N] [--people-crops LIST]", opts, vm)) return 0;
  if (vm["frames"].as<int>() < 1) throw lookout::tools::UsageError("--frames must be >= 1");
  std::filesystem::create_directories(out);
  std::string crops = vm["people-crops"].as<std::string>();
  if (crops.empty()) {
    const char* env = std::getenv("LOOKOUT_DATA");
    const std::filesystem::path data = env && *env ? env : "../shared/datasets";
    if (std::filesystem::exists(data / "inria-person" / "pos_val.lst"))
      crops = (data / "inria-person" / "pos_val.lst").string();
  }
  nlohmann::json summary;
  HogStage(video, out);
  summary["detect"] = DetectStage(video, out, vm["frames"].as<int>());
  for (const std::string scenario : {"static", "moving"})
    summary["run_" + scenario] = RunStage(scenario, out, crops);
  lookout::WriteFileAtomically(std::filesystem::path(out) / "summary.json", summary.dump(2) + "\n");
  std::printf("summary: %s\n", (std::filesystem::path(out) / "summary.json").c_str());
  return 0;
}
