#include "detect/pointing/pedestrian_fusion.h"

#include <gtest/gtest.h>

namespace lookout::pointing {
namespace {

TEST(PedestrianFusionTest, MatchesBoxWithinThreshold) {
  const std::vector<cv::Rect> boxes = {{100, 50, 40, 80}, {270, 60, 30, 90}};  // Pu 120, 285
  const FusionResult r = FuseTarget(290, boxes, 20);
  EXPECT_TRUE(r.is_pedestrian);
  EXPECT_EQ(r.box_index, 1);
  EXPECT_DOUBLE_EQ(r.column_error, 5);
}

TEST(PedestrianFusionTest, ThresholdIsStrict) {
  const std::vector<cv::Rect> boxes = {{100, 0, 40, 80}};  // Pu = 120
  EXPECT_FALSE(FuseTarget(140, boxes, 20).is_pedestrian);
  EXPECT_TRUE(FuseTarget(139.5, boxes, 20).is_pedestrian);
}

TEST(PedestrianFusionTest, PicksNearestOfSeveralAndNoneWhenEmpty) {
  const std::vector<cv::Rect> boxes = {{0, 0, 20, 40}, {20, 0, 20, 40}};  // Pu 10, 30
  EXPECT_EQ(FuseTarget(26, boxes, 50).box_index, 1);
  EXPECT_EQ(FuseTarget(14, boxes, 50).box_index, 0);
  EXPECT_FALSE(FuseTarget(14, {}, 50).is_pedestrian);
}

}  // namespace
}  // namespace lookout::pointing
