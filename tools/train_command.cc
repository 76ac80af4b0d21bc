// `lookout train`: trains the classical HOG cascade (train/cascade_trainer.h) with the
// paper's defaults, printing a progress bar with ETA and the per-stage table (also written
// as <out>/stages.csv).
#include <cstdio>
#include <iostream>

#include "common/progress.h"
#include "tools/command.h"
#include "train/cascade_trainer.h"
#include "train/training_data.h"

namespace {

void PrintRow(const lookout::train::StageStats& s) {
  std::printf("%5d %5d%s %6d %6d  %8.5f  %8.5f  %8.5f  %12lld  %10.3g  %7.1f  %7.1f  %7.1f\n",
              s.stage, s.weak, s.reached_false_alarm ? " " : "*", s.positives, s.negatives,
              s.hit_rate, s.false_alarm, s.cumulative_hit_rate, (long long)s.windows_scanned,
              s.acceptance_ratio, s.mining_seconds, s.boosting_seconds, s.wall_seconds);
  if (s.part_negatives > 0) std::printf("      (%d of the negatives are on parts of people)\n", s.part_negatives);
  std::fflush(stdout);
}

}  // namespace

LOOKOUT_COMMAND(Train, "train", "train the Gentle-AdaBoost HOG cascade (bootstrapped negatives)") {
  namespace po = lookout::tools::po;
  lookout::train::TrainOptions o;
  std::string out, resume, pos_list, pos_root, neg_list, neg_root;
  bool quiet = false;
  po::options_description opts("options");
  opts.add_options()
      ("pos-list", po::value(&pos_list)->required(), "FILE: positive crops list (window centred in each crop)")
      ("pos-root", po::value(&pos_root), "DIR: folder the positive list is relative to (default: the list's folder)")
      ("neg-list", po::value(&neg_list)->required(), "FILE: negative images list (no people)")
      ("neg-root", po::value(&neg_root), "DIR: folder the negative list is relative to (default: the list's folder)")
      ("out", po::value(&out), "DIR: output folder (cascade.lkm, stages.csv, checkpoint.json)")
      ("resume", po::value(&resume), "DIR: continue the run in this folder (same options and data required)")
      ("stages", lookout::tools::Defaulted(&o.num_stages), "number of stages")
      ("min-hit-rate", lookout::tools::Defaulted(&o.min_hit_rate), "d: per-stage hit rate on its positives")
      ("max-false-alarm", lookout::tools::Defaulted(&o.max_false_alarm), "f: per-stage false-alarm rate on its negatives")
      ("max-weak", lookout::tools::Defaulted(&o.max_weak_per_stage), "max weak classifiers per stage")
      ("tree-depth", lookout::tools::Defaulted(&o.tree_depth),
       "weak classifiers: 1 = the paper's stumps, 2 = depth-2 trees")
      ("jitter-positives", lookout::tools::Defaulted(&o.positive_jitter_px),
       "also the windows shifted by N px left, right, up and down in each crop [px] (0: none)")
      ("final-stage-weak", lookout::tools::Defaulted(&o.final_stage_weak),
       "when the negatives run out, boost one final stage of up to N weak classifiers on those "
       "left and end there (0: end at the exhausted stage, the paper's)")
      ("final-stage-false-alarm", lookout::tools::Defaulted(&o.final_stage_false_alarm),
       "the final stage stops adding weak classifiers at this false-alarm rate")
      ("final-stage-min-negatives", lookout::tools::Defaulted(&o.final_stage_min_negatives),
       "fewest negatives left for a final stage")
      ("part-negatives", lookout::tools::Defaulted(&o.part_negative_share),
       "up to this share of each stage's negatives are windows on a part of a person (head and "
       "torso, or legs), mined from cuts of the positive crops (0: none, the paper's)")
      ("positives", lookout::tools::Defaulted(&o.num_positives), "use the first N positive files [files] (0: all)")
      ("negatives", lookout::tools::Defaulted(&o.num_negatives), "negative windows per stage [windows]")
      ("neg-scale-max", lookout::tools::Defaulted(&o.neg_scale_max), "largest negative pyramid scale (>1 upsamples)")
      ("neg-scale-step", lookout::tools::Defaulted(&o.neg_scale_step), "negative pyramid scale step")
      ("min-acceptance", lookout::tools::Defaulted(&o.min_acceptance_ratio), "stop when the cascade accepts a smaller share of negative windows")
      ("min-positives", lookout::tools::Defaulted(&o.min_positives), "refuse to train on fewer usable positives")
      ("seed", lookout::tools::Defaulted(&o.seed), "random seed (negative sampling)")
      ("threads", lookout::tools::Defaulted(&o.threads), "threads (0: all cores)")
      ("checkpoint-pause-ms", lookout::tools::Defaulted(&o.checkpoint_pause_ms), "sleep after each checkpoint (for interruption tests) [ms]");
  lookout::tools::AddSwitch(opts, "mirror-positives", "add left-right mirrors of the positives", &o.mirror_positives);
  lookout::tools::AddSwitch(opts, "neg-area-shrink",
                            "shrink negative images with INTER_AREA (as eval's pyramid does; "
                            "default: INTER_LINEAR, the paper's)", &o.neg_area_shrink);
  lookout::tools::AddSwitch(opts, "mirror-negatives", "mine the mirrored negative images too", &o.mirror_negatives);
  lookout::tools::AddSwitch(opts, "quiet", "no progress bar", &quiet);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv,
        "train --pos-list LIST --neg-list LIST (--out DIR | --resume DIR) [options]", opts, vm))
    return 0;
  lookout::tools::RequireOneOf(vm, {"out", "resume"});
  o.pos_list = pos_list;
  o.neg_list = neg_list;
  o.pos_root = pos_root.empty() ? o.pos_list.parent_path() : std::filesystem::path(pos_root);
  o.neg_root = neg_root.empty() ? o.neg_list.parent_path() : std::filesystem::path(neg_root);
  o.output_dir = resume.empty() ? out : resume;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }

  lookout::ConsoleProgress bar(!quiet);
  const auto data = lookout::train::LoadTrainingData(o, bar.Callback());
  bar.Finish();
  std::printf("data: %d positive windows from %d files; %zu negative images; %zu files skipped\n",
              data.num_positives, data.positive_files, data.negative_images.size(),
              data.skipped.size());
  for (const auto& s : data.skipped) std::printf("  skipped %s: %s\n", s.path.c_str(), s.reason.c_str());
  std::printf("options: %s\n", o.Canonical().c_str());
  std::printf("\nstage  weak    pos    neg  hit rate  false al  cum. hit  neg. scanned  accept. r  mine s  boost s   wall s\n");
  std::fflush(stdout);
  lookout::train::TrainCallbacks cb;
  cb.progress = bar.Callback();
  cb.on_stage = [&](const lookout::train::StageStats& s) {
    bar.Finish();
    PrintRow(s);
  };
  const auto r = lookout::train::TrainCascade(o, data, !resume.empty(), cb);
  bar.Finish();
  if (r.resumed_stages > 0) {
    std::printf("(resumed after %d stages from the checkpoint; their rows:)\n", r.resumed_stages);
    for (int i = 0; i < r.resumed_stages && i < (int)r.stages.size(); ++i) PrintRow(r.stages[i]);
  }
  size_t weak = r.cascade.num_stumps();
  std::printf("\n%s\n", r.message.c_str());
  std::printf("stages %zu, weak classifiers %zu, this run %s\nmodel: %s\ntable: %s\n",
              r.cascade.num_stages(), weak, lookout::FormatDuration(r.seconds).c_str(),
              r.model_path.string().c_str(), (o.output_dir / "stages.csv").string().c_str());
  return 0;
}
