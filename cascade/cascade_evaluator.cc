#include "cascade/cascade_evaluator.h"

#include "hogcore/simd_target.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <climits>
#include <stdexcept>

// Last: it opens the target regions (and brings <immintrin.h> on x86).
#include "hogcore/simd_pragmas.h"

namespace lookout::cascade {

CascadeEvaluator::CascadeEvaluator(const ClassicalCascade& c) : rule_(CascadeRule::kClassical) {
  Flatten(c);
  for (const Stage& s : c.stages()) threshold_.push_back(s.alpha());
}

const char* WeightedScoreName(WeightedScore s) {
  return s == WeightedScore::kConfidence ? "paper" : "signed";
}

WeightedScore ParseWeightedScore(const std::string& name) {
  if (name == "signed") return WeightedScore::kSignedConfidence;
  if (name == "paper") return WeightedScore::kConfidence;
  throw std::invalid_argument("weighted score '" + name + "': expected 'signed' or 'paper'");
}

CascadeEvaluator::CascadeEvaluator(const WeightedCascade& c, WeightedScore score)
    : rule_(CascadeRule::kWeighted), weighted_score_(score) {
  Flatten(c.classical());
  threshold_ = c.beta();
  omega_max_ = c.omega_max();
  // The range of the signed sum sum_l r_l over all stumps, for an affine map into
  // [L - 0.5, L]: no sigmoid, so no saturation into ties among strong windows.
  double lo = 0, hi = 0;
  for (const Stage& st : c.stages()) st.ScoreRange(&lo, &hi);
  signed_min_ = static_cast<float>(lo);
  signed_scale_ = hi > lo ? static_cast<float>(1.0 / (hi - lo)) : 0.f;
}

void CascadeEvaluator::FeatureOffset(int feature, int32_t* row, int32_t* col) const {
  // Feature layout of hog_grid.h: f = (bx * nby + by) * bs + k.
  const int s = hog_.block_stride / hog_.cell_size;
  const int bs = hog_.BlockHistogramSize();
  const int nby = hog_.BlocksPerWindowY();
  const int k = feature % bs, by = (feature / bs) % nby, bx = feature / (bs * nby);
  *row = by * s * bs;
  *col = bx * s * bs + k;
}

void CascadeEvaluator::Flatten(const ClassicalCascade& c) {
  hog_ = c.hog();
  for (const Stage& st : c.stages()) {
    split_begin_.push_back(static_cast<uint32_t>(splits_.size()));
    stage_trees_.push_back(st.trees() ? 1 : 0);
    for (const Split& q : st.splits()) {
      FlatSplit f{0, 0, q.threshold};
      FeatureOffset(q.feature, &f.row, &f.col);
      splits_.push_back(f);
    }
    for (const Stump& sp : st.stumps()) {
      FlatStump f{0, 0, sp.threshold, sp.v1, sp.v2, sp.PositiveValue(), sp.v1 > sp.v2};
      FeatureOffset(sp.feature, &f.row, &f.col);
      stumps_.push_back(f);
    }
    stage_end_.push_back(static_cast<uint32_t>(stumps_.size()));
  }
}

float CascadeEvaluator::StageOrderedScore(int stop_stage, float margin) {
  const float e = static_cast<float>(stop_stage);
  const float s = e + 1.f / (1.f + std::exp(-margin));
  // A rejected window (margin < 0) must stay below e + 0.5 even where the float sum rounds
  // up to it (|margin| tiny): the decision threshold L - 0.5 relies on it.
  return margin < 0.f ? std::min(s, std::nextafter(e + 0.5f, e)) : s;
}

namespace {

// Rejected at stage e with confidence conf < beta: e + 0.5 * conf / beta, kept below e + 0.5.
float WeightedRejectedScore(int e, float conf, float beta) {
  const float x = beta > 0.f ? std::clamp(conf / beta, 0.f, 1.f) : 0.f;
  const float base = static_cast<float>(e);
  return std::min(base + 0.5f * x, std::nextafter(base + 0.5f, base));
}

// Accepted: L - 0.5 + 0.5 * x, x in [0, 1].
float WeightedAcceptedScore(int L, float x) {
  return static_cast<float>(L) - 0.5f + 0.5f * std::clamp(x, 0.f, 1.f);
}

}  // namespace

WindowResult CascadeEvaluator::Evaluate(const hog::HogGrid& grid, int cx, int cy) const {
  assert(grid.options() == hog_);
  assert(cx >= 0 && cx < grid.windows_x() && cy >= 0 && cy < grid.windows_y());
  const float* base = grid.data() + grid.WindowBase(cx, cy);
  const int32_t bx = grid.blocks_x();
  if (num_stages() == 0) {
    WindowResult r;
    r.accepted = true;
    r.score = 0.5f;
    return r;
  }
  if (rule_ == CascadeRule::kClassical) return ResumeClassical(base, bx, 0);
  return weighted_score_ == WeightedScore::kSignedConfidence
             ? ResumeWeighted<true>(base, bx, 0, 0.f, 0.f)
             : ResumeWeighted<false>(base, bx, 0, 0.f, 0.f);
}

inline bool CascadeEvaluator::EndStageClassical(int k, float sum, WindowResult* r) const {
  // SPEC §4, Eq. 5: stage k passes when r_k >= alpha_k.
  const int L = num_stages();
  r->margin = sum - threshold_[k];
  if (sum < threshold_[k]) {
    r->stages_passed = k;
    r->score = StageOrderedScore(k, r->margin);
    return false;
  }
  if (k == L - 1) {
    r->stages_passed = L;
    r->accepted = true;
    r->score = StageOrderedScore(L - 1, r->margin);
    return false;
  }
  return true;
}

template <bool kSigned>
inline bool CascadeEvaluator::EndStageWeighted(int k, float omega, float stage_sum, float* total,
                                               float* signed_total, WindowResult* r) const {
  // SPEC §4, Eq. 6-8: C_l = sum_{i<=l} omega_i / omega_max, compared to beta_l after each
  // stage. The signed sum only ranks the accepted windows; it never changes a decision.
  const int L = num_stages();
  const float inv = 1.f / omega_max_;
  *total += omega;
  if constexpr (kSigned) *signed_total += stage_sum;
  const float conf = *total * inv;
  r->margin = (conf - threshold_[k]) * omega_max_;
  if (conf < threshold_[k]) {
    r->stages_passed = k;
    r->score = WeightedRejectedScore(k, conf, threshold_[k]);
    return false;
  }
  if (k == L - 1) {
    r->stages_passed = L;
    r->accepted = true;
    if constexpr (kSigned) {
      r->score = WeightedAcceptedScore(L, (*signed_total - signed_min_) * signed_scale_);
    } else {
      const float b = threshold_[k];
      r->score = WeightedAcceptedScore(L, (conf - b) / std::max(1.f - b, 1e-6f));
    }
    return false;
  }
  return true;
}

WindowResult CascadeEvaluator::ResumeClassical(const float* base, int32_t bx, int k0) const {
  WindowResult r;
  const FlatStump* sp = stumps_.data() + (k0 ? stage_end_[k0 - 1] : 0);
  for (int k = k0;; ++k) {
    const FlatStump* end = stumps_.data() + stage_end_[k];
    float sum = 0.f;
    if (!stage_trees_[k]) {
      for (; sp != end; ++sp) {
        const float x = base[sp->row * bx + sp->col];
        sum += x <= sp->threshold ? sp->v1 : sp->v2;
      }
    } else {
      for (const FlatSplit* q = splits_.data() + split_begin_[k]; sp != end; sp += 2, ++q) {
        const FlatStump* l = sp + (base[q->row * bx + q->col] <= q->threshold ? 0 : 1);
        const float x = base[l->row * bx + l->col];
        sum += x <= l->threshold ? l->v1 : l->v2;
      }
    }
    if (!EndStageClassical(k, sum, &r)) return r;
  }
}

template <bool kSigned>
WindowResult CascadeEvaluator::ResumeWeighted(const float* base, int32_t bx, int k0, float total,
                                              float signed_total) const {
  // omega_i sums the positive-decision values of stage i's stumps that voted "person"
  // (Eq. 8); the signed variant also sums every stump's output h(x) (one add per stump).
  WindowResult r;
  const FlatStump* sp = stumps_.data() + (k0 ? stage_end_[k0 - 1] : 0);
  for (int k = k0;; ++k) {
    const FlatStump* end = stumps_.data() + stage_end_[k];
    float omega = 0.f, stage_sum = 0.f;
    auto add = [&](const FlatStump* l) {
      const float x = base[l->row * bx + l->col];
      const bool low = x <= l->threshold;
      if (low == l->positive_when_low) omega += l->positive_value;
      if constexpr (kSigned) stage_sum += low ? l->v1 : l->v2;
    };
    if (!stage_trees_[k]) {
      for (; sp != end; ++sp) add(sp);
    } else {
      for (const FlatSplit* q = splits_.data() + split_begin_[k]; sp != end; sp += 2, ++q)
        add(sp + (base[q->row * bx + q->col] <= q->threshold ? 0 : 1));
    }
    if (!EndStageWeighted<kSigned>(k, omega, stage_sum, &total, &signed_total, &r)) return r;
  }
}

namespace {

// Rules of the batch kernel: the classical sum, or the weighted omega (and signed sum).
constexpr int kBatchClassical = 0, kBatchPaper = 1, kBatchSigned = 2;

// Per-thread batch state, reused from call to call. off: each window's base in floats
// (padded with kLanes valid bases so that full-width gathers never leave the grid), id:
// its index in the caller's cells, total / signed_total: the weighted running sums.
struct BatchScratch {
  std::vector<int32_t> off;
  std::vector<uint32_t> id;
  std::vector<float> total, signed_total;
  std::vector<int32_t> stump_off, split_off;
};

}  // namespace

// The batch kernel, once per target.
#define LOOKOUT_BATCH_AVX2 0
#define LOOKOUT_BATCH_AVX512 0
#define LOOKOUT_BATCH_IMPL EvaluateManyBaseline
#include "cascade/cascade_evaluator_batch.inc"
#undef LOOKOUT_BATCH_AVX2
#undef LOOKOUT_BATCH_AVX512
#undef LOOKOUT_BATCH_IMPL

#if LOOKOUT_SIMD_X86
}  // namespace lookout::cascade
LOOKOUT_TARGET_AVX2_BEGIN
namespace lookout::cascade {
#define LOOKOUT_BATCH_AVX2 1
#define LOOKOUT_BATCH_AVX512 0
#define LOOKOUT_BATCH_IMPL EvaluateManyAvx2
#include "cascade/cascade_evaluator_batch.inc"
#undef LOOKOUT_BATCH_AVX2
#undef LOOKOUT_BATCH_AVX512
#undef LOOKOUT_BATCH_IMPL
}  // namespace lookout::cascade
LOOKOUT_TARGET_END

