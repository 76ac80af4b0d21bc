#include "detect/pointing/pan_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "detect/devices/ptu_motion_model.h"

namespace lookout::pointing {
namespace {

constexpr double kDeg = M_PI / 180;

grid::Track StandingAt(double range, double bearing_deg) {
  grid::Track t;
  t.id = 1;
  t.position = {range * std::cos(bearing_deg * kDeg), range * std::sin(bearing_deg * kDeg)};
  t.confirmed = true;
  t.covariance = Eigen::Matrix4d::Identity() * 0.01;
  return t;
}

PanPlannerOptions Predictive() {
  PanPlannerOptions o;
  o.rule = PointingRule::kPredictive;
  return o;
}

const PanUnitDynamics kUnit{1.6, 3.6, 0.9};

}  // namespace

TEST(PanPlannerTest, PredictPoseFollowsTheArcOfAConstantTwist) {
  const double v = 0.6, w = 45 * kDeg, r = v / w;
  RobotMotion left{{v, 0}, w};
  Pose2D p = PredictPose({}, left, (M_PI / 2) / w);  // a quarter turn to the left
  EXPECT_NEAR(p.x, r, 1e-9);
  EXPECT_NEAR(p.y, r, 1e-9);
  EXPECT_NEAR(p.theta, M_PI / 2, 1e-12);
  RobotMotion right{{v, 0}, -w};
  p = PredictPose({}, right, (M_PI / 2) / w);
  EXPECT_NEAR(p.x, r, 1e-9);
  EXPECT_NEAR(p.y, -r, 1e-9);
  // Heading south, driving straight: the global velocity is kept.
  p = PredictPose({1, 2, -M_PI / 2}, {{0, -v}, 0}, 2.0);
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 2 - 2 * v, 1e-12);
}

TEST(PanPlannerTest, PredictiveRuleAimsWhereTheTurningRobotWillSeeTheTarget) {
  const CameraGeometry cam(CameraGeometryOptions{});
  const PanPlanner planner(Predictive());
  const grid::Track target = StandingAt(5, 0);  // straight ahead, standing still
  const PanDecision still = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0);
  EXPECT_NEAR(still.aim_bearing, 0, 1e-9);
  EXPECT_FALSE(still.command);
  // The robot turns left at 90 deg/s: by the time the unit gets there the target is to
  // the right of the robot's axis.
  PlanContext turning;
  turning.robot_motion.yaw_rate = 90 * kDeg;
  const PanDecision d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, turning);
  EXPECT_GT(d.aim_bearing, -90 * kDeg * d.lead_time_s - 1e-9);  // at most the turn over the lead
  EXPECT_LT(d.aim_bearing, -3 * kDeg);
}

TEST(PanPlannerTest, AnticipatedTargetIsFramedWhileTheCurrentOneStaysInView) {
  const CameraGeometry cam(CameraGeometryOptions{});
  const PanPlanner planner(Predictive());
  const double reach = 30 * kDeg * (1 - planner.options().frame_margin_fraction);
  const grid::Track target = StandingAt(5, 20);
  // A coming target 40 degrees away: both fit in the 60-degree view.
  PlanContext near;
  grid::Track next = StandingAt(5.5, -20);
  next.id = 2;
  near.next = &next;
  PanDecision d = planner.Plan(cam, {}, target, 0, 20 * kDeg, 20 * kDeg, kUnit, 2.0, near);
  ASSERT_TRUE(d.command);
  EXPECT_NEAR(d.aim_bearing, 20 * kDeg - reach, 1e-6);
  EXPECT_TRUE(cam.View({}, target.position, *d.command).in_view);
  EXPECT_TRUE(cam.View({}, next.position, *d.command).in_view);
  // One 120 degrees away does not fit: the aim goes toward it only as far as keeps the
  // current target inside the view.
  next = StandingAt(5.5, -100);
  d = planner.Plan(cam, {}, target, 0, 20 * kDeg, 20 * kDeg, kUnit, 2.0, near);
  ASSERT_TRUE(d.command);
  EXPECT_NEAR(d.aim_bearing, 20 * kDeg - reach, 1e-6);
  EXPECT_TRUE(cam.View({}, target.position, *d.command).in_view);
  // A coming target the camera already has next to the current one: nothing to do.
  next = StandingAt(5.5, 25);
  d = planner.Plan(cam, {}, target, 0, 20 * kDeg, 22 * kDeg, kUnit, 2.0, near);
  EXPECT_FALSE(d.command);
}

