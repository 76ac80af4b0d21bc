#include "cascade/cascade_evaluator.h"

#include <cassert>
#include <cmath>

namespace lookout::cascade {

CascadeEvaluator::CascadeEvaluator(const ClassicalCascade& c) : rule_(CascadeRule::kClassical) {
  Flatten(c);
  for (const Stage& s : c.stages()) threshold_.push_back(s.alpha());
}

CascadeEvaluator::CascadeEvaluator(const WeightedCascade& c) : rule_(CascadeRule::kWeighted) {
  Flatten(c.classical());
  threshold_ = c.beta();
  omega_max_ = c.omega_max();
}

void CascadeEvaluator::Flatten(const ClassicalCascade& c) {
  hog_ = c.hog();
  const int s = hog_.block_stride / hog_.cell_size;
  const int bs = hog_.BlockHistogramSize();
  const int nby = hog_.BlocksPerWindowY();
  for (const Stage& st : c.stages()) {
    for (const Stump& sp : st.stumps()) {
      // Feature layout of hog_grid.h: f = (bx * nby + by) * bs + k.
      const int k = sp.feature % bs, by = (sp.feature / bs) % nby, bx = sp.feature / (bs * nby);
      stumps_.push_back({by * s * bs, bx * s * bs + k, sp.threshold, sp.v1, sp.v2,
                         sp.PositiveValue(), sp.v1 > sp.v2});
    }
    stage_end_.push_back(static_cast<uint32_t>(stumps_.size()));
  }
}

float CascadeEvaluator::StageOrderedScore(int stop_stage, float margin) {
  return static_cast<float>(stop_stage) + 1.f / (1.f + std::exp(-margin));
}

WindowResult CascadeEvaluator::Evaluate(const hog::HogGrid& grid, int cx, int cy) const {
  assert(grid.options() == hog_);
  assert(cx >= 0 && cx < grid.windows_x() && cy >= 0 && cy < grid.windows_y());
  const float* base = grid.data() + grid.WindowBase(cx, cy);
  const int32_t bx = grid.blocks_x();
  const int L = num_stages();
  WindowResult r;
  if (L == 0) {
    r.accepted = true;
    r.score = 0.5f;
    return r;
  }
  const FlatStump* sp = stumps_.data();
  if (rule_ == CascadeRule::kClassical) {
    for (int k = 0; k < L; ++k) {
      const FlatStump* end = stumps_.data() + stage_end_[k];
      float sum = 0.f;
      for (; sp != end; ++sp) {
        const float x = base[sp->row * bx + sp->col];
        sum += x <= sp->threshold ? sp->v1 : sp->v2;
      }
      r.margin = sum - threshold_[k];
      if (sum < threshold_[k]) {
        r.stages_passed = k;
        r.score = StageOrderedScore(k, r.margin);
        return r;
      }
    }
  } else {
    const float inv = 1.f / omega_max_;
    float total = 0.f;
    for (int k = 0; k < L; ++k) {
      const FlatStump* end = stumps_.data() + stage_end_[k];
      float omega = 0.f;
      for (; sp != end; ++sp) {
        const float x = base[sp->row * bx + sp->col];
        if ((x <= sp->threshold) == sp->positive_when_low) omega += sp->positive_value;
      }
      total += omega;
      const float conf = total * inv;
      r.margin = (conf - threshold_[k]) * omega_max_;
      if (conf < threshold_[k]) {
        r.stages_passed = k;
        r.score = StageOrderedScore(k, r.margin);
        return r;
      }
    }
  }
  r.stages_passed = L;
  r.accepted = true;
  r.score = StageOrderedScore(L - 1, r.margin);
  return r;
}

void CascadeEvaluator::EvaluateAll(const hog::HogGrid& grid, std::vector<float>* scores,
                                   std::vector<int16_t>* stages_passed) const {
  const int wx = grid.windows_x(), wy = grid.windows_y();
  scores->resize(static_cast<size_t>(wx) * wy);
  if (stages_passed) stages_passed->resize(scores->size());
  for (int cy = 0; cy < wy; ++cy)
    for (int cx = 0; cx < wx; ++cx) {
      const WindowResult r = Evaluate(grid, cx, cy);
      const size_t i = static_cast<size_t>(cy) * wx + cx;
      (*scores)[i] = r.score;
      if (stages_passed) (*stages_passed)[i] = static_cast<int16_t>(r.stages_passed);
    }
}

}  // namespace lookout::cascade