LOOKOUT_TARGET_AVX512_BEGIN
namespace lookout::cascade {
#define LOOKOUT_BATCH_AVX2 0
#define LOOKOUT_BATCH_AVX512 1
#define LOOKOUT_BATCH_IMPL EvaluateManyAvx512
#include "cascade/cascade_evaluator_batch.inc"
#undef LOOKOUT_BATCH_AVX2
#undef LOOKOUT_BATCH_AVX512
#undef LOOKOUT_BATCH_IMPL
}  // namespace lookout::cascade
LOOKOUT_TARGET_END
namespace lookout::cascade {
#endif

template <int kRule>
void CascadeEvaluator::EvaluateManyImpl(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                                        WindowResult* results) const {
  using Impl = void (CascadeEvaluator::*)(const hog::HogGrid&, std::span<const cv::Point>,
                                          WindowResult*) const;
  const Impl baseline = &CascadeEvaluator::EvaluateManyBaseline<kRule>;
#if LOOKOUT_SIMD_X86
  const Impl impl = hog::PickForActiveTarget(baseline, &CascadeEvaluator::EvaluateManyAvx2<kRule>,
                                             &CascadeEvaluator::EvaluateManyAvx512<kRule>);
#else
  const Impl impl = baseline;
#endif
  (this->*impl)(grid, cells, results);
}

void CascadeEvaluator::EvaluateMany(const hog::HogGrid& grid, std::span<const cv::Point> cells,
                                    WindowResult* results) const {
  assert(grid.options() == hog_);
  if (cells.empty()) return;
  // Gathers address the grid with 32-bit offsets; a larger grid (never met in practice)
  // and the empty cascade go window by window.
  if (num_stages() == 0 || grid.bytes() / sizeof(float) > size_t(INT32_MAX) - 64) {
    for (size_t i = 0; i < cells.size(); ++i) results[i] = Evaluate(grid, cells[i].x, cells[i].y);
    return;
  }
  if (rule_ == CascadeRule::kClassical)
    EvaluateManyImpl<kBatchClassical>(grid, cells, results);
  else if (weighted_score_ == WeightedScore::kSignedConfidence)
    EvaluateManyImpl<kBatchSigned>(grid, cells, results);
  else
    EvaluateManyImpl<kBatchPaper>(grid, cells, results);
}

void CascadeEvaluator::EvaluateAll(const hog::HogGrid& grid, std::vector<float>* scores,
                                   std::vector<int16_t>* stages_passed) const {
  const int wx = grid.windows_x(), wy = grid.windows_y();
  scores->resize(static_cast<size_t>(std::max(wx, 0)) * std::max(wy, 0));
  if (stages_passed) stages_passed->resize(scores->size());
  std::vector<cv::Point> cells(std::max(wx, 0));
  std::vector<WindowResult> row(cells.size());
  for (int cy = 0; cy < wy; ++cy) {
    for (int cx = 0; cx < wx; ++cx) cells[cx] = {cx, cy};
    EvaluateMany(grid, cells, row.data());
    for (int cx = 0; cx < wx; ++cx) {
      const size_t i = static_cast<size_t>(cy) * wx + cx;
      (*scores)[i] = row[cx].score;
      if (stages_passed) (*stages_passed)[i] = static_cast<int16_t>(row[cx].stages_passed);
    }
  }
}

}  // namespace lookout::cascade
