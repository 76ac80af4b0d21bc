#include "train/stump_learner.h"

#include <gtest/gtest.h>

#include <random>

namespace lookout::train {
namespace {

// The plain search: every feature, every threshold between sorted distinct values, the
// weighted squared error computed from its definition.
double Error(const std::vector<std::vector<float>>& x, const std::vector<double>& w,
             const std::vector<int8_t>& y, const cascade::Stump& s) {
  double e = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = y[i] - s.Eval(x[i][s.feature]);
    e += w[i] * d * d;
  }
  return e;
}

TEST(StumpLearnerTest, FindsTheLeastSquaresStumpOfTheBruteForceSearch) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  const int n = 60, dims = 7;
  std::vector<std::vector<float>> x(n, std::vector<float>(dims));
  std::vector<double> w(n);
  std::vector<int8_t> y(n);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    for (float& v : x[i]) v = std::round(u(rng) * 20) / 20;  // ties on purpose
    y[i] = (x[i][3] + 0.3f * u(rng) > 0.6f) ? 1 : -1;
    w[i] = 0.5 + u(rng);
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  std::vector<const float*> rows;
  for (auto& r : x) rows.push_back(r.data());
  const StumpLearner learner(rows, dims);
  const cascade::Stump s = learner.FindBest(w, y);
  double best = 1e9;
  for (int f = 0; f < dims; ++f)
    for (int i = 0; i < n; ++i) {
      double wl = 0, sl = 0, wr = 0, sr = 0;
      for (int j = 0; j < n; ++j) (x[j][f] <= x[i][f] ? wl : wr) += w[j], (x[j][f] <= x[i][f] ? sl : sr) += w[j] * y[j];
      if (wl == 0 || wr == 0) continue;
      const cascade::Stump t{f, x[i][f], float(sl / wl), float(sr / wr)};
      best = std::min(best, Error(x, w, y, t));
    }
  EXPECT_NEAR(Error(x, w, y, s), best, 1e-6);
  EXPECT_EQ(s.feature, 3);
  std::vector<float> h;
  learner.Eval(s, &h);
  for (int i = 0; i < n; ++i) EXPECT_EQ(h[i], s.Eval(x[i][s.feature]));
}

TEST(StumpLearnerTest, SeparableFeatureGivesPureOutputs) {
  std::vector<std::vector<float>> x = {{0.1f, 5}, {0.2f, 5}, {0.3f, 5}, {0.7f, 5}, {0.8f, 5}};
  const std::vector<int8_t> y = {-1, -1, -1, 1, 1};
  const std::vector<double> w(5, 0.2);
  std::vector<const float*> rows;
  for (auto& r : x) rows.push_back(r.data());
  const cascade::Stump s = StumpLearner(rows, 2).FindBest(w, y);
  EXPECT_EQ(s.feature, 0);
  EXPECT_GT(s.threshold, 0.3f);
  EXPECT_LT(s.threshold, 0.7f);
  EXPECT_DOUBLE_EQ(s.v1, -1.0);
  EXPECT_DOUBLE_EQ(s.v2, 1.0);
}

}  // namespace
}  // namespace lookout::train
