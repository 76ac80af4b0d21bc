#include "detect/grid/self_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lookout::grid {
namespace {

constexpr double kPi = std::numbers::pi;

// 360 beams of 1 degree from -180 degrees, every one a return at `range`.
LaserScan RingScan(float range) {
  LaserScan s;
  s.start_angle = -kPi;
  s.angle_increment = kPi / 180;
  s.max_range = 30;
  s.ranges.assign(360, range);
  return s;
}

size_t BeamAt(const LaserScan& s, double deg) {
  return static_cast<size_t>(std::lround((deg * kPi / 180 - s.start_angle) / s.angle_increment));
}

// Returns inside a box become invalid readings (no ray at all); returns outside, no-return
// beams through the box and readings already invalid are left as they were.
TEST(SelfFilterTest, ReturnsInsideABoxBecomeInvalidReadings) {
  LaserScan s = RingScan(5.0f);
  const size_t body = BeamAt(s, 135), through = BeamAt(s, 137), invalid = BeamAt(s, 136);
  s.ranges[body] = 0.7f;                   // (-0.49, 0.49): in the box
  s.ranges[through] = 40.0f;               // no return: its ray crosses the box
  s.ranges[invalid] = 0.0f;
  s.ranges[BeamAt(s, 90)] = 0.5f;          // (0, 0.5): beside the box
  SelfFilterOptions o;
  o.boxes = {{-0.6, 0.4, -0.4, 0.6}};
  EXPECT_EQ(ApplySelfFilter(o, &s), 1);
  EXPECT_TRUE(std::isnan(s.ranges[body]));
  EXPECT_EQ(s.Kind(body), BeamKind::kInvalid);
  EXPECT_EQ(s.ranges[through], 40.0f);
  EXPECT_EQ(s.ranges[invalid], 0.0f);
  EXPECT_EQ(s.ranges[BeamAt(s, 90)], 0.5f);
  EXPECT_EQ(s.ranges[BeamAt(s, 0)], 5.0f);
  // A return in either of two boxes; no boxes: nothing changes.
  LaserScan t = RingScan(0.3f);
  o.boxes.push_back({-0.35, -0.35, 0.0, 0.0});
  const int marked = ApplySelfFilter(o, &t);
  int nan = 0;
  for (size_t i = 0; i < t.ranges.size(); ++i) nan += std::isnan(t.ranges[i]);
  EXPECT_EQ(marked, nan);
  EXPECT_GE(marked, 80);  // the quarter circle from -180 to -90 degrees (boundaries included)
  EXPECT_LE(marked, 92);
  LaserScan u = RingScan(0.3f);
  EXPECT_EQ(ApplySelfFilter(SelfFilterOptions{}, &u), 0);
}

TEST(SelfFilterTest, BoxesParseAndValidateNamingTheField) {
  const LaserBox b = ParseLaserBox("-0.6,0.45,-0.4,0.6", "--self-box");
  EXPECT_EQ(b.x_min, -0.6);
  EXPECT_EQ(b.y_min, 0.45);
  EXPECT_EQ(b.x_max, -0.4);
  EXPECT_EQ(b.y_max, 0.6);
  // Written back in both forms, read back as the same box.
  EXPECT_EQ(LaserBoxText(b), "-0.6,0.45,-0.4,0.6");
  const LaserBox back = ParseLaserBox(LaserBoxText(b), "--self-box");
  EXPECT_EQ(back.x_min, b.x_min);
  EXPECT_EQ(back.y_max, b.y_max);
  EXPECT_EQ(LaserBoxesFlow({b, {0, -0.15, 0.1, 0}}), "[[-0.6, 0.45, -0.4, 0.6], [0, -0.15, 0.1, 0]]");
  EXPECT_EQ(LaserBoxesFlow({}), "[]");
  const auto error = [](const std::string& text) {
    try {
      ParseLaserBox(text, "--self-box");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("1,2,3").find("--self-box: '1,2,3' is not x0,y0,x1,y1"), std::string::npos) << error("1,2,3");
  EXPECT_NE(error("0,0,1,1,2").find("more than four"), std::string::npos);
  EXPECT_NE(error("1,0,0,1").find("boxes[0].x_max = 0: must be > x_min"), std::string::npos) << error("1,0,0,1");
  EXPECT_NE(error("0,0,1,nan").find("is not x0,y0,x1,y1"), std::string::npos) << error("0,0,1,nan");
  SelfFilterOptions o;
  o.boxes = {{0, 0, 1, 1}, {0, 0, 1, HUGE_VAL}};
  try {
    o.Validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("SelfFilterOptions.boxes[1].y_max = inf: must be finite"), std::string::npos)
        << x.what();
  }
  SelfMaskEstimateOptions e;
  e.min_fraction = 0;
  EXPECT_THROW(e.Validate(), std::invalid_argument);
  e = {};
  e.cell_m = -1;
  try {
    e.Validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("SelfMaskEstimateOptions.cell_m"), std::string::npos) << x.what();
  }
}

