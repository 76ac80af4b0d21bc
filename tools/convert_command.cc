// `lookout convert`: classical cascade -> weighted cascade (SPEC §4, Eq. 6-8), with the
// per-stage betas calibrated on a positive set (train/beta_calibration.h). Prints the
// calibration and, given negative images, where each rule rejects their windows.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>

#include "cascade/model_file.h"
#include "common/progress.h"
#include "datasets/list_file.h"
#include "tools/command.h"
#include "train/beta_calibration.h"
#include "train/rejection_profile.h"
#include "train/training_data.h"

LOOKOUT_COMMAND(Convert, "convert", "convert a classical cascade to the weighted cascade (beta calibration)") {
  namespace po = lookout::tools::po;
  namespace cs = lookout::cascade;
  std::string model, out, pos_list, pos_root, neg_list, neg_root;
  double target = 0;
  bool mirror = false;
  po::options_description opts("options");
  opts.add_options()
      ("model", po::value(&model)->required(), "classical cascade (.lkm)")
      ("out", po::value(&out)->required(), "weighted cascade to write (.lkm)")
      ("pos-list", po::value(&pos_list)->required(), "positive crops for the calibration")
      ("pos-root", po::value(&pos_root), "folder the list is relative to (default: the list's folder)")
      ("mirror-positives", po::bool_switch(&mirror), "add left-right mirrors of the positives")
      ("target-hit-rate", po::value(&target)->default_value(0),
       "hit rate the weighted cascade keeps on the positives (0: the classical cascade's)")
      ("neg-list", po::value(&neg_list), "negative images: report where each rule rejects their windows")
      ("neg-root", po::value(&neg_root), "folder the negative list is relative to");
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv,
        "convert --model IN.lkm --out OUT.lkm --pos-list LIST [options]", opts, vm))
    return 0;
  if (target < 0 || target > 1) throw lookout::tools::UsageError("--target-hit-rate must be in [0, 1]");
  const cs::Model m = cs::LoadModel(model);
  if (m.classical.num_stages() == 0) throw std::runtime_error(model + ": the cascade has no stage");
  const std::filesystem::path pl = pos_list;
  lookout::ConsoleProgress bar;
  const auto pos = lookout::train::LoadPositiveWindows(
      pl, pos_root.empty() ? pl.parent_path() : std::filesystem::path(pos_root), m.classical.hog(),
      mirror, 0, bar.Callback());
  bar.Finish();
  for (const auto& s : pos.skipped) std::printf("  skipped %s: %s\n", s.path.c_str(), s.reason.c_str());
  if (pos.count == 0) throw std::runtime_error(pos_list + ": no usable positive");
  lookout::train::BetaCalibration cal;
  const cs::WeightedCascade w = lookout::train::CalibrateWeightedCascade(
      m.classical, pos.descriptors.data(), pos.count, target, &cal);
  cs::Provenance p = m.classical.provenance();
  p.tool = "lookout 0.1.0 convert (" + p.tool + ")";
  p.notes = (p.notes.empty() ? "" : p.notes + "\n") + cal.Summary() + " on " + pos_list;
  p.created = cs::Provenance::NowUtc();
  cs::SaveModel(out, w.WithProvenance(p));

  std::printf("calibration on %d positive windows (%s)\n", cal.positives, pos_list.c_str());
  std::printf("  classical hit rate %.5f, target %.5f, weighted hit rate %.5f\n",
              cal.classical_hit_rate, cal.target_hit_rate, cal.achieved_hit_rate);
  std::printf("  omega_max %.6g\n  stage    beta      rejected positives\n", w.omega_max());
  for (size_t l = 0; l < cal.beta.size(); ++l)
    std::printf("  %5zu  %.6f  %d\n", l + 1, cal.beta[l], cal.rejected[l]);

  if (!neg_list.empty()) {
    const std::filesystem::path nl = neg_list;
    const auto entries = lookout::datasets::ReadListFile(
        nl, neg_root.empty() ? nl.parent_path() : std::filesystem::path(neg_root));
    std::vector<cv::Mat> images;
    int skipped = 0;
    for (const auto& e : entries) {
      cv::Mat img = cv::imread(e.path.string(), cv::IMREAD_ANYCOLOR);
      if (img.empty() || img.depth() != CV_8U) {
        std::printf("  skipped %s: not a readable 8-bit image\n", e.path.string().c_str());
        ++skipped;
        continue;
      }
      images.push_back(img);
    }
    const auto rc = lookout::train::MeasureRejection(cs::CascadeEvaluator(m.classical), images);
    const auto rw = lookout::train::MeasureRejection(cs::CascadeEvaluator(w), images);
    std::printf("\nnegative windows of %zu images (%d skipped; pyramid from scale 1, step 1.25): %lld\n",
                images.size(), skipped, (long long)rc.windows);
    std::printf("  stage  classical rejected  share    weighted rejected  share\n");
    for (size_t l = 0; l < rc.rejected_at.size(); ++l)
      std::printf("  %5zu  %17lld  %.5f  %17lld  %.5f\n", l + 1, (long long)rc.rejected_at[l],
                  double(rc.rejected_at[l]) / rc.windows, (long long)rw.rejected_at[l],
                  double(rw.rejected_at[l]) / rw.windows);
    std::printf("  accepted (FPPW): classical %lld (%.3g), weighted %lld (%.3g)\n",
                (long long)rc.accepted, rc.AcceptedShare(), (long long)rw.accepted, rw.AcceptedShare());
    std::printf("  mean stages evaluated per window: classical %.3f, weighted %.3f\n", rc.mean_stages,
                rw.mean_stages);
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
