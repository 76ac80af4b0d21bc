#include "train/beta_calibration.h"

#include <opencv2/imgproc.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hogcore/hog_extractor.h"
#include "train/rejection_profile.h"

namespace lookout::train {

std::string BetaCalibration::Summary() const {
  std::ostringstream o;
  o.precision(6);
  o << "beta calibrated on " << positives << " positives: target hit rate " << target_hit_rate
    << ", achieved " << achieved_hit_rate << " (classical " << classical_hit_rate
    << "), direct backward pruning";
  if (negative_windows > 0)
    o << "; target hit rate picked on " << negative_windows << " negative windows for FPPW <= "
      << target_fppw << ": weighted accepts " << weighted_negatives_accepted << ", classical "
      << classical_negatives_accepted;
  return o.str();
}

namespace {

// What the calibration needs of the positives: their confidences C_l (computed exactly as
// the weighted rule does, through a provisional WeightedCascade whose betas are unused)
// and the classical rule's verdict.
struct PositiveConfidences {
  size_t n = 0, L = 0;
  std::vector<std::vector<float>> conf;
  double classical_hit_rate = 0;
};

PositiveConfidences Measure(const cascade::ClassicalCascade& c, const float* pos, int count) {
  if (c.num_stages() == 0) throw std::invalid_argument("CalibrateWeightedCascade: no stage");
  if (count <= 0) throw std::invalid_argument("CalibrateWeightedCascade: no positive");
  PositiveConfidences p;
  p.n = count;
  p.L = c.num_stages();
  const size_t D = c.hog().DescriptorSize();
  const cascade::WeightedCascade probe(c, std::vector<float>(p.L, 0.f));
  p.conf.resize(p.n);
  std::vector<char> ok(p.n);
  tbb::parallel_for(size_t(0), p.n, [&](size_t i) {
    probe.Confidences(pos + i * D, &p.conf[i]);
    ok[i] = c.Accepts(pos + i * D);
  });
  p.classical_hit_rate = double(std::count(ok.begin(), ok.end(), 1)) / double(p.n);
  return p;
}

// Direct backward pruning keeping `keep` positives: the last threshold keeps the top `keep`
// of C_L; every earlier threshold is the lowest C_l among the positives the last one keeps,
// so no kept positive is lost early and each early stage rejects as many windows as it can.
std::vector<float> BackwardBetas(const PositiveConfidences& p, size_t keep) {
  const size_t L = p.L, n = p.n;
  std::vector<float> last(n);
  for (size_t i = 0; i < n; ++i) last[i] = p.conf[i][L - 1];
  std::sort(last.begin(), last.end());
  const float beta_last = last[n - std::clamp<size_t>(keep, 1, n)];
  std::vector<float> beta(L, beta_last);
  for (size_t i = 0; i < n; ++i)
    if (p.conf[i][L - 1] >= beta_last)
      for (size_t l = 0; l + 1 < L; ++l) beta[l] = std::min(beta[l], p.conf[i][l]);
  return beta;
}

size_t KeepFor(double hit_rate, size_t n) {
  return std::clamp<size_t>(static_cast<size_t>(std::ceil(hit_rate * double(n) - 1e-9)), 1, n);
}

// Fills the positives' part of the report for `beta` and returns the cascade.
cascade::WeightedCascade Finish(const cascade::ClassicalCascade& c, const float* pos,
                                const PositiveConfidences& p, std::vector<float> beta,
                                BetaCalibration* r) {
  r->positives = static_cast<int>(p.n);
  r->classical_hit_rate = p.classical_hit_rate;
  r->beta = std::move(beta);
  r->rejected.assign(p.L, 0);
  for (size_t i = 0; i < p.n; ++i)
    for (size_t l = 0; l < p.L; ++l)
      if (p.conf[i][l] < r->beta[l]) {
        ++r->rejected[l];
        break;
      }
  cascade::WeightedCascade w(c, r->beta);
  const size_t D = c.hog().DescriptorSize();
  size_t accepted = 0;
  for (size_t i = 0; i < p.n; ++i) accepted += w.StagesPassed(pos + i * D) == p.L;
  r->achieved_hit_rate = double(accepted) / double(p.n);
  return w;
}

int64_t Accepted(const NegativeConfidences& ng, const std::vector<float>& beta) {
  int64_t a = 0;
  const size_t L = ng.stages;
  for (int64_t i = 0; i < ng.windows; ++i) {
    const float* c = ng.confidences.data() + size_t(i) * L;
    size_t l = 0;
    while (l < L && c[l] >= beta[l]) ++l;
    a += l == L;
  }
  return a;
}

}  // namespace

cascade::WeightedCascade CalibrateWeightedCascade(const cascade::ClassicalCascade& c,
                                                  const float* pos, int count, double target,
                                                  BetaCalibration* report) {
  const PositiveConfidences p = Measure(c, pos, count);
  BetaCalibration r;
  r.target_hit_rate = target > 0 ? std::min(target, 1.0) : p.classical_hit_rate;
  cascade::WeightedCascade w = Finish(c, pos, p, BackwardBetas(p, KeepFor(r.target_hit_rate, p.n)), &r);
  if (report) *report = r;
  return w;
}

NegativeConfidences MeasureNegativeConfidences(const cascade::ClassicalCascade& c,
                                               const std::vector<cv::Mat>& images, double step) {
  if (c.num_stages() == 0) throw std::invalid_argument("MeasureNegativeConfidences: no stage");
  if (!(step > 1.0)) throw std::invalid_argument("MeasureNegativeConfidences: scale_step must be > 1");
  const size_t L = c.num_stages();
  const cascade::WeightedCascade probe(c, std::vector<float>(L, 0.f));
  const hog::HogExtractor extractor(c.hog());
  std::vector<std::vector<float>> per(images.size());
  std::vector<int64_t> accepted(images.size(), 0);
  // The pyramid of MeasureRejection (train::ReportPyramid), so that a target FPPW
  // means the same share of windows as convert's rejection report.
  tbb::parallel_for(size_t(0), images.size(), [&](size_t i) {
    std::vector<float> d(c.hog().DescriptorSize()), conf;
    hog::ForEachPyramidLevel(images[i], extractor, ReportPyramid(step), [&](double, const hog::HogGrid& g) {
      for (int cy = 0; cy < g.windows_y(); ++cy)
        for (int cx = 0; cx < g.windows_x(); ++cx) {
          g.WindowDescriptor(cx, cy, d.data());
          probe.Confidences(d.data(), &conf);
          per[i].insert(per[i].end(), conf.begin(), conf.end());
          accepted[i] += c.Accepts(d.data());
        }
    });
  });
  NegativeConfidences r;
  r.stages = L;
  for (size_t i = 0; i < images.size(); ++i) {
    r.confidences.insert(r.confidences.end(), per[i].begin(), per[i].end());
    r.classical_accepted += accepted[i];
  }
  r.windows = static_cast<int64_t>(r.confidences.size() / L);
  return r;
}

cascade::WeightedCascade CalibrateWeightedCascadeToFppw(const cascade::ClassicalCascade& c,
                                                        const float* pos, int count,
                                                        const NegativeConfidences& ng,
                                                        double target_fppw,
                                                        BetaCalibration* report) {
  if (ng.stages != c.num_stages())
    throw std::invalid_argument("CalibrateWeightedCascadeToFppw: negatives measured with " +
                                std::to_string(ng.stages) + " stages, the cascade has " +
                                std::to_string(c.num_stages()));
  if (ng.windows <= 0) throw std::invalid_argument("CalibrateWeightedCascadeToFppw: no negative window");
  if (target_fppw >= 1) throw std::invalid_argument("CalibrateWeightedCascadeToFppw: target FPPW must be < 1");
  const PositiveConfidences p = Measure(c, pos, count);
  BetaCalibration r;
  r.negative_windows = ng.windows;
  r.classical_negatives_accepted = ng.classical_accepted;
  r.target_fppw = target_fppw > 0 ? target_fppw : double(ng.classical_accepted) / double(ng.windows);
  const auto allowed = static_cast<int64_t>(std::floor(r.target_fppw * double(ng.windows) + 1e-9));
  // Every beta grows as fewer positives are kept, so the accepted negatives fall
  // monotonically with `keep`: bisect for the largest keep within the allowance.
  size_t lo = 1, hi = p.n;  // answer in [lo, hi]; keep = 1 is the fallback
  while (lo < hi) {
    const size_t mid = lo + (hi - lo + 1) / 2;
    if (Accepted(ng, BackwardBetas(p, mid)) <= allowed) lo = mid;
    else hi = mid - 1;
  }
  r.target_hit_rate = double(lo) / double(p.n);
  std::vector<float> beta = BackwardBetas(p, lo);
  r.weighted_negatives_accepted = Accepted(ng, beta);
  cascade::WeightedCascade w = Finish(c, pos, p, std::move(beta), &r);
  if (report) *report = r;
  return w;
}

}  // namespace lookout::train
