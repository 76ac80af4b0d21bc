#include "detect/vision/non_max_suppression.h"

#include <gtest/gtest.h>

namespace lookout::vision {
namespace {

Detection D(double x, double y, double w, double h, float score) {
  Detection d;
  d.box = {x, y, w, h};
  d.score = score;
  return d;
}

TEST(NonMaxSuppressionTest, GreedyKeepsTheBestOfEachOverlappingSet) {
  NmsOptions o;
  o.iou_threshold = 0.5;
  const auto kept = SuppressNonMaxima(
      {D(0, 0, 64, 128, 0.7f), D(4, 4, 64, 128, 0.9f), D(200, 0, 64, 128, 0.5f),
       D(40, 0, 64, 128, 0.8f)},  // IoU with the 0.9 box = 0.39: kept
      o);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.8f);
  EXPECT_FLOAT_EQ(kept[2].score, 0.5f);
}

// min_overlap_threshold: a box on part of a better one (its upper body at a smaller
// scale: IoU 0.25, but wholly inside) is suppressed by the intersection over the smaller
// box; a neighbour that merely touches is not; off (0) it is the IoU rule alone.
TEST(NonMaxSuppressionTest, MinOverlapSuppressesABoxInsideABetterOne) {
  const std::vector<Detection> in = {D(100, 100, 80, 160, 0.9f), D(110, 110, 40, 80, 0.8f),
                                     D(170, 100, 80, 160, 0.7f)};  // IoU 1/15, inside 1/8
  NmsOptions o;
  ASSERT_EQ(SuppressNonMaxima(in, o).size(), 3u);
  o.min_overlap_threshold = 0.65;
  const auto kept = SuppressNonMaxima(in, o);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.7f);
  o.min_overlap_threshold = 1.5;
  EXPECT_THROW(SuppressNonMaxima({}, o), std::invalid_argument);
}

TEST(NonMaxSuppressionTest, GroupingDropsLoneBoxesAndAveragesClusters) {
  NmsOptions o;
  o.method = NmsMethod::kOpenCvGrouping;
  o.group_threshold = 1;
  const auto kept = SuppressNonMaxima(
      {D(100, 100, 64, 128, 0.6f), D(102, 98, 64, 128, 0.9f), D(400, 10, 64, 128, 0.99f)}, o);
  ASSERT_EQ(kept.size(), 1u);  // the lone box has no neighbour
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_DOUBLE_EQ(kept[0].box.x, 101.0);
  EXPECT_DOUBLE_EQ(kept[0].box.y, 99.0);
}

TEST(NonMaxSuppressionTest, EqualScoresAreOrderedByPosition) {
  NmsOptions o;
  o.method = NmsMethod::kNone;
  const auto a = SuppressNonMaxima({D(50, 0, 10, 10, 1.f), D(10, 0, 10, 10, 1.f)}, o);
  const auto b = SuppressNonMaxima({D(10, 0, 10, 10, 1.f), D(50, 0, 10, 10, 1.f)}, o);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].box, b[0].box);
  EXPECT_DOUBLE_EQ(a[0].box.x, 10.0);
}

TEST(NonMaxSuppressionTest, RejectsBadOptions) {
  NmsOptions o;
  o.iou_threshold = 0;
  EXPECT_THROW(SuppressNonMaxima({}, o), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::vision
