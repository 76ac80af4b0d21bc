#include "detect/grid/leg_features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace lookout::grid {
namespace {

constexpr double kPi = std::numbers::pi;

// n points on the arc of the circle (centre, r) from angle a0 to a1.
std::vector<Eigen::Vector2d> Arc(const Eigen::Vector2d& centre, double r, double a0, double a1, int n) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    p.push_back(centre + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return p;
}

TEST(LegFeaturesTest, CircularArcHasItsRadiusAndConstantInscribedAngle) {
  // The near side of a leg of radius 6 cm, 2 m ahead: 120 degrees of arc in 9 returns.
  const double r = 0.06, span = 2 * kPi / 3;
  const auto p = Arc({2, 0}, r, kPi - span / 2, kPi + span / 2, 9);
  const LegFeatures f = ComputeLegFeatures(p, 1.5, 0.8);
  EXPECT_EQ(f[kPoints], 9);
  EXPECT_NEAR(f[kRadius], r, 1e-5);
  EXPECT_NEAR(f[kCircularity], 0, 1e-9);
  EXPECT_GT(f[kLinearity], 1e-4);  // an arc is not a line
  EXPECT_NEAR(f[kWidth], 2 * r * std::sin(span / 2), 1e-6);
  const double step = span / 8;
  EXPECT_NEAR(f[kBoundaryLength], 8 * 2 * r * std::sin(step / 2), 1e-6);
  EXPECT_NEAR(f[kBoundaryRegularity], 0, 1e-5);
  EXPECT_NEAR(f[kMeanCurvature], 1 / r, 1e-3);          // three points on the circle: radius r
  EXPECT_NEAR(f[kMeanAngleDifference], step, 1e-5);     // a regular polygon turns by its step
  EXPECT_NEAR(f[kIavMean], kPi - span / 2, 1e-5);       // inscribed angle theorem
  EXPECT_NEAR(f[kIavStd], 0, 1e-3);
  EXPECT_FLOAT_EQ(f[kJumpPrev], 1.5f);
  EXPECT_FLOAT_EQ(f[kJumpNext], 0.8f);
  Eigen::Vector2d c(0, 0);
  for (const auto& q : p) c += q;
  c /= 9;
  EXPECT_NEAR(f[kRange], c.norm(), 1e-6);
  EXPECT_LT(f[kRange], 2.0);  // the near side's centroid is in front of the centre
}

TEST(LegFeaturesTest, LineIsLinearWithTheLargestRadius) {
  std::vector<Eigen::Vector2d> p;
  for (int i = 0; i < 9; ++i) p.push_back({1.0, -0.2 + 0.05 * i});
  const LegFeatures f = ComputeLegFeatures(p, 20.0, 0.3);
  EXPECT_NEAR(f[kLinearity], 0, 1e-12);
  EXPECT_FLOAT_EQ(f[kRadius], static_cast<float>(kMaxRadius));
  EXPECT_NEAR(f[kCircularity], 0, 1e-12);
  EXPECT_NEAR(f[kWidth], 0.4, 1e-6);
  EXPECT_NEAR(f[kBoundaryLength], 0.4, 1e-6);
  EXPECT_NEAR(f[kBoundaryRegularity], 0, 1e-6);
  EXPECT_NEAR(f[kMeanCurvature], 0, 1e-6);
  EXPECT_NEAR(f[kMeanAngleDifference], 0, 1e-6);
  EXPECT_NEAR(f[kIavMean], kPi, 1e-6);
  EXPECT_NEAR(f[kIavStd], 0, 1e-3);
  // Offsets -0.2..0.2 in steps of 0.05: mean square 0.0166...
  EXPECT_NEAR(f[kStdDev], std::sqrt(0.15 / 9), 1e-6);
  EXPECT_NEAR(f[kMedianDev], (0.2 + 0.15 + 0.1 + 0.05) * 2 / 9, 1e-6);
  EXPECT_FLOAT_EQ(f[kJumpPrev], static_cast<float>(kMaxJump));  // capped
  EXPECT_NEAR(f[kRange], 1.0, 1e-6);
}

TEST(LegFeaturesTest, FewPointsGiveZeroShapeFeatures) {
  const LegFeatures f = ComputeLegFeatures({{1, 0}, {1, 0.05}}, 1, 1);
  EXPECT_EQ(f[kPoints], 2);
  EXPECT_EQ(f[kMeanCurvature], 0);
  EXPECT_EQ(f[kIavMean], 0);
  EXPECT_FLOAT_EQ(f[kRadius], static_cast<float>(kMaxRadius));
  EXPECT_THROW(ComputeLegFeatures({}, 1, 1), std::invalid_argument);
}

// A scan (1 degree beams over 180 degrees) of a wall at x = 3 m (|bearing| < 30 deg, no return
// elsewhere) with a leg (r = 6 cm) at (1.5, 0) in front of it.
LaserScan WallAndLeg() {
  LaserScan s;
  s.start_angle = -kPi / 2;
  s.angle_increment = kPi / 180;
  s.max_range = 20;
  const Eigen::Vector2d leg(1.5, 0);
  const double r = 0.06;
  for (int i = 0; i <= 180; ++i) {
    const double a = s.Angle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    float range = std::numeric_limits<float>::infinity();
    if (std::abs(a) < kPi / 6) range = static_cast<float>(3.0 / std::cos(a));
    const double b = d.dot(leg), disc = b * b - (leg.squaredNorm() - r * r);
    if (disc >= 0) range = static_cast<float>(b - std::sqrt(disc));
    s.ranges.push_back(range);
  }
  return s;
}

TEST(LegFeaturesTest, ScanSplitsAtJumpsIntoWallLegWall) {
  LaserScan scan = WallAndLeg();
  scan.laser_pose = {1, 2, kPi / 2};
  const auto segs = SegmentScan(scan, {});
  ASSERT_EQ(segs.size(), 3u);
  const LaserSegment& leg = segs[1];
  EXPECT_EQ(leg.points.size(), 5u);  // bearings -2..2 deg (half-width asin(0.04) = 2.3 deg)
  EXPECT_EQ(leg.first_beam, 88);
  EXPECT_EQ(leg.last_beam, 92);
  EXPECT_NEAR(leg.features[kRadius], 0.06, 1e-4);
  EXPECT_NEAR(leg.features[kJumpPrev], 1.5, 0.05);  // back to the wall at 3 m
  EXPECT_NEAR(leg.features[kJumpNext], 1.5, 0.05);
  EXPECT_NEAR(leg.centroid_laser.y(), 0, 1e-9);
  EXPECT_NEAR(leg.centroid_laser.x(), 1.445, 0.01);
  // Global frame: the laser at (1, 2) looking along +y.
  EXPECT_NEAR(leg.centroid.x(), 1.0, 1e-9);
  EXPECT_NEAR(leg.centroid.y(), 2 + leg.centroid_laser.x(), 1e-9);
  // The walls' features: linear, large radius.
  EXPECT_LT(segs[0].features[kLinearity], 1e-9);
  EXPECT_FLOAT_EQ(segs[0].features[kJumpPrev], static_cast<float>(kMaxJump));  // nothing before
  EXPECT_GT(segs[0].features[kWidth], 1.5);
  EXPECT_NEAR(segs[0].features[kJumpNext], leg.features[kJumpPrev], 1e-6);
}

TEST(LegFeaturesTest, MinPointsAndMaxRangeDropSegments) {
  const LaserScan scan = WallAndLeg();
  LegSegmentOptions o;
  o.min_points = 6;  // the leg has 5
  EXPECT_EQ(SegmentScan(scan, o).size(), 2u);
  o.min_points = 3;
  o.max_range_m = 2.0;  // only the leg
  const auto segs = SegmentScan(scan, o);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].points.size(), 5u);
  // A jump distance larger than leg-to-wall makes one segment of everything.
  o.max_range_m = 0;
  o.jump_distance_m = 2.0;
  EXPECT_EQ(SegmentScan(scan, o).size(), 1u);
}

TEST(LegFeaturesTest, ValidateNamesTheField) {
  LegSegmentOptions o;
  o.jump_distance_m = 0;
  try {
    o.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("jump_distance_m"), std::string::npos) << e.what();
  }
  o = {};
  o.min_points = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::grid
