#include "train/stump_learner.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

namespace lookout::train {

StumpLearner::StumpLearner(const std::vector<const float*>& samples, int dims)
    : n_(static_cast<int>(samples.size())), dims_(dims) {
  const size_t n = n_;
  sorted_.resize(n * dims_);
  order_.resize(n * dims_);
  tbb::parallel_for(0, dims_, [&](int f) {
    std::vector<std::pair<float, uint32_t>> col(n);
    for (size_t i = 0; i < n; ++i) col[i] = {samples[i][f], static_cast<uint32_t>(i)};
    std::sort(col.begin(), col.end());  // by value, then index: a total, deterministic order
    float* v = sorted_.data() + f * n;
    uint32_t* o = order_.data() + f * n;
    for (size_t i = 0; i < n; ++i) {
      v[i] = col[i].first;
      o[i] = col[i].second;
    }
  });
}

namespace {

struct Candidate {
  double gain = -1.0;
  int split = -1;     // last index of the left part
  double v1 = 0, v2 = 0;
};

}  // namespace

cascade::Stump StumpLearner::FindBest(const std::vector<double>& w,
                                      const std::vector<int8_t>& y) const {
  const size_t n = n_;
  // Interleaved (w, w*y) so the scan gathers one 16-byte pair per sample.
  std::vector<std::pair<double, double>> ws(n);
  double W = 0, S = 0;
  for (size_t i = 0; i < n; ++i) {
    ws[i] = {w[i], w[i] * y[i]};
    W += w[i];
    S += w[i] * y[i];
  }
  std::vector<Candidate> best(dims_);
  tbb::parallel_for(tbb::blocked_range<int>(0, dims_, 16), [&](const tbb::blocked_range<int>& r) {
    for (int f = r.begin(); f < r.end(); ++f) {
      const float* v = sorted_.data() + f * n;
      const uint32_t* o = order_.data() + f * n;
      double wl = 0, sl = 0;
      Candidate c;
      for (size_t j = 0; j + 1 < n; ++j) {
        wl += ws[o[j]].first;
        sl += ws[o[j]].second;
        if (v[j] == v[j + 1]) continue;
        const double wr = W - wl, sr = S - sl;
        if (wl <= 0 || wr <= 0) continue;
        const double gain = sl * sl / wl + sr * sr / wr;
        if (gain > c.gain) c = {gain, static_cast<int>(j), sl / wl, sr / wr};
      }
      best[f] = c;
    }
  });
  int bf = -1;
  for (int f = 0; f < dims_; ++f)
    if (best[f].split >= 0 && (bf < 0 || best[f].gain > best[bf].gain)) bf = f;
  cascade::Stump s;
  if (bf < 0) {
    s.v1 = s.v2 = static_cast<float>(W > 0 ? S / W : 0.0);
    s.threshold = sorted_.empty() ? 0.f : sorted_[0];
    return s;
  }
  const Candidate& c = best[bf];
  const float* v = sorted_.data() + bf * n;
  const float lo = v[c.split], hi = v[c.split + 1];
  // The midpoint between the two values, unless rounding puts it on the upper one.
  float theta = lo + (hi - lo) * 0.5f;
  if (!(theta < hi) || theta < lo) theta = lo;
  s.feature = bf;
  s.threshold = theta;
  s.v1 = static_cast<float>(c.v1);
  s.v2 = static_cast<float>(c.v2);
  return s;
}

void StumpLearner::Eval(const cascade::Stump& s, std::vector<float>* h) const {
  const size_t n = n_;
  h->resize(n);
  const float* v = sorted_.data() + s.feature * n;
  const uint32_t* o = order_.data() + s.feature * n;
  for (size_t j = 0; j < n; ++j) (*h)[o[j]] = s.Eval(v[j]);
}

}  // namespace lookout::train
