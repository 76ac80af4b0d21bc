#include "train/linear_svm.h"

#include <opencv2/core.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "hogcore/image_pyramid.h"

namespace lookout::train {

void LinearSvmOptions::Validate() const {
  auto bad = [](const std::string& f, double v, const char* why) {
    throw std::invalid_argument("SVM option " + f + " = " + std::to_string(v) + ": " + why);
  };
  if (!(c > 0)) bad("c", c, "must be > 0");
  if (!(positive_weight > 0)) bad("positive_weight", positive_weight, "must be > 0");
  if (!(bias_feature >= 0)) bad("bias_feature", bias_feature, "must be >= 0");
  if (!(tolerance > 0)) bad("tolerance", tolerance, "must be > 0");
  if (max_epochs < 1) bad("max_epochs", max_epochs, "must be at least 1");
}

void DalalTriggsOptions::Validate() const {
  hog.Validate();
  crops.Validate();
  negatives.Validate();
  svm.Validate();
  if (hard_per_image < 0)
    throw std::invalid_argument("option hard_per_image = " + std::to_string(hard_per_image) +
                                ": must be >= 0");
  if (max_hard < 0)
    throw std::invalid_argument("option max_hard = " + std::to_string(max_hard) + ": must be >= 0");
}

LinearSvmModel TrainLinearSvm(const std::vector<const float*>& x, const std::vector<int>& y,
                              int dims, const LinearSvmOptions& o) {
  o.Validate();
  if (x.empty() || x.size() != y.size())
    throw std::invalid_argument("TrainLinearSvm: need as many labels as samples, and some samples");
  if (std::none_of(y.begin(), y.end(), [](int v) { return v > 0; }) ||
      std::none_of(y.begin(), y.end(), [](int v) { return v < 0; }))
    throw std::invalid_argument("TrainLinearSvm: both classes (+1 and -1) are needed");
  const size_t n = x.size();
  const double B = o.bias_feature;
  std::vector<double> w(size_t(dims), 0.0), qii(n), alpha(n, 0.0);
  double wb = 0.0;
  for (size_t i = 0; i < n; ++i) {
    double s = B * B;
    for (int k = 0; k < dims; ++k) s += double(x[i][k]) * x[i][k];
    qii[i] = s;
  }
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(o.seed);
  LinearSvmModel m;
  for (int epoch = 0; epoch < o.max_epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    double pg_max = -1e300, pg_min = 1e300;
    for (const size_t i : order) {
      const double yi = y[i] > 0 ? 1.0 : -1.0;
      const double U = o.c * (y[i] > 0 ? o.positive_weight : 1.0);
      const float* xi = x[i];
      double dot = wb * B;
      for (int k = 0; k < dims; ++k) dot += w[size_t(k)] * xi[k];
      const double G = yi * dot - 1.0;
      double pg = G;
      if (alpha[i] <= 0) pg = std::min(G, 0.0);
      else if (alpha[i] >= U) pg = std::max(G, 0.0);
      pg_max = std::max(pg_max, pg);
      pg_min = std::min(pg_min, pg);
      if (std::abs(pg) < 1e-12 || qii[i] <= 0) continue;
      const double a = std::clamp(alpha[i] - G / qii[i], 0.0, U);
      const double d = (a - alpha[i]) * yi;
      alpha[i] = a;
      if (d == 0) continue;
      for (int k = 0; k < dims; ++k) w[size_t(k)] += d * xi[k];
      wb += d * B;
    }
    m.epochs = epoch + 1;
    if (pg_max - pg_min < o.tolerance) {
      m.converged = true;
      break;
    }
  }
  m.weights.assign(w.begin(), w.end());
  m.bias = float(wb * B);
  return m;
}

DalalTriggsResult TrainDalalTriggs(const std::vector<datasets::ListEntry>& positives,
                                   const std::vector<datasets::ListEntry>& negatives,
                                   const DalalTriggsOptions& o, const ProgressCallback& progress) {
  o.Validate();
  const auto start = std::chrono::steady_clock::now();
  const hog::HogExtractor extractor(o.hog);
  const int dims = o.hog.DescriptorSize();

  const auto pos = datasets::SamplePositiveWindows(positives, extractor, o.crops, progress);
  const auto neg = datasets::SampleNegativeWindows(negatives, extractor, o.negatives, progress);
  std::vector<std::string> skipped = pos.skipped;
  skipped.insert(skipped.end(), neg.skipped.begin(), neg.skipped.end());
  if (pos.rows() == 0 || neg.rows() == 0)
    throw std::runtime_error("Dalal-Triggs training: no positive or no negative windows could be read");

  std::vector<const float*> x;
  std::vector<int> y;
  for (int64_t i = 0; i < pos.rows(); ++i) x.push_back(pos.row(i)), y.push_back(1);
  for (int64_t i = 0; i < neg.rows(); ++i) x.push_back(neg.row(i)), y.push_back(-1);
  if (progress) progress({"training the SVM (1 of 2)", 0, 0});
  LinearSvmModel first = TrainLinearSvm(x, y, dims, o.svm);
  const scoring::LinearWindowScorer initial(o.name, first.weights, first.bias, o.hog);

  // One round of hard negatives (Dalal-Triggs section 4): search every window of every
  // level of every negative image; keep each image's highest-scoring windows above the
  // threshold, then the highest overall. Per-image results keep the order fixed.
  struct Hard {
    float score;
    std::vector<float> d;
  };
  std::vector<std::vector<Hard>> per_image(negatives.size());
  std::vector<int64_t> scanned(negatives.size(), 0), above(negatives.size(), 0);
  const size_t chunk = 16;
  for (size_t b = 0; b < negatives.size(); b += chunk) {
    const size_t e = std::min(negatives.size(), b + chunk);
    tbb::parallel_for(b, e, [&](size_t i) {
      cv::Mat img = datasets::ReadImageForHog(negatives[i].path);
      if (img.empty()) return;  // already listed by the sampler
      std::vector<float> scores;
      auto& hard = per_image[i];
      for (int m = 0; m < (o.negatives.mirror ? 2 : 1); ++m) {
        if (m == 1) cv::flip(img, img, 1);
        hog::ForEachPyramidLevel(img, extractor, o.negatives.pyramid,
                                      [&](double, const hog::HogGrid& g) {
          initial.ScoreWindows(g, &scores);
          scanned[i] += int64_t(scores.size());
          for (size_t k = 0; k < scores.size(); ++k) {
            if (!(scores[k] > o.hard_threshold)) continue;
            ++above[i];
            if (int(hard.size()) >= o.hard_per_image) {
              auto lowest = std::min_element(hard.begin(), hard.end(),
                  [](const Hard& a, const Hard& c) { return a.score < c.score; });
              if (o.hard_per_image == 0 || lowest->score >= scores[k]) continue;
              hard.erase(lowest);
            }
            hard.push_back({scores[k], g.WindowDescriptor(int(k % g.windows_x()),
                                                          int(k / g.windows_x()))});
          }
        });
      }
    });
    if (progress) progress({"searching hard negatives", int64_t(e), int64_t(negatives.size())});
  }
  std::vector<const Hard*> all;
  DalalTriggsResult r{initial, 0, 0, 0, 0, 0, {}, {}, {}, 0.0};
  for (size_t i = 0; i < negatives.size(); ++i) {
    r.negative_windows_scanned += scanned[i];
    r.hard_candidates += above[i];
    for (const auto& h : per_image[i]) all.push_back(&h);
  }
  std::stable_sort(all.begin(), all.end(), [](const Hard* a, const Hard* b) { return a->score > b->score; });
  if (int64_t(all.size()) > o.max_hard) all.resize(size_t(o.max_hard));
  for (const Hard* h : all) x.push_back(h->d.data()), y.push_back(-1);

  if (progress) progress({"training the SVM (2 of 2)", 0, 0});
  LinearSvmModel second = TrainLinearSvm(x, y, dims, o.svm);
  r.scorer = scoring::LinearWindowScorer(o.name, second.weights, second.bias, o.hog);
  r.positives = pos.rows();
  r.random_negatives = neg.rows();
  r.hard_negatives = int64_t(all.size());
  r.first = std::move(first);
  r.second = std::move(second);
  r.skipped = std::move(skipped);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace lookout::train
