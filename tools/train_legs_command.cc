// `lookout train-legs`: trains the person-likeness (leg) classifier of laser segments
// (train/leg_trainer.h) on leg-labelled logs and logs without people, writes the model
// (detect/grid/leg_classifier.h) and, with --leave-one-out, one model per held-out log
// with its figures.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "common/output_stream.h"
#include "datasets/laser_ground_truth.h"
#include "datasets/laser_log_reader.h"
#include "detect/grid/leg_classifier.h"
#include "train/leg_trainer.h"
#include "tools/command.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');)
    if (!part.empty()) v.push_back(part);
  return v;
}

constexpr const char* kLogSuffix = ".robotlaser1.log.gz";
constexpr const char* kLabelSuffix = ".gt_legs.csv";

}  // namespace

LOOKOUT_COMMAND(TrainLegs, "train-legs", "train the person-likeness (leg) classifier of laser segments") {
  namespace po = lookout::tools::po;
  namespace ds = lookout::datasets;
  namespace tr = lookout::train;
  tr::LegTrainOptions o;
  std::string positive_dir, output, loo_dir, json_path, topics, exclude;
  std::vector<std::string> negatives;
  po::options_description opts("options");
  opts.add_options()
      ("positive-dir", po::value(&positive_dir)->required(), "DIR: labelled logs NAME.robotlaser1.log.gz, each with its leg labels NAME.gt_legs.csv (leg_tracker carmen_export)")
      ("negative", po::value(&negatives)->composing(), "FILE: a log without people (every segment a negative); repeatable")
      ("negative-topics", po::value(&topics), "T1,T2,...: the LaserScan topics of the --negative bags to read, each as a log (default: the bag's only one)")
      ("exclude", po::value(&exclude), "NAME1,NAME2,...: labelled logs (NAME as above) to leave out of training")
      ("output", po::value(&output), "FILE: the model to write (.lkleg); an existing file is never replaced")
      ("leave-one-out", po::value(&loo_dir), "DIR: also train one model per labelled log without it, DIR/legs_without_NAME.lkleg, and report it on the held-out log")
      ("json", po::value(&json_path), "FILE: the figures as one JSON document ('-': stdout)")
      ("rounds", lookout::tools::Defaulted(&o.rounds), "Gentle AdaBoost rounds (stumps)")
      ("label-radius", lookout::tools::Defaulted(&o.label_radius_m), "a segment this close to a labelled leg is a positive [m]")
      ("box-margin", lookout::tools::Defaulted(&o.box_margin_m), "unlabelled segments within this of the labels' box are left out [m]")
      ("jump-distance", lookout::tools::Defaulted(&o.segments.jump_distance_m), "successive returns farther apart start a new segment [m]")
      ("min-points", lookout::tools::Defaulted(&o.segments.min_points), "smallest segment [returns]")
      ("max-range", lookout::tools::Defaulted(&o.segments.max_range_m), "segments farther from the laser are not used [m] (0: all)");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(
          argc, argv, "train-legs --positive-dir DIR [--negative FILE ...] --output FILE [--leave-one-out DIR]", opts, vm))
    return 0;
  if (output.empty() && loo_dir.empty()) throw lookout::tools::UsageError("give --output and/or --leave-one-out");
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  if (!output.empty() && fs::exists(output))
    throw lookout::tools::UsageError("--output " + output + ": exists; a model file is never replaced (choose a new name)");

  // The labelled logs, in name order.
  const auto excluded = SplitList(exclude);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(positive_dir)) {
    const std::string f = e.path().filename().string();
    if (f.size() <= std::string(kLogSuffix).size() || !f.ends_with(kLogSuffix)) continue;
    const std::string name = f.substr(0, f.size() - std::string(kLogSuffix).size());
    if (!fs::exists(fs::path(positive_dir) / (name + kLabelSuffix))) continue;  // no labels: not a labelled log
    if (std::find(excluded.begin(), excluded.end(), name) != excluded.end()) continue;
    names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw std::runtime_error(positive_dir + ": no NAME" + kLogSuffix + " with its NAME" + kLabelSuffix);
  std::vector<tr::LegSamples> labelled;
  tr::LegSamples all, negative;
  nlohmann::json j;
  for (const auto& name : names) {
    const auto log = ds::ReadLaserLog(fs::path(positive_dir) / (name + kLogSuffix));
    const auto truth = ds::ReadGroundTruthCsv(fs::path(positive_dir) / (name + kLabelSuffix));
    labelled.push_back(tr::LabelledLogSamples(log, truth, o));
    const auto& s = labelled.back();
    std::cout << name << ": " << s.scans << " scans, " << s.positives.size() << " positive segments ("
              << s.labels_matched << " of " << s.labels << " labels matched), " << s.negatives.size()
              << " negative, " << s.ignored << " left out (in the box, no label)\n";
    j["logs"][name] = {{"scans", s.scans}, {"positives", s.positives.size()}, {"negatives", s.negatives.size()},
                       {"ignored", s.ignored}, {"labels", s.labels}, {"labels_matched", s.labels_matched}};
    all.Append(s);
  }
  const auto topic_list = SplitList(topics);
  for (const auto& file : negatives) {
    for (const auto& topic : topic_list.empty() ? std::vector<std::string>{""} : topic_list) {
      ds::LaserLogReadOptions read;
      read.ros_topic = topic;
      read.ros_pose = "none";  // segments are in the laser frame: no poses needed
      const auto log = ds::ReadLaserLog(file, read);
      const auto s = tr::NegativeLogSamples(log, o);
      std::cout << file << (topic.empty() ? "" : " " + topic) << ": " << s.scans << " scans, "
                << s.negatives.size() << " negative segments\n";
      j["negative_logs"].push_back({{"file", file}, {"topic", topic}, {"scans", s.scans}, {"negatives", s.negatives.size()}});
      negative.Append(s);
    }
  }
  all.Append(negative);
  std::ostringstream opt;
  opt << "rounds " << o.rounds << ", label radius " << o.label_radius_m << " m, box margin " << o.box_margin_m
      << " m, jump distance " << o.segments.jump_distance_m << " m, min points " << o.segments.min_points
      << ", max range " << o.segments.max_range_m << " m";
  std::ostringstream data;
  data << "positives from";
  for (const auto& n : names) data << ' ' << n;
  data << " (" << all.positives.size() << " segments); negatives " << all.negatives.size() << " segments (outside the labels' boxes";
  for (const auto& f : negatives) data << ", " << fs::path(f).filename().string();
  if (!topics.empty()) data << " topics " << topics;
  data << ")";
  j["options"] = opt.str();
  if (!loo_dir.empty()) {
    const auto held = tr::LeaveOneLogOut(labelled, negative, o);
    for (size_t i = 0; i < names.size(); ++i) {
      lookout::grid::LegModel m = held[i].model;
      m.data = data.str() + "; without " + names[i];
      m.options = opt.str();
      m.figures = "held-out " + names[i] + ": " + held[i].evaluation.Summary();
      const fs::path file = fs::path(loo_dir) / ("legs_without_" + names[i] + ".lkleg");
      lookout::grid::SaveLegModel(file, m);
      const auto& e = held[i].evaluation;
      std::cout << "leave-one-out " << names[i] << ": " << e.Summary() << " -> " << file.string() << "\n";
      j["leave_one_out"][names[i]] = {{"model", file.string()}, {"accuracy", e.accuracy}, {"hit_rate", e.hit_rate},
                                      {"false_alarm", e.false_alarm}, {"balanced_accuracy", e.balanced_accuracy},
                                      {"true_positives", e.true_positives}, {"false_negatives", e.false_negatives},
                                      {"true_negatives", e.true_negatives}, {"false_positives", e.false_positives}};
    }
  }
  if (!output.empty()) {
    lookout::grid::LegModel m = tr::TrainLegModel(all, o);
    const auto e = tr::EvaluateLegModel(m, all);
    m.data = data.str();
    m.options = opt.str();
    m.figures = "training set: " + e.Summary();
    lookout::grid::SaveLegModel(output, m);
    std::cout << "training set: " << e.Summary() << "\nwrote " << output << "\n";
    j["training"] = {{"accuracy", e.accuracy}, {"hit_rate", e.hit_rate}, {"false_alarm", e.false_alarm},
                     {"balanced_accuracy", e.balanced_accuracy}};
  }
  if (!json_path.empty()) lookout::WriteOutput(json_path, j.dump(2) + "\n");
  return 0;
}
