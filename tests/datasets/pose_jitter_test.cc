#include "datasets/pose_jitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookout::datasets {
namespace {

std::vector<LaserScan> Line(int n) {
  std::vector<LaserScan> scans(n);
  for (int i = 0; i < n; ++i) {
    scans[i].laser_pose = {0.1 * i + 0.2, 1.0, 0.5};
    scans[i].robot_pose = {0.1 * i, 1.0, 0.5};
    scans[i].ranges = {1.0f, 2.0f};
  }
  return scans;
}

}  // namespace

TEST(PoseJitterTest, OffsetsStayInTheirBoundsAndMoveBothPosesAlike) {
  const auto before = Line(2000);
  auto after = before;
  JitterPoses(&after, {.xy_m = 1e-4, .heading_rad = 1e-6, .seed = 3});
  double largest_xy = 0, largest_heading = 0, sum_dx = 0;
  int moved = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    const double dx = after[i].laser_pose.x - before[i].laser_pose.x;
    const double dy = after[i].laser_pose.y - before[i].laser_pose.y;
    const double dt = after[i].laser_pose.theta - before[i].laser_pose.theta;
    // The same offset on the robot pose: the mount between them is kept.
    EXPECT_NEAR(after[i].robot_pose.x - before[i].robot_pose.x, dx, 1e-12);
    EXPECT_NEAR(after[i].robot_pose.y - before[i].robot_pose.y, dy, 1e-12);
    EXPECT_NEAR(after[i].robot_pose.theta - before[i].robot_pose.theta, dt, 1e-12);
    EXPECT_EQ(after[i].ranges, before[i].ranges);
    largest_xy = std::max({largest_xy, std::abs(dx), std::abs(dy)});
    largest_heading = std::max(largest_heading, std::abs(dt));
    sum_dx += dx;
    moved += dx != 0;
  }
  EXPECT_LE(largest_xy, 1e-4 + 1e-12);
  EXPECT_LE(largest_heading, 1e-6 + 1e-12);
  // Uniform over the interval: it reaches near its ends, centred on zero, every scan its own.
  EXPECT_GT(largest_xy, 0.99e-4);
  EXPECT_GT(largest_heading, 0.99e-6);
  EXPECT_NEAR(sum_dx / before.size(), 0.0, 1e-5);
  EXPECT_EQ(moved, 2000);
}

TEST(PoseJitterTest, ASeedGivesTheSameLogAndAnotherSeedAnother) {
  auto a = Line(50), b = Line(50), c = Line(50);
  JitterPoses(&a, {.xy_m = 1e-3, .heading_rad = 0, .seed = 7});
  JitterPoses(&b, {.xy_m = 1e-3, .heading_rad = 0, .seed = 7});
  JitterPoses(&c, {.xy_m = 1e-3, .heading_rad = 0, .seed = 8});
  int same = 0, differ = 0;
  for (int i = 0; i < 50; ++i) {
    same += a[i].laser_pose.x == b[i].laser_pose.x && a[i].laser_pose.y == b[i].laser_pose.y;
    differ += a[i].laser_pose.x != c[i].laser_pose.x;
    EXPECT_EQ(a[i].laser_pose.theta, 0.5);  // no heading jitter asked
  }
  EXPECT_EQ(same, 50);
  EXPECT_EQ(differ, 50);
  // std::mt19937's output is fixed by the standard: the first offset of seed 7 is the same
  // on every platform (its first draw is 327741615: 2 * 327741615 / (2^32 - 1) - 1).
  EXPECT_NEAR(a[0].laser_pose.x - 0.2, 1e-3 * (2.0 * 327741615.0 / 4294967295.0 - 1.0), 1e-15);
}

TEST(PoseJitterTest, ZeroBoundsLeaveTheScansAloneAndBadBoundsNameTheField) {
  auto scans = Line(5);
  JitterPoses(&scans, {});
  EXPECT_EQ(scans[3].laser_pose.x, Line(5)[3].laser_pose.x);
  for (const auto& [o, field] : {std::pair{PoseJitterOptions{.xy_m = -1e-3}, "xy_m"},
                                 std::pair{PoseJitterOptions{.xy_m = 2.0}, "xy_m"},
                                 std::pair{PoseJitterOptions{.heading_rad = NAN}, "heading_rad"}}) {
    try {
      JitterPoses(&scans, o);
      ADD_FAILURE() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("PoseJitterOptions.") + field), std::string::npos) << e.what();
    }
  }
}

}  // namespace lookout::datasets
