// `lookout train-svm`: trains the Dalal-Triggs peer (HOG + linear SVM, one round of hard
// negatives; train/linear_svm.h) on list files and writes its weights file.

#include <iostream>

#include "common/progress.h"
#include "datasets/list_file.h"
#include "train/linear_svm.h"
#include "tools/command.h"

LOOKOUT_COMMAND(TrainSvm, "train-svm", "train the Dalal-Triggs HOG + linear SVM peer") {
  namespace po = lookout::tools::po;
  lookout::train::DalalTriggsOptions o;
  po::options_description opts("options");
  opts.add_options()
    ("pos-list", po::value<std::string>()->required(), "FILE: list of positive crops (H96 convention)")
    ("pos-root", po::value<std::string>()->required(), "DIR: folder the positive list is relative to")
    ("neg-list", po::value<std::string>()->required(), "FILE: list of person-free images")
    ("neg-root", po::value<std::string>()->required(), "DIR: folder the negative list is relative to")
    ("output", po::value<std::string>()->required(), "FILE: weights file to write (.lsvm)")
    ("name", lookout::tools::Defaulted(&o.name), "scorer name")
    ("seed", lookout::tools::Defaulted(&o.negatives.seed), "random seed (negatives, solver)")
    ("c", lookout::tools::Defaulted(&o.svm.c), "SVM C")
    ("negatives-per-image", lookout::tools::Defaulted(&o.negatives.windows_per_image),
     "random negative windows per image")
    ("hard-per-image", lookout::tools::Defaulted(&o.hard_per_image), "hard negatives kept per image")
    ("max-hard", lookout::tools::Defaulted(&o.max_hard), "hard negatives in all")
    ("hard-threshold", lookout::tools::Defaulted(&o.hard_threshold),
     "windows scoring above this are hard")
    ("scale-step", lookout::tools::Defaulted(&o.negatives.pyramid.scale_step), "pyramid scale step")
    ("max-upscale", lookout::tools::Defaulted(&o.negatives.pyramid.first_scale),
     "largest pyramid factor")
    ("threads", po::value<int>()->default_value(0), "worker threads (0: all cores)")
    ;
  lookout::tools::AddSwitch(opts, "quiet", "no progress line");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv, "train-svm --pos-list F --pos-root D --neg-list F --neg-root D --output FILE", opts, vm,
                                        nullptr, {{"out", "output", "a file", nullptr}}))
    return 0;
  o.svm.seed = o.negatives.seed;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw lookout::tools::UsageError(e.what());
  }
  const auto limit = lookout::tools::LimitThreads(vm["threads"].as<int>());
  const auto pos = lookout::datasets::ReadListFile(vm["pos-list"].as<std::string>(), vm["pos-root"].as<std::string>());
  const auto neg = lookout::datasets::ReadListFile(vm["neg-list"].as<std::string>(), vm["neg-root"].as<std::string>());
  lookout::ConsoleProgress console(!vm["quiet"].as<bool>());
  const auto r = lookout::train::TrainDalalTriggs(pos, neg, o, console.Callback());
  console.Finish();
  r.scorer.Save(vm["output"].as<std::string>());
  std::cout << "positives " << r.positives << ", random negatives " << r.random_negatives
            << ", hard negatives " << r.hard_negatives << " (of " << r.hard_candidates
            << " windows above " << o.hard_threshold << " among " << r.negative_windows_scanned
            << " scanned)\nSVM 1: " << r.first.epochs << " epochs"
            << (r.first.converged ? "" : " (not converged)") << "; SVM 2: " << r.second.epochs
            << " epochs" << (r.second.converged ? "" : " (not converged)") << "\n"
            << "wrote " << vm["output"].as<std::string>() << " in " << r.seconds << " s\n";
  if (!r.skipped.empty()) {
    std::cerr << "skipped " << r.skipped.size() << " image(s):\n";
    for (size_t i = 0; i < r.skipped.size() && i < 20; ++i) std::cerr << "  " << r.skipped[i] << "\n";
  }
  return 0;
}
