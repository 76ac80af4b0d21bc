// `lookout bench detect`: frames of vtest.avi resized to 572x434, stride 8, scale step
// 1.05: lookout's weighted and classical cascades against cv::HOGDescriptor's
// detectMultiScale with the default people detector, same frames, same run, 1 and 2
// threads. Median frames per second of each, the ratios, and where each rule rejects.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cascade/scoring/cascade_window_scorer.h"
#include "hogcore/simd_target.h"
#include "tools/command.h"
#include "tools/detector_flags.h"
#include "tools/hog_flags.h"

namespace {

double MedianFps(const std::vector<cv::Mat>& frames, const std::function<void(const cv::Mat&)>& fn) {
  fn(frames.front());  // warm-up (buffers, caches)
  std::vector<double> t;
  for (const auto& f : frames) {
    const auto a = std::chrono::steady_clock::now();
    fn(f);
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return 1.0 / t[t.size() / 2];
}

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  size_t a = 0;
  while (a <= s.size()) {
    const size_t b = std::min(s.find(',', a), s.size());
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

std::vector<int> ParseThreadCounts(const std::string& s) {
  std::vector<int> out;
  for (const std::string& t : SplitCommas(s)) {
    size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != t.size() || n < 1)
      throw lookout::tools::UsageError("--thread-counts: '" + t + "' is not a thread count >= 1");
    out.push_back(n);
  }
  if (out.empty()) throw lookout::tools::UsageError("--thread-counts: empty list");
  return out;
}

}  // namespace

LOOKOUT_COMMAND(BenchDetect, "bench detect",
                "runtime detector fps vs cv::HOGDescriptor::detectMultiScale (572x434)") {
  namespace po = lookout::tools::po;
  std::string video, size, thread_list, detectors;
  int nframes = 0;
  bool phases = false;
  po::options_description opts("options");
  opts.add_options()
      ("video", po::value(&video)->default_value("/usr/share/doc/opencv-doc/examples/data/vtest.avi"),
       "FILE: input video")
      ("frames", po::value(&nframes)->default_value(60), "frames to time (every 5th of the video) [frames]")
      ("size", po::value(&size)->default_value("572x434"), "WxH: frame size [px]")
      ("thread-counts", po::value(&thread_list)->default_value("1,2"),
       "comma-separated thread counts to run (the documented comparison: 1,2; these, not --threads, apply)")
      ("detectors", po::value(&detectors)->default_value("opencv,weighted,classical"),
       "comma-separated subset of opencv, weighted, classical (ratios need opencv)")
      ;
  lookout::tools::AddSwitch(opts, "phases",
                            "also print lookout's thread CPU ms per frame: pyramid + HOG, evaluation, NMS", &phases);
  lookout::tools::AddDetectorFlags(opts);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "bench detect [--model FILE] [--frames N] [detector options]",
                                        opts, vm))
    return 0;
  if (nframes < 1) throw lookout::tools::UsageError("--frames must be >= 1");
  const std::vector<int> thread_counts = ParseThreadCounts(thread_list);
  bool run_opencv = false, run_weighted = false, run_classical = false;
  for (const std::string& d : SplitCommas(detectors)) {
    if (d == "opencv") run_opencv = true;
    else if (d == "weighted") run_weighted = true;
    else if (d == "classical") run_classical = true;
    else
      throw lookout::tools::UsageError("--detectors: '" + d +
                                       "' is not one of opencv, weighted, classical");
  }
  int w = 0, h = 0;
  lookout::tools::ParseSize(size, "size", &w, &h);
  cv::VideoCapture cap(video);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  for (int i = 0; int(frames.size()) < nframes && cap.read(f); ++i) {
    if (i % 5) continue;
    cv::Mat r;
    cv::resize(f, r, {w, h}, 0, 0, cv::INTER_AREA);
    frames.push_back(r);
  }
  if (frames.empty()) throw std::runtime_error(video + ": cannot read frames");
  const lookout::cascade::Model model = lookout::cascade::LoadModel(lookout::tools::ModelPath(vm));
  const lookout::cascade::WeightedScore weighted_score =
      lookout::tools::WeightedScoreFromFlags(vm, model.weighted.has_value(), lookout::tools::ModelPath(vm));
  std::printf("lookout bench detect: %zu frames of %s at %dx%d, stride %d, scale step %.2f, "
              "min size %d, NMS %s, approximate levels %d (0: every level exact); median over "
              "frames (OpenCV: same stride and step, no upsampling, its own grouping)\n",
              frames.size(), video.c_str(), w, h, vm["stride"].as<int>(), vm["scale-step"].as<double>(),
              vm["min-size"].as<int>(), vm["nms"].as<std::string>().c_str(),
              vm["approximate-levels"].as<int>());
  std::printf("SIMD target %s (LOOKOUT_SIMD to force; built %s), CPU %s (%s)\n",
              lookout::hog::SimdTargetName(lookout::hog::ActiveSimdTarget()),
#if defined(__AVX2__)
              "with -march=native",
#else
              "portable",
#endif
              lookout::hog::CpuModelName().c_str(), lookout::hog::CpuSimdFeatures().c_str());
  std::printf("model %s: %zu stages, %zu stumps\n", lookout::tools::ModelPath(vm).c_str(),
              model.classical.num_stages(), model.classical.num_stumps());
  std::printf("%-8s %-34s %10s %12s %10s\n", "threads", "detector", "frames/s", "vs OpenCV", "dets/frame");
  for (int threads : thread_counts) {
    double cv_fps = 0.0;
    if (run_opencv) {
      cv::setNumThreads(threads);
      cv::HOGDescriptor cvhog;
      cvhog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
      size_t cv_dets = 0;
      cv_fps = MedianFps(frames, [&](const cv::Mat& img) {
        std::vector<cv::Rect> found;
        cvhog.detectMultiScale(img, found, 0, {8, 8}, {0, 0}, 1.05, 2);
        cv_dets += found.size();
      });
      std::printf("%-8d %-34s %10.1f %11.2fx %10.2f\n", threads,
                  "OpenCV HOG+SVM detectMultiScale", cv_fps, 1.0,
                  double(cv_dets) / (frames.size() + 1));
    }
    struct Rule {
      const char* name;
      lookout::cascade::CascadeRule rule;
    };
    for (const Rule r : {Rule{"lookout weighted cascade", lookout::cascade::CascadeRule::kWeighted},
                         Rule{"lookout classical cascade", lookout::cascade::CascadeRule::kClassical}}) {
      const bool weighted = r.rule == lookout::cascade::CascadeRule::kWeighted;
      if (weighted && (!model.weighted || !run_weighted)) continue;
      if (!weighted && !run_classical) continue;
      lookout::vision::DetectorOptions o = lookout::tools::DetectorOptionsFromFlags(vm);
      o.threads = threads;
      o.measure_phases = phases;
      const std::string name = std::filesystem::path(lookout::tools::ModelPath(vm)).stem().string();
      const lookout::vision::PedestrianDetector det(
          weighted ? std::make_shared<lookout::scoring::CascadeWindowScorer>(*model.weighted, name, weighted_score)
                   : std::make_shared<lookout::scoring::CascadeWindowScorer>(model.classical, name),
          o);
      lookout::vision::DetectionStats stats;
      size_t dets = 0;
      const double fps = MedianFps(frames, [&](const cv::Mat& img) {
        lookout::vision::DetectionStats s;
        dets += det.Detect(img, &s).size();
        stats.Add(s);
      });
      if (run_opencv)
        std::printf("%-8d %-34s %10.1f %11.2fx %10.2f\n", threads, r.name, fps, fps / cv_fps,
                    double(dets) / (frames.size() + 1));
      else
        std::printf("%-8d %-34s %10.1f %12s %10.2f\n", threads, r.name, fps, "-",
                    double(dets) / (frames.size() + 1));
      if (phases) {
        // Frames run: the warm-up and each timed frame.
        const double n = double(frames.size() + 1);
        std::printf("         thread CPU ms/frame: pyramid + HOG %.2f, evaluation %.2f, NMS %.3f\n",
                    1e3 * stats.hog_seconds / n, 1e3 * stats.evaluate_seconds / n,
                    1e3 * stats.nms_seconds / n);
      }
      if (threads == 1) {
        std::printf("         rejected at stage (share of %lld windows):", (long long)stats.windows);
        for (size_t s = 0; s < stats.rejected_at.size(); ++s)
          std::printf(" %zu:%.4f", s + 1, double(stats.rejected_at[s]) / double(stats.windows));
        std::printf(" accepted:%.6f\n", double(stats.accepted) / double(stats.windows));
      }
    }
  }
  return 0;
}
