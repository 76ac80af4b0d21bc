#include "train/train_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lookout::train {
namespace {

void Require(bool ok, const std::string& field, const std::string& value, const char* why) {
  if (!ok) throw std::invalid_argument("TrainOptions." + field + " = " + value + ": " + why);
}

}  // namespace

void TrainOptions::Validate() const {
  Require(!pos_list.empty(), "pos_list", "''", "a positive list is required");
  Require(!neg_list.empty(), "neg_list", "''", "a negative list is required");
  Require(num_positives >= 0, "num_positives", std::to_string(num_positives), "must be >= 0");
  Require(min_positives >= 1, "min_positives", std::to_string(min_positives), "must be >= 1");
  Require(num_stages >= 1 && num_stages <= 1000, "num_stages", std::to_string(num_stages),
          "must be in [1, 1000]");
  Require(min_hit_rate > 0 && min_hit_rate <= 1, "min_hit_rate", std::to_string(min_hit_rate),
          "must be in (0, 1]");
  Require(max_false_alarm > 0 && max_false_alarm < 1, "max_false_alarm",
          std::to_string(max_false_alarm), "must be in (0, 1)");
  Require(max_weak_per_stage >= 1, "max_weak_per_stage", std::to_string(max_weak_per_stage),
          "must be >= 1");
  Require(tree_depth == 1 || tree_depth == 2, "tree_depth", std::to_string(tree_depth),
          "must be 1 (stumps) or 2 (depth-2 trees)");
  Require(positive_jitter_px >= 0 && positive_jitter_px <= 64, "positive_jitter_px",
          std::to_string(positive_jitter_px), "must be in [0, 64]");
  Require(final_stage_weak >= 0, "final_stage_weak", std::to_string(final_stage_weak), "must be >= 0");
  Require(final_stage_false_alarm >= 0 && final_stage_false_alarm < 1, "final_stage_false_alarm",
          std::to_string(final_stage_false_alarm), "must be in [0, 1)");
  Require(final_stage_min_negatives >= 1, "final_stage_min_negatives",
          std::to_string(final_stage_min_negatives), "must be >= 1");
  Require(part_negative_share >= 0 && part_negative_share <= 0.9, "part_negative_share",
          std::to_string(part_negative_share), "must be in [0, 0.9]");
  Require(num_negatives >= 1, "num_negatives", std::to_string(num_negatives), "must be >= 1");
  Require(neg_scale_max > 0 && std::isfinite(neg_scale_max), "neg_scale_max",
          std::to_string(neg_scale_max), "must be > 0");
  Require(neg_scale_step > 1 && std::isfinite(neg_scale_step), "neg_scale_step",
          std::to_string(neg_scale_step), "must be > 1");
  Require(min_acceptance_ratio >= 0 && min_acceptance_ratio < 1, "min_acceptance_ratio",
          std::to_string(min_acceptance_ratio), "must be in [0, 1)");
  Require(threads >= 0, "threads", std::to_string(threads), "must be >= 0");
  Require(checkpoint_pause_ms >= 0, "checkpoint_pause_ms", std::to_string(checkpoint_pause_ms),
          "must be >= 0");
  hog.Validate();
}

std::string TrainOptions::Canonical() const {
  std::ostringstream o;
  o.precision(17);
  o << "stages=" << num_stages << " d=" << min_hit_rate << " f=" << max_false_alarm
    << " max_weak=" << max_weak_per_stage << " negatives=" << num_negatives
    << " positives=" << num_positives << " mirror_pos=" << mirror_positives
    << " mirror_neg=" << mirror_negatives << " neg_scale_max=" << neg_scale_max
    << " neg_scale_step=" << neg_scale_step << " min_acceptance=" << min_acceptance_ratio
    << " seed=" << seed << " hog=[" << hog.ToString() << "]";
  // Written only when not the paper's, so that earlier models' provenance and checkpoints
  // keep their exact text.
  if (tree_depth != 1) o << " tree_depth=" << tree_depth;
  if (positive_jitter_px > 0) o << " jitter_px=" << positive_jitter_px;
  if (final_stage_weak > 0)
    o << " final_weak=" << final_stage_weak << " final_f=" << final_stage_false_alarm
      << " final_min_neg=" << final_stage_min_negatives;
  if (neg_area_shrink) o << " neg_area_shrink=1";
  if (part_negative_share > 0) o << " part_negatives=" << part_negative_share;
  return o.str();
}

}  // namespace lookout::train
