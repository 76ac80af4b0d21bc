#include "cascade/weighted_cascade.h"

#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "cascade/cascade_evaluator.h"

#include "tests/cascade/cascade_test_util.h"

namespace lookout::cascade {
namespace {

TEST(WeightedCascadeTest, OmegaMaxIsTheSumOfPositiveValues) {
  const ClassicalCascade c = testing::RandomCascade(3, 5, 21);
  float sum = 0.f;
  for (const Stage& s : c.stages())
    for (const Stump& t : s.stumps()) sum += std::max(0.f, std::max(t.v1, t.v2));
  const WeightedCascade w(c, {0.f, 0.f, 0.f});
  EXPECT_FLOAT_EQ(w.omega_max(), sum);
}

TEST(WeightedCascadeTest, ConfidenceGrowsStageByStageWithinZeroAndOne) {
  const ClassicalCascade c = testing::RandomCascade(6, 7, 22);
  const WeightedCascade w(c, std::vector<float>(6, 0.f));
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(testing::RandomImage(96, 160, 9));
  std::vector<float> conf;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      w.Confidences(d.data(), &conf);
      float sum = 0.f;
      for (size_t l = 0; l < conf.size(); ++l) {
        sum += c.stages()[l].Omega(d.data());
        EXPECT_FLOAT_EQ(conf[l], sum / w.omega_max());  // Eq. 6
        EXPECT_GE(conf[l], 0.f);
        EXPECT_LE(conf[l], 1.f + 1e-6f);
        if (l > 0) {
          EXPECT_GE(conf[l], conf[l - 1]);
        }
      }
    }
}

TEST(WeightedCascadeTest, RefusesBetasThatDoNotMatchTheStages) {
  const ClassicalCascade c = testing::RandomCascade(3, 2, 23);
  EXPECT_THROW(WeightedCascade(c, {0.1f}), std::invalid_argument);
  EXPECT_THROW(WeightedCascade(ClassicalCascade(c.hog(), {}), {}), std::invalid_argument);
}

// One evaluated window with what the rule computes for it.
struct Scored {
  WindowResult r;
  std::vector<float> conf;  // C_1..C_L
  float signed_conf = 0.f;  // S
};

std::vector<Scored> ScoreAll(const WeightedCascade& w, WeightedScore kind, const hog::HogGrid& grid) {
  const CascadeEvaluator ev(w, kind);
  EXPECT_EQ(ev.weighted_score(), kind);
  std::vector<Scored> out;
  for (int cy = 0; cy < grid.windows_y(); ++cy)
    for (int cx = 0; cx < grid.windows_x(); ++cx) {
      const auto d = grid.WindowDescriptor(cx, cy);
      Scored s;
      s.r = ev.Evaluate(grid, cx, cy);
      w.Confidences(d.data(), &s.conf);
      s.signed_conf = w.SignedConfidence(d.data());
      EXPECT_EQ(s.r.stages_passed, static_cast<int>(w.StagesPassed(d.data())));
      out.push_back(std::move(s));
    }
  return out;
}

// Scores are stage-ordered ([e, e + 0.5) rejected at e, [L - 0.5, L] accepted) and, within
// a stage, never out of order with the quantity the option ranks by.
void ExpectRankedBy(const std::vector<Scored>& v, int L, const std::function<float(const Scored&)>& q) {
  for (const Scored& a : v) {
    if (a.r.accepted) {
      EXPECT_GE(a.r.score, L - 0.5f);
      EXPECT_LE(a.r.score, float(L));
    } else {
      EXPECT_GE(a.r.score, float(a.r.stages_passed));
      EXPECT_LT(a.r.score, a.r.stages_passed + 0.5f);
    }
    for (const Scored& b : v) {
      if (a.r.stages_passed < b.r.stages_passed) {
        EXPECT_LT(a.r.score, b.r.score);
      }
      if (a.r.stages_passed != b.r.stages_passed) continue;
      const int e = a.r.stages_passed;
      const float qa = a.r.accepted ? q(a) : a.conf[e], qb = b.r.accepted ? q(b) : b.conf[e];
      if (qa < qb) {
        EXPECT_LE(a.r.score, b.r.score);
      }
    }
  }
}

TEST(WeightedCascadeTest, ScoreOptionsKeepTheDecisionsAndRankAcceptedWindowsByTheirQuantity) {
  const ClassicalCascade c = testing::RandomCascade(5, 10, 31);
  const WeightedCascade w(c, {0.04f, 0.08f, 0.12f, 0.16f, 0.2f});
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(testing::RandomImage(160, 200, 4));
  const auto paper = ScoreAll(w, WeightedScore::kConfidence, grid);
  const auto sig = ScoreAll(w, WeightedScore::kSignedConfidence, grid);
  ASSERT_EQ(paper.size(), sig.size());
  int accepted = 0, order_differs = 0;
  for (size_t i = 0; i < paper.size(); ++i) {
    EXPECT_EQ(paper[i].r.stages_passed, sig[i].r.stages_passed);
    EXPECT_EQ(paper[i].r.margin, sig[i].r.margin);
    accepted += paper[i].r.accepted;
  }
  // Enough windows at both ends for the ranking checks to mean something.
  ASSERT_GE(accepted, 10);
  ASSERT_LE(accepted, static_cast<int>(paper.size()) - 10);
  ExpectRankedBy(paper, 5, [](const Scored& s) { return s.conf.back(); });  // final C (SPEC §4)
  ExpectRankedBy(sig, 5, [](const Scored& s) { return s.signed_conf; });
  // The two options do rank accepted windows differently (S counts the rejection outputs).
  for (size_t i = 0; i < paper.size(); ++i)
    for (size_t j = 0; j < paper.size(); ++j)
      if (paper[i].r.accepted && paper[j].r.accepted)
        order_differs += paper[i].r.score < paper[j].r.score && sig[i].r.score > sig[j].r.score;
  EXPECT_GT(order_differs, 0);
  // The default is the signed confidence.
  EXPECT_EQ(CascadeEvaluator(w).weighted_score(), WeightedScore::kSignedConfidence);
}

TEST(WeightedCascadeTest, SignedConfidenceSumsEveryStageScore) {
  const ClassicalCascade c = testing::RandomCascade(4, 6, 32);
  const WeightedCascade w(c, std::vector<float>(4, 0.f));
  const hog::HogGrid grid = hog::HogExtractor(c.hog()).Compute(testing::RandomImage(64, 128, 5));
  const auto d = grid.WindowDescriptor(0, 0);
  float sum = 0.f;
  for (const Stage& s : c.stages()) sum += s.Score(d.data());
  EXPECT_FLOAT_EQ(w.SignedConfidence(d.data()), sum / w.omega_max());
}

TEST(WeightedCascadeTest, StrongWindowsDoNotSaturateIntoTiedScores) {
  // Outputs scaled by 100: margins (C - beta) * omega_max reach hundreds, where a sigmoid in
  // float is exactly 1 and every strong window would score L.
  const ClassicalCascade base = testing::RandomCascade(3, 12, 33);
  std::vector<Stage> stages;
  for (const Stage& s : base.stages()) {
    std::vector<Stump> t = s.stumps();
    for (Stump& x : t) x.v1 *= 100.f, x.v2 *= 100.f;
    stages.emplace_back(t, s.alpha() * 100.f);
  }
  const WeightedCascade w(ClassicalCascade(base.hog(), stages), {0.f, 0.f, 0.05f});
  const hog::HogGrid grid = hog::HogExtractor(base.hog()).Compute(testing::RandomImage(160, 200, 6));
  for (const WeightedScore kind : {WeightedScore::kConfidence, WeightedScore::kSignedConfidence}) {
    std::set<float> quantities, scores;
    for (const Scored& s : ScoreAll(w, kind, grid))
      if (s.r.accepted) {
        quantities.insert(kind == WeightedScore::kConfidence ? s.conf.back() : s.signed_conf);
        scores.insert(s.r.score);
      }
    ASSERT_GE(quantities.size(), 20u);
    // Float quantisation of the affine map may merge a few neighbours, never most of them.
    EXPECT_GE(scores.size() * 10, quantities.size() * 9) << WeightedScoreName(kind);
  }
}

TEST(WeightedCascadeTest, ScoreNamesRoundTripAndABadNameIsRefused) {
  for (const WeightedScore s : {WeightedScore::kConfidence, WeightedScore::kSignedConfidence})
    EXPECT_EQ(ParseWeightedScore(WeightedScoreName(s)), s);
  EXPECT_THROW(ParseWeightedScore("sigmoid"), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::cascade
