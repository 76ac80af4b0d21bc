#include "tools/detector_flags.h"

#include <algorithm>
#include <filesystem>
#include <thread>

#include "cascade/scoring/cascade_window_scorer.h"
#include "cascade/scoring/scorer_factory.h"

namespace lookout::tools {

void AddDetectorFlags(po::options_description& options) {
  po::options_description d("detector options");
  d.add_options()
      ("model", po::value<std::string>(),
       (std::string("FILE: cascade model file (.lkm); default: the shipped models/") + kDefaultModelFile)
           .c_str())
      ("rule", po::value<std::string>()->default_value("auto"),
       "classical | weighted | auto (the model's own kind)")
      ("weighted-score", po::value<std::string>()->default_value("signed"),
       "weighted rule: how accepted windows are ranked: signed (sum of every stage's "
       "response, the default) | paper (the final confidence C_L, Eq. 6)")
      ("scale-step", po::value<double>()->default_value(vision::DetectorOptions{}.scale_step), "pyramid scale step")
      ("stride", po::value<int>()->default_value(vision::DetectorOptions{}.stride), "window stride [px] (multiple of 8)")
      ("min-size", po::value<int>()->default_value(vision::DetectorOptions{}.min_object_height),
       "smallest person height [px] (0: the window height; smaller upsamples)")
      ("max-size", po::value<int>()->default_value(vision::DetectorOptions{}.max_object_height), "largest person height [px] (0: any)")
      ("first-scale", po::value<double>()->default_value(vision::DetectorOptions{}.first_scale),
       "factor of the first pyramid level when --min-size is 0 (> 1 upsamples)")
      ("pad-px", po::value<int>()->default_value(vision::DetectorOptions{}.pad_px),
       "replicated border added on every side before scanning [px]: people at the image's edge "
       "can be found (boxes clipped to the image; 0: none)")
      ("interpolation", po::value<std::string>()->default_value("linear"),
       "pyramid levels: linear (bilinear, fused into the HOG) | area (INTER_AREA when shrinking)")
      ("approximate-levels", po::value<int>()->default_value(vision::DetectorOptions{}.approximate_levels),
       "approximated feature pyramid: after each exact level this many levels resample its HOG "
       "cells (Dollar et al. 2014; faster, docs/BENCHMARKS.md gives the accuracy cost; 0: exact)")
      ("box", po::value<std::string>()->default_value("person"),
       "reported box: person (INRIA H96: the middle 0.75 of the window's height, 0.41 wide; "
       "the window itself is kept next to it) | window")
      ("min-score", po::value<float>(),
       "report windows scoring at least this (default: the model's own threshold; -inf: every "
       "window, as eval's image level does)")
      ("max-candidates", po::value<int>()->default_value(vision::DetectorOptions{}.max_candidates),
       "only the highest-scoring this many windows go to NMS (0: all)")
      ("nms", po::value<std::string>()->default_value("greedy"), "greedy | opencv | none")
      ("nms-iou", po::value<double>()->default_value(vision::NmsOptions{}.iou_threshold), "greedy NMS: suppress above this IoU")
      ("nms-min-overlap", po::value<double>()->default_value(vision::NmsOptions{}.min_overlap_threshold),
       "greedy NMS: also suppress above this intersection over the smaller box (0: off)")
      ("group-threshold", po::value<int>()->default_value(vision::NmsOptions{}.group_threshold),
       "opencv NMS: minimum neighbours of a group")
      ("threads", po::value<int>()->default_value(0), "threads, pyramid levels in parallel (0: all cores)");
  AddSwitch(d, "mirror-average",
            "score every window and its left-right mirror, report the mean (both must accept; "
            "every level exact, twice the scan cost; default: off)");
  options.add(d);
}

std::string ModelPath(const po::variables_map& vm) {
  if (vm.count("model")) return vm["model"].as<std::string>();
  return scoring::FindShippedModel(kDefaultModelFile).string();
}

hog::PyramidInterpolation ParseInterpolationFlag(const po::variables_map& vm) {
  const std::string interpolation = vm["interpolation"].as<std::string>();
  if (interpolation == "linear") return hog::PyramidInterpolation::kLinear;
  if (interpolation == "area") return hog::PyramidInterpolation::kAreaWhenShrinking;
  throw UsageError("--interpolation '" + interpolation + "': expected linear or area");
}

vision::DetectorOptions DetectorOptionsFromFlags(const po::variables_map& vm) {
  vision::DetectorOptions o;
  o.scale_step = vm["scale-step"].as<double>();
  o.stride = vm["stride"].as<int>();
  o.min_object_height = vm["min-size"].as<int>();
  o.max_object_height = vm["max-size"].as<int>();
  o.first_scale = vm["first-scale"].as<double>();
  o.approximate_levels = vm["approximate-levels"].as<int>();
  o.pad_px = vm["pad-px"].as<int>();
  o.interpolation = ParseInterpolationFlag(vm);
  const std::string box = vm["box"].as<std::string>();
  if (box == "window") o.box = vision::BoxConvention::kWindow;
  else if (box == "person") o.box = vision::BoxConvention::kPersonInWindow;
  else throw UsageError("--box '" + box + "': expected window or person");
  o.max_candidates = vm["max-candidates"].as<int>();
  o.mirror_average = vm["mirror-average"].as<bool>();
  if (vm.count("min-score")) o.min_score = vm["min-score"].as<float>();
  const int threads = vm["threads"].as<int>();
  if (threads < 0) throw UsageError("--threads must be >= 0 (0: all cores)");
  o.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string nms = vm["nms"].as<std::string>();
  if (nms == "greedy") o.nms.method = vision::NmsMethod::kGreedyIoU;
  else if (nms == "opencv") o.nms.method = vision::NmsMethod::kOpenCvGrouping;
  else if (nms == "none") o.nms.method = vision::NmsMethod::kNone;
  else throw UsageError("--nms '" + nms + "': expected greedy, opencv or none");
  o.nms.iou_threshold = vm["nms-iou"].as<double>();
  o.nms.min_overlap_threshold = vm["nms-min-overlap"].as<double>();
  o.nms.group_threshold = vm["group-threshold"].as<int>();
  return o;
}

cascade::WeightedScore ParseWeightedScoreFlag(const po::variables_map& vm) {
  try {
    return cascade::ParseWeightedScore(vm["weighted-score"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--weighted-score: ") + e.what());
  }
}

cascade::WeightedScore WeightedScoreFromFlags(const po::variables_map& vm, bool weighted,
                                              const std::string& model_file) {
  const cascade::WeightedScore score = ParseWeightedScoreFlag(vm);
  // An explicit choice that cannot apply is a mistake worth saying, not ignoring.
  if (!weighted && !vm["weighted-score"].defaulted())
    throw UsageError("--weighted-score " + vm["weighted-score"].as<std::string>() + ": " + model_file +
                     " is evaluated with the classical rule, which has one score "
                     "(--rule weighted, or a weighted model)");
  return score;
}

vision::PedestrianDetector MakeDetector(const po::variables_map& vm, cascade::CascadeRule* rule_used) {
  const vision::DetectorOptions o = DetectorOptionsFromFlags(vm);
  const std::string rule = vm["rule"].as<std::string>();
  if (rule != "auto" && rule != "classical" && rule != "weighted")
    throw UsageError("--rule '" + rule + "': expected classical, weighted or auto");
  const cascade::Model model = cascade::LoadModel(ModelPath(vm));
  const bool weighted = rule == "weighted" || (rule == "auto" && model.weighted.has_value());
  if (weighted && !model.weighted)
    throw UsageError("--rule weighted: " + ModelPath(vm) +
                     " holds a classical cascade (convert it with lookout convert)");
  if (rule_used) *rule_used = weighted ? cascade::CascadeRule::kWeighted : cascade::CascadeRule::kClassical;
  const cascade::WeightedScore score = WeightedScoreFromFlags(vm, weighted, ModelPath(vm));
  const std::string name = std::filesystem::path(ModelPath(vm)).stem().string();
  std::shared_ptr<const scoring::WindowScorer> scorer =
      weighted ? std::make_shared<scoring::CascadeWindowScorer>(*model.weighted, name, score)
               : std::make_shared<scoring::CascadeWindowScorer>(model.classical, name);
  try {
    return vision::PedestrianDetector(std::move(scorer), o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace lookout::tools
