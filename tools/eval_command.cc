// `lookout eval`: evaluates a model file or a named peer on a dataset, at window level
// (positive crops against every window of negative images: miss rate vs FPPW) or at
// image level (full annotated images: miss rate vs FPPI, log-average miss rate), prints
// a summary and optionally writes JSON, a DET plot (PNG) and its points (CSV).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>

#include "cascade/cascade_evaluator.h"
#include "common/atomic_file.h"
#include "common/progress.h"
#include "datasets/annotation_file.h"
#include "datasets/det_plot.h"
#include "datasets/image_evaluator.h"
#include "datasets/inria_dataset.h"
#include "datasets/list_file.h"
#include "cascade/scoring/scorer_factory.h"
#include "datasets/window_evaluator.h"
#include "detect/vision/pedestrian_detector.h"
#include "tools/command.h"
#include "tools/detector_flags.h"

namespace {

namespace ds = lookout::datasets;
namespace po = lookout::tools::po;
using nlohmann::json;

// The weighted rule's score of a cascade scorer; nothing for a classical cascade or a peer.
std::optional<lookout::cascade::WeightedScore> WeightedScoreOf(const lookout::scoring::WindowScorer& s) {
  const auto* c = s.Cascade();
  if (!c || c->rule() != lookout::cascade::CascadeRule::kWeighted) return std::nullopt;
  return c->weighted_score();
}

// The single place that builds the scorer under evaluation (through the scorer factory).
std::unique_ptr<lookout::scoring::WindowScorer> MakeScorer(const po::variables_map& vm) {
  if (vm.count("model")) {
    const std::string file = vm["model"].as<std::string>();
    auto scorer = lookout::scoring::MakeModelScorer(file, lookout::tools::ParseWeightedScoreFlag(vm));
    if (!vm["weighted-score"].defaulted() && !WeightedScoreOf(*scorer))
      throw lookout::tools::UsageError("--weighted-score " + vm["weighted-score"].as<std::string>() + ": " + file +
                                       " holds a classical cascade, which has one score");
    return scorer;
  }
  if (!vm["weighted-score"].defaulted())
    throw lookout::tools::UsageError("--weighted-score goes with --model (a weighted cascade)");
  const std::string peer = vm["peer"].as<std::string>();
  const auto known = lookout::scoring::PeerNames();
  if (std::find(known.begin(), known.end(), peer) == known.end())
    throw lookout::tools::UsageError("unknown peer '" + peer + "' (known: opencv-default, dt-svm)");
  return lookout::scoring::MakePeerScorer(peer, vm.count("peer-model") ? vm["peer-model"].as<std::string>() : "");
}

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Corners of a staircase only: a point is kept where the miss rate changes.
std::vector<ds::DetPoint> Thin(const std::vector<ds::DetPoint>& c) {
  std::vector<ds::DetPoint> out;
  for (size_t i = 0; i < c.size(); ++i) {
    const bool edge = i == 0 || i + 1 == c.size();
    if (edge || c[i].miss_rate != c[i - 1].miss_rate || c[i].miss_rate != c[i + 1].miss_rate)
      out.push_back(c[i]);
  }
  return out;
}

json CurveJson(const std::vector<ds::DetPoint>& c) {
  json a = json::array();
  for (const auto& p : c) a.push_back({p.false_positives, p.miss_rate});
  return a;
}

void PrintSkipped(const std::vector<std::string>& skipped) {
  if (skipped.empty()) return;
  std::cerr << "skipped " << skipped.size() << " image(s):\n";
  for (size_t i = 0; i < skipped.size() && i < 20; ++i) std::cerr << "  " << skipped[i] << "\n";
  if (skipped.size() > 20) std::cerr << "  ... and " << skipped.size() - 20 << " more\n";
}

}  // namespace

