#include "datasets/image_evaluator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lookout::datasets {
namespace {

// Three images, three people, worked by hand (see the comments for each detection).
struct Case {
  std::vector<AnnotatedImage> truth;
  std::vector<std::vector<Detection>> dets;
};

Case HandCase() {
  Case c;
  AnnotatedImage a;
  a.boxes = {{0, 0, 41, 100}, {200, 0, 41, 100}};
  a.ignore = {{400, 0, 100, 100}};
  c.truth.push_back(a);
  c.truth.push_back({});                              // B: no people
  c.truth.push_back({{}, {{0, 0, 41, 100}}, {}, ""});  // C: one person, never found
  c.dets = {
      {{{0, 0, 41, 100}, 0.9f},      // TP: first person, IoU 1
       {{2, 0, 41, 100}, 0.8f},      // FP: first person already taken
       {{410, 10, 41, 80}, 0.7f},    // ignored: inside the ignore region
       {{170.5, 0, 100, 100}, 0.82f}},  // TP only after standardisation to (200,0,41,100)
      {{{0, 0, 41, 100}, 0.85f}, {{50, 50, 41, 100}, 0.5f}},  // B: two FP
      {}};
  return c;
}

TEST(ImageEvaluatorTest, MatchesGreedilyWithIgnoreRegionsAndStandardisedAspect) {
  const Case c = HandCase();
  EXPECT_EQ(MatchDetections(c.truth[0], c.dets[0], {}), (std::vector<int>{1, 0, -1, 1}));
  ImageEvalOptions raw;
  raw.aspect = 0;  // without standardisation the wide box has IoU 0.41 with the person
  EXPECT_EQ(MatchDetections(c.truth[0], c.dets[0], raw), (std::vector<int>{1, 0, -1, 0}));
}

TEST(ImageEvaluatorTest, ReproducesHandComputedCurveAndLogAverageMissRate) {
  const Case c = HandCase();
  const ImageEvalResult r = EvaluateDetections(c.truth, c.dets, {});
  EXPECT_EQ(r.images, 3);
  EXPECT_EQ(r.ground_truth, 3);
  EXPECT_EQ(r.detections, 6);
  EXPECT_EQ(r.true_positives, 2);
  EXPECT_EQ(r.false_positives, 3);
  EXPECT_EQ(r.ignored_detections, 1);
  // By falling score: .9 TP, .85 FP, .82 TP, .8 FP, .5 FP over 3 images and 3 people.
  const std::vector<std::pair<double, double>> expected = {
      {0, 2.0 / 3}, {1.0 / 3, 2.0 / 3}, {1.0 / 3, 1.0 / 3}, {2.0 / 3, 1.0 / 3}, {1, 1.0 / 3}};
  ASSERT_EQ(r.curve.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(r.curve[i].false_positives, expected[i].first, 1e-12) << i;
    EXPECT_NEAR(r.curve[i].miss_rate, expected[i].second, 1e-12) << i;
  }
  // References 10^-2 .. 10^-0.5 (< 1/3 FPPI) see miss 2/3; 10^-0.25 and 10^0 see 1/3.
  ASSERT_EQ(r.reference.size(), 9u);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(r.reference[k].miss_rate, 2.0 / 3, 1e-12) << k;
  EXPECT_NEAR(r.reference[7].miss_rate, 1.0 / 3, 1e-12);
  EXPECT_NEAR(r.reference[8].miss_rate, 1.0 / 3, 1e-12);
  EXPECT_NEAR(r.log_average_miss_rate, std::pow(2.0 / 3, 7.0 / 9) * std::pow(1.0 / 3, 2.0 / 9),
              1e-12);
}

TEST(ImageEvaluatorTest, IgnoreRegionAbsorbsManyDetectionsButPeopleComeFirst) {
  AnnotatedImage t;
  t.boxes = {{0, 0, 41, 100}};
  t.ignore = {{0, 0, 300, 300}};
  const std::vector<Detection> d = {{{0, 0, 41, 100}, 3}, {{100, 100, 41, 100}, 2},
                                    {{150, 150, 41, 100}, 1}, {{1000, 0, 41, 100}, 0}};
  EXPECT_EQ(MatchDetections(t, d, {}), (std::vector<int>{1, -1, -1, 0}));
}

// min_height (Caltech's reasonable subset): a person shorter than it is neither found nor
// missed: it leaves the count, and detections on it are ignored (as an ignore region's,
// any number of them, measured on the detection's area) unless a counted person takes
// them first; without min_height it is a person like the others.
TEST(ImageEvaluatorTest, PeopleUnderTheMinimumHeightAreIgnoredNotCounted) {
  AnnotatedImage t;
  t.boxes = {{0, 0, 41, 100}, {300, 0, 16, 40}};  // a person, and one 40 px tall
  const std::vector<Detection> d = {{{300, 0, 16, 40}, 3},   // on the small one
                                    {{302, 2, 16, 36}, 2},   // again
                                    {{0, 0, 41, 100}, 1},    // on the person
                                    {{600, 0, 41, 100}, 0}}; // background
  ImageEvalOptions reasonable;
  reasonable.min_height = 50;
  EXPECT_EQ(MatchDetections(t, d, reasonable), (std::vector<int>{-1, -1, 1, 0}));
  EXPECT_EQ(MatchDetections(t, d, {}), (std::vector<int>{1, 0, 1, 0}));
  const auto r = EvaluateDetections({t}, {d}, reasonable);
  EXPECT_EQ(r.ground_truth, 1);
  EXPECT_EQ(r.true_positives, 1);
  EXPECT_EQ(r.ignored_detections, 2);
  EXPECT_EQ(EvaluateDetections({t}, {d}, {}).ground_truth, 2);
  reasonable.min_height = -1;
  EXPECT_THROW(reasonable.Validate(), std::invalid_argument);
}

TEST(ImageEvaluatorTest, NoDetectionsMeansMissRateOne) {
  const std::vector<AnnotatedImage> truth = {{{}, {{0, 0, 41, 100}}, {}, ""}};
  const auto r = EvaluateDetections(truth, {{}}, {});
  EXPECT_DOUBLE_EQ(r.log_average_miss_rate, 1.0);
  EXPECT_THROW(EvaluateDetections(truth, {}, {}), std::invalid_argument);
}

TEST(ImageEvaluatorTest, StandardiseAspectKeepsCentreAndHeight) {
  const cv::Rect2d b = StandardiseAspect({10, 20, 100, 200}, 0.41);
  EXPECT_DOUBLE_EQ(b.height, 200);
  EXPECT_DOUBLE_EQ(b.width, 82);
  EXPECT_DOUBLE_EQ(b.x + b.width / 2, 60);
  EXPECT_DOUBLE_EQ(b.y, 20);
}

}  // namespace
}  // namespace lookout::datasets