TEST(PanPlannerTest, PaperRuleIgnoresTheAnticipatedTarget) {
  const CameraGeometry cam(CameraGeometryOptions{});
  const PanPlanner planner(PanPlannerOptions{});
  const grid::Track target = StandingAt(5, 50);  // out of view at pan 0
  grid::Track next = StandingAt(4, -40);
  PlanContext c;
  c.next = &next;
  c.robot_motion.yaw_rate = 1.0;
  const PanDecision d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, c);
  ASSERT_TRUE(d.command);
  EXPECT_NEAR(*d.command, 50 * kDeg, 1e-9);  // the target's current bearing
  PanPlannerOptions bad;
  bad.frame_margin_fraction = 1.0;
  EXPECT_THROW(PanPlanner{bad}, std::invalid_argument);
}

}  // namespace lookout::pointing

namespace lookout::pointing {

TEST(PanPlannerTest, LeavesTheTargetForAFirmSwitchOnlyWhenItComesBeforeTheMidpoint) {
  const CameraGeometry cam(CameraGeometryOptions{});
  const PanPlanner planner(Predictive());
  const grid::Track target = StandingAt(8, 0);
  grid::Track next = StandingAt(6, -120);  // too far to frame both
  next.id = 2;
  PlanContext c;
  c.next = &next;
  c.may_leave = true;
  // The unit needs TimeToPass(120 deg, 60 deg) (plus the latency) to reach the midpoint.
  const double t_mid = devices::PtuMotionModel::TimeToPass(120 * kDeg, 60 * kDeg, kUnit.speed_rad_s,
                                                  kUnit.acceleration_rad_s2, kUnit.base_speed_rad_s);
  c.next_in_s = planner.options().latency_s + t_mid + 0.1;  // later: keep the target in view
  PanDecision d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, c);
  EXPECT_FALSE(d.left_for_next);
  if (d.command) {
    EXPECT_TRUE(cam.View({}, target.position, *d.command).in_view);
  }
  c.next_in_s = planner.options().latency_s + t_mid - 0.05;  // sooner: go
  d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, c);
  EXPECT_TRUE(d.left_for_next);
  ASSERT_TRUE(d.command);
  EXPECT_NEAR(*d.command, -120 * kDeg, 1e-6);
  // Once left, a later (re-estimated) switch time does not turn the unit back halfway.
  c.leaving = true;
  c.next_in_s = 0.5;
  EXPECT_TRUE(planner.Plan(cam, {}, target, 0, -40 * kDeg, -120 * kDeg, kUnit, 2.0, c).left_for_next);
  // Not a firm switch (a young track, or a crossing of distances): the target stays in view.
  c.may_leave = false;
  c.leaving = false;
  c.next_in_s = 0;
  d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, c);
  EXPECT_FALSE(d.left_for_next);
  ASSERT_TRUE(d.command);
  EXPECT_TRUE(cam.View({}, target.position, *d.command).in_view);
  // Both fit: framed together, never left.
  grid::Track close = StandingAt(6, -40);
  close.id = 3;
  c.next = &close;
  c.may_leave = true;
  d = planner.Plan(cam, {}, target, 0, 0, 0, kUnit, 2.0, c);
  EXPECT_FALSE(d.left_for_next);
}

}  // namespace lookout::pointing