// A robot drives and turns through a square room of 10 m; a post of its own body stands at
// (-0.5, 0.5) in the laser frame, hit by the beams around 135 degrees in every scan. The
// estimator finds one box around the post and nothing of the room; while the robot stands
// still (the first scans) nothing counts, and a robot that never moves gives no box.
TEST(SelfFilterTest, TheEstimatorFindsTheBodyThatMovesWithTheSensor) {
  const auto scan_at = [](const Pose2D& pose) {
    LaserScan s = RingScan(30.0f);
    s.laser_pose = pose;
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      const double a = s.Angle(i);
      const Eigen::Vector2d d(std::cos(a + pose.theta), std::sin(a + pose.theta));
      // The room's walls at x, y = +-5 (global frame).
      double r = 1e9;
      for (int axis = 0; axis < 2; ++axis)
        for (double wall : {-5.0, 5.0}) {
          const double p = axis == 0 ? pose.x : pose.y, v = d[axis];
          if (std::abs(v) > 1e-9 && (wall - p) / v > 0) r = std::min(r, (wall - p) / v);
        }
      // The post: a disc of 0.08 m at (-0.5, 0.5), laser frame.
      const Eigen::Vector2d c(-0.5, 0.5), u(std::cos(a), std::sin(a));
      const double along = c.dot(u), off2 = c.squaredNorm() - along * along;
      if (along > 0 && off2 < 0.08 * 0.08) r = std::min(r, along - std::sqrt(0.08 * 0.08 - off2));
      s.ranges[i] = static_cast<float>(r);
    }
    return s;
  };
  SelfMaskEstimator still;
  const auto add = [&](SelfMaskEstimator& e, const Pose2D& pose) { e.Add(scan_at(pose), pose); };
  for (int k = 0; k < 50; ++k) add(still, {1.0, -1.0, 0.3});
  EXPECT_EQ(still.moving_scans(), 0);
  EXPECT_TRUE(still.Boxes().empty());

  SelfMaskEstimator moving;
  for (int k = 0; k < 20; ++k) add(moving, {0, 0, 0});
  for (int k = 1; k <= 200; ++k) add(moving, {3.0 * std::sin(k * 0.03), 2.0 * std::sin(k * 0.02), k * 0.02});
  EXPECT_EQ(moving.moving_scans(), 200);
  const auto boxes = moving.Boxes();
  ASSERT_EQ(boxes.size(), 1u);
  const LaserBox& b = boxes[0];
  EXPECT_TRUE(b.Contains(-0.5 + 0.08 / std::sqrt(2), 0.5 - 0.08 / std::sqrt(2)));  // the post's face
  EXPECT_GT(b.x_min, -0.75);
  EXPECT_LT(b.x_max, -0.25);
  EXPECT_GT(b.y_min, 0.25);
  EXPECT_LT(b.y_max, 0.75);
  // Filtering with the found box removes the post's returns and no wall's.
  SelfFilterOptions o;
  o.boxes = boxes;
  LaserScan s = scan_at({0.5, 0.5, 1.0});
  const LaserScan raw = s;
  const int marked = ApplySelfFilter(o, &s);
  EXPECT_GT(marked, 5);
  for (size_t i = 0; i < s.ranges.size(); ++i)
    if (std::isnan(s.ranges[i])) {
      EXPECT_LT(raw.ranges[i], 1.0f) << "beam " << i;
    }
}

}  // namespace
}  // namespace lookout::grid