LOOKOUT_COMMAND(Eval, "eval", "evaluate a model or a peer detector (DET, FPPW, log-average miss rate)") {
  po::options_description opts("options");
  opts.add_options()
    ("model", po::value<std::string>(), "cascade model file to evaluate")
    ("weighted-score", po::value<std::string>()->default_value("signed"),
     "weighted cascade: how accepted windows are ranked: signed (sum of every stage's "
     "response, the default) | paper (the final confidence C_L, Eq. 6)")
    ("peer", po::value<std::string>(), "named peer: opencv-default | dt-svm")
    ("peer-model", po::value<std::string>(), "weights file for --peer dt-svm (default: models/dt-svm.lsvm)")
    ("pos-list", po::value<std::string>(), "window level: list of positive crops (H96 convention)")
    ("pos-root", po::value<std::string>(), "folder the positive list is relative to")
    ("neg-list", po::value<std::string>(), "window level: list of person-free images")
    ("neg-root", po::value<std::string>(), "folder the negative list is relative to")
    ("inria", po::value<std::string>(), "image level: INRIA Person root folder (uses --split)")
    ("split", po::value<std::string>()->default_value("Test"), "INRIA split for --inria")
    ("annotations", po::value<std::string>(), "image level: annotations: .csv, .json, a .lst of PASCAL v1 files (INRIA, Penn-Fudan) or a folder of them")
    ("image-root", po::value<std::string>(), "folder the annotation file's images are relative to")
    ("json", po::value<std::string>(), "FILE: write the results as one JSON document")
    ("plot", po::value<std::string>(), "write the DET plot (PNG)")
    ("csv", po::value<std::string>(), "write the DET points (CSV; default: the plot's name with .csv)")
    ("plot-with", po::value<std::vector<std::string>>()->composing(),
     "add the curve of an earlier run's --json file to the plot (repeatable)")
    ("title", po::value<std::string>()->default_value(""), "plot title")
    ("scale-step", po::value<double>(), "pyramid scale step (default 1.2 window level, 1.1 image level)")
    ("max-upscale", po::value<double>(), "largest pyramid factor (default 2 window level, 1 image level)")
    ("pad-px", po::value<int>()->default_value(0),
     "image level: replicated border added on every side before scanning [px], so that people "
     "at the photograph's edge can be found (0: none)")
    ("approximate-levels", po::value<int>()->default_value(0),
     "approximated feature pyramid: after each exact level this many levels resample its HOG "
     "cells (0: exact; docs/BENCHMARKS.md)")
    ("interpolation", po::value<std::string>()->default_value("area"),
     "pyramid levels: area (INTER_AREA when shrinking, the protocol's) | linear (bilinear, "
     "`lookout detect`'s fused default)")
    ("min-height", po::value<double>()->default_value(50),
     "image level: people shorter than this [px] are ignored, neither found nor missed "
     "(Caltech's reasonable subset: 50; 0: every person counts)")
    ("nms-iou", po::value<double>()->default_value(0.5), "image level: NMS overlap")
    ("nms-min-overlap", po::value<double>()->default_value(0),
     "image level: NMS also suppresses above this intersection over the smaller box (0: off)")
    ("min-score", po::value<float>(), "image level: drop windows scoring below this")
    ("threads", po::value<int>()->default_value(0), "worker threads (0: all cores)");
  lookout::tools::AddSwitch(opts, "mirror-positives", "window level: also score each crop's mirror (default: off)");
  lookout::tools::AddSwitch(opts, "mirror-average",
                            "image level: score every window and its mirror, rank by the mean "
                            "(every level exact; default: off)");
  lookout::tools::AddSwitch(opts, "quiet", "no progress line (default: off)");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv,
          "eval (--model FILE | --peer NAME) (--pos-list F --pos-root D --neg-list F --neg-root D"
          " | --inria DIR | --annotations FILE) [--json FILE] [--plot FILE.png]",
          opts, vm))
    return 0;
  lookout::tools::RequireOneOf(vm, {"model", "peer"});
  if (vm.count("peer-model") && !vm.count("peer"))
    throw lookout::tools::UsageError("--peer-model goes with --peer");
  const bool window_level = vm.count("pos-list") || vm.count("neg-list") || vm.count("pos-root") ||
                            vm.count("neg-root");
  const bool image_level = vm.count("inria") || vm.count("annotations");
  if (window_level == image_level)
    throw lookout::tools::UsageError(
        "give either --pos-list/--pos-root/--neg-list/--neg-root (window level) or "
        "--inria/--annotations (image level)");
  if (window_level)
    for (const char* k : {"pos-list", "pos-root", "neg-list", "neg-root"})
      if (!vm.count(k)) throw lookout::tools::UsageError(std::string("window level needs --") + k);
  if (image_level) lookout::tools::RequireOneOf(vm, {"inria", "annotations"});
  const auto limit = lookout::tools::LimitThreads(vm["threads"].as<int>());

  lookout::hog::PyramidOptions pyramid = ds::kProtocolPyramid;
  pyramid.scale_step = vm.count("scale-step") ? vm["scale-step"].as<double>() : (window_level ? 1.2 : 1.1);
  pyramid.first_scale = vm.count("max-upscale") ? vm["max-upscale"].as<double>() : (window_level ? 2.0 : 1.0);
  pyramid.approximate_levels = vm["approximate-levels"].as<int>();
  pyramid.interpolation = lookout::tools::ParseInterpolationFlag(vm);
  try {
    pyramid.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }

  const std::shared_ptr<const lookout::scoring::WindowScorer> scorer = MakeScorer(vm);
  lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
  json out;
  out["scorer"] = scorer->Name();
  const auto weighted_score = WeightedScoreOf(*scorer);
  if (weighted_score) out["weighted_score"] = lookout::cascade::WeightedScoreName(*weighted_score);
  else out["weighted_score"] = nullptr;
  // The curve's name in plots and --plot-with: the paper score says so.
  const std::string curve_name =
      scorer->Name() + (weighted_score == lookout::cascade::WeightedScore::kConfidence ? ", paper score" : "");
  out["hog"] = scorer->Hog().ToString();
  out["pyramid"] = {{"scale_step", pyramid.scale_step}, {"max_upscale", pyramid.first_scale},
                    {"approximate_levels", pyramid.approximate_levels},
                    {"interpolation", vm["interpolation"].as<std::string>()},
                    {"pad_px", vm["pad-px"].as<int>()},
                    {"mirror_average", vm["mirror-average"].as<bool>()}};
  ds::DetCurve curve;
  ds::DetPlotOptions plot;
  plot.title = vm["title"].as<std::string>();
  std::vector<std::string> skipped;

  if (window_level) {
    const auto pos = ds::ReadListFile(vm["pos-list"].as<std::string>(), vm["pos-root"].as<std::string>());
    const auto neg = ds::ReadListFile(vm["neg-list"].as<std::string>(), vm["neg-root"].as<std::string>());
    ds::WindowEvalOptions o;
    o.pyramid = pyramid;
    o.crops.mirror = vm["mirror-positives"].as<bool>();
    const auto r = ds::EvaluateWindows(*scorer, pos, neg, o, console.Callback());
    console.Finish();
    skipped = r.skipped;
    if (r.positives == 0 || r.negative_windows == 0)
      throw std::runtime_error("nothing to evaluate: " + std::to_string(r.positives) +
                               " positives, " + std::to_string(r.negative_windows) +
                               " negative windows (see the skipped images above)");
    out["level"] = "window";
    out["positives"] = r.positives;
    out["negative_windows"] = r.negative_windows;
    out["images"] = r.negative_images;
    out["positive_images"] = r.positive_images;
    out["skipped_images"] = r.skipped.size();
    out["skipped"] = r.skipped;
    out["seconds"] = r.seconds;
    json at = json::object(), points = json::object(), unreachable = json::array();
    std::cout << scorer->Name() << ": " << r.positives << " positives, " << r.negative_windows
              << " negative windows from " << r.negative_images << " images, "
              << Fmt("%.1f", r.seconds) << " s\n";
    double mr4 = 1;
    for (const char* key : {"1e-2", "1e-3", "1e-4", "1e-5"}) {
      const auto p = ds::MissRateAtFppw(r, std::stod(key));
      at[key] = p.miss_rate;
      points[key] = {{"miss_rate", p.miss_rate}, {"reachable", p.reachable},
                     {"threshold", p.threshold}};
      if (!p.reachable) unreachable.push_back(key);
      if (std::string(key) == "1e-4") mr4 = p.miss_rate;
      std::cout << "  miss rate at " << key << " FPPW: " << Fmt("%.4f", p.miss_rate)
                << (p.reachable ? "" : "  (not reachable: fewer than 1/FPPW negative windows; "
                                       "upper bound with zero false positives)")
                << "\n";
    }
    out["miss_rate_at_fppw"] = at;
    out["fppw_points"] = points;
    out["unreachable_fppw"] = unreachable;
    curve.label = curve_name + " (MR " + Fmt("%.3f", mr4) + " at 1e-4 FPPW)";
    curve.points = ds::WindowDetCurve(r);
  } else {
    std::vector<ds::AnnotatedImage> truth;
    std::vector<std::string> problems;
    if (vm.count("inria")) {
      truth = ds::ReadInriaImages(vm["inria"].as<std::string>(), vm["split"].as<std::string>(), &problems);
    } else {
      truth = ds::ReadAnnotationFile(vm["annotations"].as<std::string>(),
                                     vm.count("image-root") ? vm["image-root"].as<std::string>() : "");
    }
    // The one detector, set as the image-level protocol was measured: INTER_AREA levels,
    // every window down to --min-score (the DET curve needs the weak detections too), the
    // 5000 best per image to NMS, and the person's box inside the window (INRIA's H96).
    namespace vision = lookout::vision;
    vision::DetectorOptions d;
    d.scale_step = pyramid.scale_step;
    d.first_scale = pyramid.first_scale;
    d.max_levels = pyramid.max_levels;
    d.interpolation = pyramid.interpolation;
    d.approximate_levels = pyramid.approximate_levels;
    d.pad_px = vm["pad-px"].as<int>();
    d.mirror_average = vm["mirror-average"].as<bool>();
    d.min_score = vm.count("min-score") ? vm["min-score"].as<float>() : -std::numeric_limits<float>::infinity();
    d.max_candidates = 5000;
    d.box = vision::BoxConvention::kPersonInWindow;
    d.nms.method = vision::NmsMethod::kGreedyIoU;
    d.nms.iou_threshold = vm["nms-iou"].as<double>();
    d.nms.min_overlap_threshold = vm["nms-min-overlap"].as<double>();
    std::optional<vision::PedestrianDetector> detector;
    try {
      detector.emplace(scorer, d);
    } catch (const std::invalid_argument& e) {
      throw lookout::tools::UsageError(e.what());
    }
    ds::ImageEvalOptions protocol;
    protocol.min_height = vm["min-height"].as<double>();
    try {
      protocol.Validate();
    } catch (const std::invalid_argument& e) {
      throw lookout::tools::UsageError(std::string("--min-height: ") + e.what());
    }
    const auto r = ds::EvaluateImages(
        scorer->Name(), [&](const cv::Mat& image) { return detector->Detect(image); }, truth,
        protocol, console.Callback());
    console.Finish();
    skipped = problems;
    skipped.insert(skipped.end(), r.skipped.begin(), r.skipped.end());
    if (r.images == 0) throw std::runtime_error("no image could be evaluated (see the skipped images above)");
    out["level"] = "image";
    out["images"] = r.images;
    out["positives"] = r.ground_truth;
    out["min_height"] = protocol.min_height;
    out["detections"] = r.detections;
    out["true_positives"] = r.true_positives;
    out["false_positives"] = r.false_positives;
    out["ignored_detections"] = r.ignored_detections;
    out["log_average_miss_rate"] = r.log_average_miss_rate;
    json at = json::object();
    for (const auto& p : r.reference) {
      const double e = std::log10(p.false_positives);
      if (std::abs(e - std::round(e)) >= 1e-9) continue;
      if (std::round(e) == 0) {
        // "1" is issue 14's contract key; "1e0" the earlier spelling, kept for scripts.
        at["1"] = p.miss_rate;
        at["1e0"] = p.miss_rate;
      } else {
        at["1e" + std::to_string(int(std::round(e)))] = p.miss_rate;
      }
    }
    out["miss_rate_at_fppi"] = at;
    out["reference_points"] = CurveJson(r.reference);
    out["skipped_images"] = skipped.size();
    out["skipped"] = skipped;
    out["seconds"] = r.seconds;
    std::cout << scorer->Name() << ": " << r.images << " images, " << r.ground_truth
              << " people, " << r.detections << " detections (" << r.true_positives << " TP, "
              << r.false_positives << " FP, " << r.ignored_detections << " ignored), "
              << Fmt("%.1f", r.seconds) << " s\n  log-average miss rate: "
              << Fmt("%.4f", r.log_average_miss_rate) << "\n";
    curve.label = curve_name + " (LAMR " + Fmt("%.1f", 100 * r.log_average_miss_rate) + "%)";
    curve.points = Thin(r.curve);
    plot.x_label = "false positives per image (FPPI)";
    plot.x_min = 1e-3;
    plot.x_max = 1e1;
    plot.y_min = 0.05;
  }
  PrintSkipped(skipped);
  out["label"] = curve.label;
  out["det_curve"] = CurveJson(curve.points);

  if (vm.count("json")) lookout::WriteFileAtomically(vm["json"].as<std::string>(), out.dump(2) + "\n");
  std::vector<ds::DetCurve> curves;
  if (vm.count("plot-with"))
    for (const auto& f : vm["plot-with"].as<std::vector<std::string>>()) {
      json j;
      try {
        j = json::parse(lookout::ReadFile(f));
        ds::DetCurve c;
        c.label = j.at("label").get<std::string>();
        for (const auto& p : j.at("det_curve")) c.points.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
        if (j.value("level", "") != out["level"].get<std::string>())
          throw std::runtime_error("it holds a " + j.value("level", std::string("?")) + "-level curve");
        curves.push_back(std::move(c));
      } catch (const std::exception& e) {
        throw std::runtime_error(f + ": not a curve of `lookout eval --json` at this level: " + e.what());
      }
    }
  curves.push_back(curve);
  if (vm.count("plot")) {
    const std::string png = vm["plot"].as<std::string>();
    ds::WriteDetPlot(png, curves, plot);
    std::string csv = vm.count("csv") ? vm["csv"].as<std::string>() : "";
    if (csv.empty()) csv = std::filesystem::path(png).replace_extension(".csv").string();
    ds::WriteDetCsv(csv, curves);
  } else if (vm.count("csv")) {
    ds::WriteDetCsv(vm["csv"].as<std::string>(), curves);
  }
  return 0;
}
