// CascadeEvaluator: the fast per-window evaluation of a cascade on a dense HOG grid, for
// the runtime detector, negative mining and evaluation. The stumps are flattened into one
// array whose entries hold their feature's offset split as row * blocks_x + col, so one
// window of any grid (any image size) costs one multiply-add and one load per stump, and
// evaluation stops at the first stage the window fails (early rejection).
//
// Rules: kClassical (stage k passes when r_k >= alpha_k) and kWeighted (stage l passes
// when C_l >= beta_l, SPEC §4 Eq. 6-8). Both give bit-identical decisions to
// ClassicalCascade::StagesPassed / WeightedCascade::StagesPassed on the window's
// descriptor (tested).
//
// Score (for ranking and DET curves, also of rejected windows), stage-ordered: a window
// rejected at stage e (0-based) scores in [e, e + 0.5), an accepted one in [L - 0.5, L], so
// more stages passed always ranks higher and DecisionThreshold() = L - 0.5 separates
// accepted from rejected. Within a stage:
// - classical: score = e + 1 / (1 + exp(-m)), e the stage where evaluation stopped (the
//   failed stage, or the last stage when accepted) and m = r_e - alpha_e its margin.
// - weighted, rejected at e: score = e + 0.5 * C_e / beta_e (increasing in C_e).
// - weighted, accepted: by the WeightedScore option (docs/notes/weighted_cascade.md):
//   kConfidence, the paper's (SPEC §4: "the final C is the detection score"):
//     score = L - 0.5 + 0.5 * (C_L - beta_L) / (1 - beta_L);
//   kSignedConfidence (the default, it ranks better on held-out data): the same decisions,
//   accepted windows ranked by S = (1 / omega_max) * sum over all stumps of h(x), i.e. Eq. 6
//   with the rejection outputs v1 counted too (S = sum_l r_l / omega_max):
//     score = L - 0.5 + 0.5 * (S - S_min) / (S_max - S_min), S_min / S_max the smallest /
//     largest S the stumps allow.
//   Both are affine in their quantity (no sigmoid), so strong windows do not saturate into
//   ties at the top of a DET curve.
// The weighted margin stays (C_e - beta_e) * omega_max, in the classical rule's units.
//
// Depth-2 trees (Stage::trees): the split's feature is loaded, then the chosen leaf stump's;
// in the batch kernel each lane's leaf is picked by blends, two gathers per tree.
//
// Batch evaluation (EvaluateMany): the same results window by window, computed stage by
// stage over the batch (breadth first): each stump's feature is gathered for 16 (AVX-512)
// or 8 (AVX2) windows at once (whichever hog::ActiveSimdTarget() names; one at a time on
// the baseline), summed per window in the same stump order as Evaluate, and
// the windows rejected by a stage leave the batch; the few windows left run on alone.
// Bit-identical to Evaluate (tested), since every per-window float operation and its order
// are the same.
//
// Immutable after construction; Evaluate and EvaluateMany are const and thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cascade/classical_cascade.h"
#include "cascade/weighted_cascade.h"
#include "hogcore/hog_grid.h"

namespace lookout::cascade {

enum class CascadeRule { kClassical, kWeighted };

// How the weighted rule scores the windows it accepts (see above). Decisions are the same.
enum class WeightedScore {
  kSignedConfidence,  // default: S = sum_l r_l / omega_max
  kConfidence,        // the paper's final C_L (Eq. 6)
};
// "signed" / "paper"; parsing throws std::invalid_argument naming the bad value.
const char* WeightedScoreName(WeightedScore s);
WeightedScore ParseWeightedScore(const std::string& name);

struct WindowResult {
  int stages_passed = 0;   // 0..num_stages
  bool accepted = false;   // stages_passed == num_stages
  float margin = 0.f;      // at the stage where evaluation stopped (see above)
  float score = 0.f;       // stage-ordered score (see above)
};

class CascadeEvaluator {
 public:
  explicit CascadeEvaluator(const ClassicalCascade& cascade);   // classical rule
  explicit CascadeEvaluator(const WeightedCascade& cascade,     // weighted rule
                            WeightedScore score = WeightedScore::kSignedConfidence);

  CascadeRule rule() const { return rule_; }
  WeightedScore weighted_score() const { return weighted_score_; }
  const hog::HogOptions& hog() const { return hog_; }
  int num_stages() const { return static_cast<int>(stage_end_.size()); }
  float DecisionThreshold() const { return num_stages() - 0.5f; }

