#include "train/beta_calibration.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lookout::train {

std::string BetaCalibration::Summary() const {
  std::ostringstream o;
  o.precision(6);
  o << "beta calibrated on " << positives << " positives: target hit rate " << target_hit_rate
    << ", achieved " << achieved_hit_rate << " (classical " << classical_hit_rate
    << "), direct backward pruning";
  return o.str();
}

cascade::WeightedCascade CalibrateWeightedCascade(const cascade::ClassicalCascade& c,
                                                  const float* pos, int count, double target,
                                                  BetaCalibration* report) {
  if (c.num_stages() == 0) throw std::invalid_argument("CalibrateWeightedCascade: no stage");
  if (count <= 0) throw std::invalid_argument("CalibrateWeightedCascade: no positive");
  const size_t L = c.num_stages(), n = count, D = c.hog().DescriptorSize();
  // Confidences C_l of every positive, computed exactly as the weighted rule does (through
  // a provisional WeightedCascade whose betas are not used here).
  const cascade::WeightedCascade probe(c, std::vector<float>(L, 0.f));
  std::vector<std::vector<float>> conf(n);
  std::vector<char> classical_ok(n);
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    probe.Confidences(pos + i * D, &conf[i]);
    classical_ok[i] = c.Accepts(pos + i * D);
  });
  BetaCalibration r;
  r.positives = count;
  r.classical_hit_rate = double(std::count(classical_ok.begin(), classical_ok.end(), 1)) / n;
  r.target_hit_rate = target > 0 ? std::min(target, 1.0) : r.classical_hit_rate;
  // Direct backward pruning: the last threshold keeps the target share of C_L; every earlier
  // threshold is the lowest C_l among the positives that the last one keeps, so no kept
  // positive is lost early and each early stage rejects as many windows as it can.
  std::vector<float> last(n);
  for (size_t i = 0; i < n; ++i) last[i] = conf[i][L - 1];
  std::sort(last.begin(), last.end());
  size_t keep = static_cast<size_t>(std::ceil(r.target_hit_rate * double(n) - 1e-9));
  keep = std::clamp<size_t>(keep, 1, n);
  const float beta_last = last[n - keep];
  r.beta.assign(L, beta_last);
  for (size_t i = 0; i < n; ++i)
    if (conf[i][L - 1] >= beta_last)
      for (size_t l = 0; l + 1 < L; ++l) r.beta[l] = std::min(r.beta[l], conf[i][l]);
  r.rejected.assign(L, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t l = 0; l < L; ++l)
      if (conf[i][l] < r.beta[l]) {
        ++r.rejected[l];
        break;
      }
  cascade::WeightedCascade w(c, r.beta);
  size_t accepted = 0;
  for (size_t i = 0; i < n; ++i) accepted += w.StagesPassed(pos + i * D) == L;
  r.achieved_hit_rate = double(accepted) / n;
  if (report) *report = r;
  return w;
}

}  // namespace lookout::train
