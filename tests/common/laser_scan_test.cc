#include "common/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lookout {
namespace {

LaserScan FourBeams() {
  LaserScan s;
  s.start_angle = -M_PI / 2;
  s.angle_increment = M_PI / 2;
  s.min_range = 0.1f;
  s.max_range = 10.0f;
  s.ranges = {2.0f, 1.0f, std::numeric_limits<float>::infinity(), 0.05f};
  return s;
}

TEST(LaserScanTest, BeamsPointAtEvenlySpacedBearingsInTheLaserFrame) {
  const LaserScan s = FourBeams();
  EXPECT_NEAR(s.Angle(0), -M_PI / 2, 1e-15);
  EXPECT_NEAR(s.Angle(2), M_PI / 2, 1e-15);
  // Beam 0 looks right (-y), beam 1 ahead (+x): the laser frame, not the global one.
  EXPECT_NEAR(s.Point(0).x(), 0.0, 1e-12);
  EXPECT_NEAR(s.Point(0).y(), -2.0, 1e-12);
  EXPECT_NEAR(s.Point(1).x(), 1.0, 1e-12);
  EXPECT_NEAR(s.Point(1).y(), 0.0, 1e-12);
}

TEST(LaserScanTest, PointIgnoresTheLaserPose) {
  LaserScan s = FourBeams();
  const Eigen::Vector2d before = s.Point(0);
  s.laser_pose = {5.0, -3.0, 1.0};
  EXPECT_EQ(s.Point(0), before);
  // The global return is the pose applied to it.
  const Eigen::Vector2d g = s.laser_pose.ToParent(s.Point(1));
  EXPECT_NEAR(g.x(), 5.0 + std::cos(1.0), 1e-12);
  EXPECT_NEAR(g.y(), -3.0 + std::sin(1.0), 1e-12);
}

TEST(LaserScanTest, KindTellsHitsFromNoReturnAndInvalidReadings) {
  LaserScan s = FourBeams();
  EXPECT_EQ(s.Kind(0), BeamKind::kHit);
  EXPECT_EQ(s.Kind(2), BeamKind::kNoReturn);  // +inf
  EXPECT_EQ(s.Kind(3), BeamKind::kInvalid);   // under min_range
  s.ranges[1] = 10.0f;
  EXPECT_EQ(s.Kind(1), BeamKind::kNoReturn);  // at max_range
  s.ranges[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(s.Kind(1), BeamKind::kInvalid);
  s.ranges[1] = 0.0f;
  EXPECT_EQ(s.Kind(1), BeamKind::kInvalid);
}

}  // namespace
}  // namespace lookout