  // Evaluates the window whose top-left cell is (cx, cy). Requires grid.options() == hog(),
  // 0 <= cx < grid.windows_x(), 0 <= cy < grid.windows_y() (checked only in debug builds).
  // A cascade with no stage accepts every window with score 0.5.
  WindowResult Evaluate(const hog::HogGrid& grid, int cx, int cy) const;

  // Evaluates the windows whose top-left cells are cells[i], results[i] == Evaluate(grid,
  // cells[i].x, cells[i].y) bit for bit, for any order and repetition of the cells.
  // Requires what Evaluate requires of each cell and results to hold cells.size() entries.
  // Faster than one Evaluate per window for batches of tens of windows or more (rows of a
  // grid); uses per-thread scratch buffers.
  void EvaluateMany(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                    WindowResult* results) const;

  // Evaluates every window of the grid, scores[cy * windows_x + cx] (WindowScorer layout),
  // and optionally the stages passed by each.
  void EvaluateAll(const hog::HogGrid& grid, std::vector<float>* scores,
                   std::vector<int16_t>* stages_passed = nullptr) const;

  // Weighted rule: the range (max - min) of the signed sum sum_l r_l over every window, which
  // maps accepted windows' sums affinely onto [L - 0.5, L] (0 for the classical rule).
  float signed_range() const { return signed_scale_ > 0.f ? 1.f / signed_scale_ : 0.f; }

  // The stage-ordered score from the stopping stage and its margin (see above).
  static float StageOrderedScore(int stop_stage, float margin);

 private:
  void Flatten(const ClassicalCascade& c);
  // Scalar evaluation from stage k0 on, given the weighted running sums of stages < k0.
  WindowResult ResumeClassical(const float* base, int32_t blocks_x, int k0) const;
  template <bool kSigned>
  WindowResult ResumeWeighted(const float* base, int32_t blocks_x, int k0, float total,
                              float signed_total) const;
  // The end of stage k given its sums: false, with *r final, when evaluation stops there.
  bool EndStageClassical(int k, float sum, WindowResult* r) const;
  template <bool kSigned>
  bool EndStageWeighted(int k, float omega, float stage_sum, float* total, float* signed_total,
                        WindowResult* r) const;
  // The batch kernel of the active SIMD target (hog::ActiveSimdTarget), and one per target.
  template <int kRule>
  void EvaluateManyImpl(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                        WindowResult* results) const;
  template <int kRule>
  void EvaluateManyBaseline(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                            WindowResult* results) const;
  template <int kRule>
  void EvaluateManyAvx2(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                        WindowResult* results) const;
  template <int kRule>
  void EvaluateManyAvx512(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                          WindowResult* results) const;

  struct FlatStump {
    int32_t row;   // by * (block_stride / cell) * block_size: multiplied by blocks_x
    int32_t col;   // bx * (block_stride / cell) * block_size + k
    float threshold, v1, v2, positive_value;
    bool positive_when_low;  // the positive decision is x <= threshold
  };
  // A depth-2 tree's root split; its leaves are two consecutive FlatStumps (low, high).
  struct FlatSplit {
    int32_t row, col;
    float threshold;
  };
  // Row and column of a feature index in the grid's layout (see Flatten).
  void FeatureOffset(int feature, int32_t* row, int32_t* col) const;
  CascadeRule rule_ = CascadeRule::kClassical;
  hog::HogOptions hog_;
  std::vector<FlatStump> stumps_;
  std::vector<uint32_t> stage_end_;   // one past the stage's last stump (leaf, for trees)
  std::vector<FlatSplit> splits_;     // the trees' splits, stage after stage
  std::vector<uint32_t> split_begin_; // a tree stage's first split in splits_
  std::vector<uint8_t> stage_trees_;  // whether stage k holds trees
  std::vector<float> threshold_;      // alpha (classical) or beta (weighted) per stage
  float omega_max_ = 1.f;
  WeightedScore weighted_score_ = WeightedScore::kSignedConfidence;
  float signed_min_ = 0.f, signed_scale_ = 1.f;  // S_min * omega_max, 1 / ((S_max - S_min) * omega_max)
};

}  // namespace lookout::cascade
