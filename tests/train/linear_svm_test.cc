#include "train/linear_svm.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>
#include <random>

#include "tests/test_support.h"

namespace lookout::train {
namespace {

struct Data {
  std::vector<std::vector<float>> rows;
  std::vector<int> y;
  std::vector<const float*> x() const {
    std::vector<const float*> p;
    for (const auto& r : rows) p.push_back(r.data());
    return p;
  }
};

// Two Gaussian blobs in `dims` dimensions, centres +-1.5 on the first axis.
Data Blobs(int n, int dims, uint32_t seed, double sep = 1.5) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0, 0.5f);
  Data d;
  for (int i = 0; i < n; ++i) {
    const int label = i % 2 ? 1 : -1;
    std::vector<float> r(static_cast<size_t>(dims), 0.f);
    for (auto& v : r) v = g(rng);
    r[0] += float(label * sep);
    d.rows.push_back(r);
    d.y.push_back(label);
  }
  return d;
}

double Objective(const Data& d, const std::vector<float>& w, double b, double c) {
  double obj = b * b;
  for (float v : w) obj += double(v) * v;
  obj *= 0.5;
  for (size_t i = 0; i < d.rows.size(); ++i) {
    double s = b;
    for (size_t k = 0; k < w.size(); ++k) s += double(w[k]) * d.rows[i][k];
    obj += c * std::max(0.0, 1.0 - d.y[i] * s);
  }
  return obj;
}

TEST(LinearSvmTest, SeparatesSeparableDataAndIsDeterministic) {
  const Data d = Blobs(200, 10, 1);
  LinearSvmOptions o;
  o.c = 1.0;
  const auto m = TrainLinearSvm(d.x(), d.y, 10, o);
  EXPECT_TRUE(m.converged);
  int correct = 0;
  for (size_t i = 0; i < d.rows.size(); ++i) {
    double s = m.bias;
    for (int k = 0; k < 10; ++k) s += m.weights[size_t(k)] * d.rows[i][size_t(k)];
    correct += (s > 0) == (d.y[i] > 0);
  }
  EXPECT_EQ(correct, 200);
  EXPECT_GT(m.weights[0], 0.f);
  const auto again = TrainLinearSvm(d.x(), d.y, 10, o);
  EXPECT_EQ(again.weights, m.weights);
  EXPECT_EQ(again.bias, m.bias);
}

TEST(LinearSvmTest, SolutionMinimisesThePrimalObjective) {
  const Data d = Blobs(300, 8, 2, 0.6);  // overlapping: some hinge losses are active
  LinearSvmOptions o;
  o.c = 0.1;
  o.tolerance = 1e-5;
  const auto m = TrainLinearSvm(d.x(), d.y, 8, o);
  const double best = Objective(d, m.weights, m.bias, o.c);
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0, 0.02f);
  for (int t = 0; t < 50; ++t) {
    auto w = m.weights;
    for (auto& v : w) v += g(rng);
    EXPECT_GE(Objective(d, w, m.bias + g(rng), o.c), best - 1e-4) << t;
  }
}

TEST(LinearSvmTest, RejectsBadInput) {
  const Data d = Blobs(10, 3, 4);
  std::vector<int> one_class(10, 1);
  EXPECT_THROW(TrainLinearSvm(d.x(), one_class, 3, {}), std::invalid_argument);
  EXPECT_THROW(TrainLinearSvm(d.x(), {1, -1}, 3, {}), std::invalid_argument);
  LinearSvmOptions o;
  o.c = 0;
  EXPECT_THROW(TrainLinearSvm(d.x(), d.y, 3, o), std::invalid_argument);
}

// Synthetic people: a bright upright bar on noise; negatives: noise and horizontal bars.
TEST(LinearSvmTest, DalalTriggsRecipeLearnsSyntheticPeopleDeterministically) {
  const auto dir = testing::ScratchDir("dt");
  std::ofstream pos(dir / "pos.lst"), neg(dir / "neg.lst");
  cv::RNG rng(9);
  for (int i = 0; i < 24; ++i) {
    cv::Mat m(160, 96, CV_8UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 80);
    cv::ellipse(m, {48 + rng.uniform(-3, 4), 80}, {14, 46}, 0, 0, 360, cv::Scalar(220), cv::FILLED);
    cv::imwrite((dir / ("p" + std::to_string(i) + ".png")).string(), m);
    pos << "p" << i << ".png\n";
  }
  for (int i = 0; i < 8; ++i) {
    cv::Mat m(150, 120, CV_8UC1);
    rng.fill(m, cv::RNG::UNIFORM, 0, 80);
    cv::ellipse(m, {60, 75}, {46, 14}, 0, 0, 360, cv::Scalar(220), cv::FILLED);
    cv::imwrite((dir / ("n" + std::to_string(i) + ".png")).string(), m);
    neg << "n" << i << ".png\n";
  }
  pos.close();
  neg.close();
  const auto p = datasets::ReadListFile(dir / "pos.lst", dir);
  const auto n = datasets::ReadListFile(dir / "neg.lst", dir);
  DalalTriggsOptions o;
  o.negatives.windows_per_image = 5;
  o.negatives.pyramid.first_scale = 1.0;
  o.hard_per_image = 5;
  const auto a = TrainDalalTriggs(p, n, o);
  const auto b = TrainDalalTriggs(p, n, o);
  EXPECT_EQ(a.scorer.weights(), b.scorer.weights());
  EXPECT_EQ(a.positives, 24);
  EXPECT_EQ(a.random_negatives, 40);
  EXPECT_GT(a.negative_windows_scanned, 0);
  EXPECT_LE(a.hard_negatives, 40);
  // Every training crop scores above every window of every negative image.
  const hog::HogExtractor ex(o.hog);
  const auto ps = datasets::SamplePositiveWindows(p, ex, {});
  float min_pos = 1e9f;
  for (int64_t i = 0; i < ps.rows(); ++i) min_pos = std::min(min_pos, a.scorer.ScoreDescriptor(ps.row(i)));
  float max_neg = -1e9f;
  for (const auto& e : n) {
    hog::ForEachPyramidLevel(cv::imread(e.path.string(), cv::IMREAD_UNCHANGED), ex,
                                  o.negatives.pyramid, [&](double, const hog::HogGrid& g) {
      std::vector<float> s;
      a.scorer.ScoreWindows(g, &s);
      for (float v : s) max_neg = std::max(max_neg, v);
    });
  }
  EXPECT_GT(min_pos, max_neg);
}

}  // namespace
}  // namespace lookout::train
