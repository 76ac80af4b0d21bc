// `lookout train-verifier`: learns a weighted model's colour verification stage on the
// windows it accepts on negative photographs (train/verifier_trainer.h) and writes the
// model with it (format 3). Thin: lists in, TrainVerifier, the model out.
#include <iostream>

#include "cascade/model_file.h"
#include "common/progress.h"
#include "common/version.h"
#include "datasets/list_file.h"
#include "datasets/window_sampler.h"
#include "tools/command.h"
#include "train/verifier_trainer.h"

namespace {

// The readable images of a list, in list order; the others are reported and counted.
std::vector<cv::Mat> ReadImages(const std::string& list, const std::string& root, int* skipped) {
  const std::filesystem::path l = list;
  std::vector<cv::Mat> out;
  for (const auto& e : lookout::datasets::ReadListFile(l, root.empty() ? l.parent_path() : std::filesystem::path(root))) {
    cv::Mat img = lookout::datasets::ReadImageForHog(e.path);
    if (img.empty()) {
      std::cout << "  skipped " << e.path.string() << " (list line " << e.line << "): missing or unreadable image\n";
      ++*skipped;
      continue;
    }
    out.push_back(std::move(img));
  }
  return out;
}

}  // namespace

LOOKOUT_COMMAND(TrainVerifier, "train-verifier",
                "learn a weighted model's colour verification stage (re-ranks accepted windows)") {
  namespace po = lookout::tools::po;
  lookout::train::VerifierTrainOptions o;
  std::string model, output, pos_list, pos_root, neg_list, neg_root;
  po::options_description opts("options");
  opts.add_options()
    ("model", po::value(&model)->required(), "FILE: weighted cascade (.lkm) without a verifier")
    ("output", po::value(&output)->required(), "FILE: the model with its verifier to write (.lkm)")
    ("pos-list", po::value(&pos_list)->required(), "FILE: list of positive crops (window centred, H96)")
    ("pos-root", po::value(&pos_root), "DIR: folder the positive list is relative to (default: the list's folder)")
    ("neg-list", po::value(&neg_list)->required(), "FILE: list of person-free photographs (never the split you report on)")
    ("neg-root", po::value(&neg_root), "DIR: folder the negative list is relative to (default: the list's folder)")
    ("weak", lookout::tools::Defaulted(&o.weak), "weak classifiers of the verification stage")
    ("tree-depth", lookout::tools::Defaulted(&o.tree_depth), "1 (stumps) or 2 (depth-2 trees)")
    ("max-negatives", lookout::tools::Defaulted(&o.max_negatives),
     "at most this many accepted windows learned from (drawn at random)")
    ("scale-step", lookout::tools::Defaulted(&o.scale_step), "mining pyramid scale step (INTER_AREA levels)")
    ("operating-every", lookout::tools::Defaulted(&o.operating_every),
     "every N-th negative photograph is held out to set the operating point again (0: none, the "
     "model then reports every accepted window by default)")
    ("seed", lookout::tools::Defaulted(&o.seed), "random seed (which negatives)")
    ("threads", po::value<int>()->default_value(0), "worker threads (0: all cores)");
  lookout::tools::AddSwitch(opts, "quiet", "no progress line");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv,
        "train-verifier --model IN.lkm --output OUT.lkm --pos-list F --neg-list F [options]", opts, vm))
    return 0;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  const auto limit = lookout::tools::LimitThreads(vm["threads"].as<int>());
  const lookout::cascade::WeightedCascade in = lookout::cascade::LoadWeightedModel(model);
  if (in.verifier()) throw std::runtime_error(model + ": already has a verification stage");
  int pos_skipped = 0, neg_skipped = 0;
  const auto pos = ReadImages(pos_list, pos_root, &pos_skipped);
  const auto neg = ReadImages(neg_list, neg_root, &neg_skipped);
  if (pos.empty()) throw std::runtime_error(pos_list + ": no usable positive crop");
  if (neg.size() < 2) throw std::runtime_error(neg_list + ": fewer than two usable negative photographs");
  lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
  const auto r = lookout::train::TrainVerifier(in, pos, neg, o, console.Callback());
  console.Finish();
  lookout::cascade::Provenance p = in.provenance();
  p.tool = std::string(lookout::kProgramVersion) + " train-verifier (" + p.tool + ")";
  p.notes += (p.notes.empty() ? "" : "\n") + r.Summary() + "; positives " + pos_list + " (" +
             std::to_string(pos_skipped) + " skipped), negatives " + neg_list + " (" +
             std::to_string(neg_skipped) + " skipped)";
  std::ostringstream opt;
  opt << "verifier: weak=" << o.weak << " tree_depth=" << o.tree_depth << " max_negatives=" << o.max_negatives
      << " scale_step=" << o.scale_step << " operating_every=" << o.operating_every << " seed=" << o.seed;
  p.options += (p.options.empty() ? "" : "; ") + opt.str();
  p.created = lookout::cascade::Provenance::NowUtc();
  lookout::cascade::SaveModel(output, r.model.WithProvenance(p));
  std::cout << r.Summary() << "\n"
            << "skipped: " << pos_skipped << " positive crops, " << neg_skipped << " negative photographs\n"
            << "wrote " << output << "\n";
  return 0;
}
