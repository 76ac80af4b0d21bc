// `lookout convert`: classical cascade -> weighted cascade (SPEC §4, Eq. 6-8), with the
// per-stage betas calibrated on a positive set (train/beta_calibration.h), the target hit
// rate given, the classical cascade's, or picked on calibration negatives so that the
// weighted rule accepts no more of their windows than a target share. Prints the
// calibration and, given negative images, where each rule rejects their windows.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <optional>

#include "cascade/model_file.h"
#include "common/progress.h"
#include "common/version.h"
#include "datasets/list_file.h"
#include "tools/command.h"
#include "train/beta_calibration.h"
#include "train/operating_point.h"
#include "train/rejection_profile.h"
#include "train/training_data.h"

LOOKOUT_COMMAND(Convert, "convert", "convert a classical cascade to the weighted cascade (beta calibration)") {
  namespace po = lookout::tools::po;
  namespace cs = lookout::cascade;
  std::string model, out, pos_list, pos_root, neg_list, neg_root, cal_neg_list, cal_neg_root;
  std::string op_neg_list, op_neg_root;
  double target = 0, target_fppw = 0;
  bool mirror = false;
  po::options_description opts("options");
  opts.add_options()
      ("model", po::value(&model)->required(), "FILE: classical cascade (.lkm)")
      ("output", po::value(&out)->required(), "FILE: weighted cascade to write (.lkm)")
      ("pos-list", po::value(&pos_list)->required(), "FILE: list of positive crops for the calibration")
      ("pos-root", po::value(&pos_root), "DIR: folder the list is relative to (default: the list's folder)")
      ("target-hit-rate", po::value(&target)->default_value(0),
       "hit rate the weighted cascade keeps on the positives (0: the classical cascade's)")
      ("calib-neg-list", po::value(&cal_neg_list),
       "negative images (never the split you report on) to pick the target hit rate: the largest "
       "whose weighted cascade accepts at most --target-fppw of their windows")
      ("calib-neg-root", po::value(&cal_neg_root), "DIR: folder the calibration negative list is relative to")
      ("target-fppw", po::value(&target_fppw)->default_value(0),
       "with --calib-neg-list: share of their windows the weighted cascade may accept (0: the "
       "classical cascade's share)")
      ("operating-neg-list", po::value(&op_neg_list),
       "negative images (never the split you report on) to set the model's operating point: the "
       "lowest score at which it reports no more of their windows than the classical rule "
       "accepts (detectors report from there by default; rankings and decisions unchanged)")
      ("operating-neg-root", po::value(&op_neg_root), "DIR: folder the operating negative list is relative to")
      ("neg-list", po::value(&neg_list), "FILE: list of negative images: report where each rule rejects their windows")
      ("neg-root", po::value(&neg_root), "DIR: folder the negative list is relative to");
  lookout::tools::AddSwitch(opts, "mirror-positives", "add left-right mirrors of the positives", &mirror);
  po::variables_map vm;
  if (!lookout::tools::ParseCommandLine(argc, argv,
        "convert --model IN.lkm --output OUT.lkm --pos-list LIST [options]", opts, vm,
        nullptr, {{"out", "output", "a file", nullptr}}))
    return 0;
  if (target < 0 || target > 1) throw lookout::tools::UsageError("--target-hit-rate must be in [0, 1]");
  if (target_fppw < 0 || target_fppw >= 1) throw lookout::tools::UsageError("--target-fppw must be in [0, 1)");
  if (cal_neg_list.empty() && (vm.count("calib-neg-root") || !vm["target-fppw"].defaulted()))
    throw lookout::tools::UsageError("--calib-neg-root and --target-fppw go with --calib-neg-list");
  if (op_neg_list.empty() && vm.count("operating-neg-root"))
    throw lookout::tools::UsageError("--operating-neg-root goes with --operating-neg-list");
  if (!cal_neg_list.empty() && !vm["target-hit-rate"].defaulted())
    throw lookout::tools::UsageError("give --target-hit-rate or --calib-neg-list, not both");
  // Readable 8-bit images of a list; the others are reported and counted.
  const auto read_images = [](const std::string& list, const std::string& root, int* skipped) {
    const std::filesystem::path l = list;
    const auto entries = lookout::datasets::ReadListFile(
        l, root.empty() ? l.parent_path() : std::filesystem::path(root));
    std::vector<cv::Mat> images;
    for (const auto& e : entries) {
      cv::Mat img = cv::imread(e.path.string(), cv::IMREAD_ANYCOLOR);
      if (img.empty() || img.depth() != CV_8U) {
        std::printf("  skipped %s (list line %d): not a readable 8-bit image\n", e.path.string().c_str(), e.line);
        ++*skipped;
        continue;
      }
      images.push_back(img);
    }
    return images;
  };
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
  std::optional<cs::WeightedCascade> calibrated;
  std::string cal_source = pos_list;
  if (cal_neg_list.empty()) {
    calibrated = lookout::train::CalibrateWeightedCascade(m.classical, pos.descriptors.data(),
                                                          pos.count, target, &cal);
  } else {
    int cal_skipped = 0;
    const auto cal_images = read_images(cal_neg_list, cal_neg_root, &cal_skipped);
    if (cal_images.empty()) throw std::runtime_error(cal_neg_list + ": no usable negative image");
    const auto negs = lookout::train::MeasureNegativeConfidences(m.classical, cal_images);
    calibrated = lookout::train::CalibrateWeightedCascadeToFppw(
        m.classical, pos.descriptors.data(), pos.count, negs, target_fppw, &cal);
    cal_source += " and " + cal_neg_list + " (" + std::to_string(cal_images.size()) + " images, " +
                  std::to_string(cal_skipped) + " skipped)";
  }
  std::string op_summary;
  if (!op_neg_list.empty()) {
    int op_skipped = 0;
    const auto op_images = read_images(op_neg_list, op_neg_root, &op_skipped);
    if (op_images.empty()) throw std::runtime_error(op_neg_list + ": no usable negative image");
    const auto op = lookout::train::ChooseOperatingPoint(m.classical, *calibrated, op_images);
    calibrated = calibrated->WithOperatingMinScore(op.min_score);
    op_summary = op.Summary() + " of " + op_neg_list + " (" + std::to_string(op_images.size()) +
                 " images, " + std::to_string(op_skipped) + " skipped; pyramid from scale 1, step 1.25)";
  }
  const cs::WeightedCascade& w = *calibrated;
  cs::Provenance p = m.classical.provenance();
  p.tool = std::string(lookout::kProgramVersion) + " convert (" + p.tool + ")";
  p.notes = (p.notes.empty() ? "" : p.notes + "\n") + cal.Summary() + " on " + cal_source;
  if (!op_summary.empty()) p.notes += "\n" + op_summary;
  p.created = cs::Provenance::NowUtc();
  cs::SaveModel(out, w.WithProvenance(p));

  std::printf("calibration on %d positive windows (%s)\n", cal.positives, pos_list.c_str());
  std::printf("  classical hit rate %.5f, target %.5f, weighted hit rate %.5f\n",
              cal.classical_hit_rate, cal.target_hit_rate, cal.achieved_hit_rate);
  if (cal.negative_windows > 0)
    std::printf("  target hit rate picked on %lld calibration negative windows (pyramid from scale 1, "
                "step 1.25): FPPW target %.3g, weighted accepts %lld (%.3g), classical %lld (%.3g)\n",
                (long long)cal.negative_windows, cal.target_fppw, (long long)cal.weighted_negatives_accepted,
                double(cal.weighted_negatives_accepted) / cal.negative_windows,
                (long long)cal.classical_negatives_accepted,
                double(cal.classical_negatives_accepted) / cal.negative_windows);
  if (!op_summary.empty()) std::printf("  %s\n", op_summary.c_str());
  std::printf("  omega_max %.6g\n  stage    beta      rejected positives\n", w.omega_max());
  for (size_t l = 0; l < cal.beta.size(); ++l)
    std::printf("  %5zu  %.6f  %d\n", l + 1, cal.beta[l], cal.rejected[l]);

  if (!neg_list.empty()) {
    int skipped = 0;
    const auto images = read_images(neg_list, neg_root, &skipped);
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
