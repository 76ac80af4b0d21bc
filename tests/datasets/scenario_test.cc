#include "datasets/scenario.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets/simulator.h"

namespace lookout::datasets {
namespace {

using V = Eigen::Vector2d;

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

V Position(const Pose2D& p) { return V(p.x, p.y); }

}  // namespace

TEST(ScenarioTest, LoopRobotTurnsItsCornersAtTheBoundedYawRate) {
  const Scenario sc = Scenario::Make(ScenarioKind::kLoop, 1);
  const double dt = 1.0 / 40;  // the laser's scan period
  const double speed = sc.robot_path().speed_mps;
  double max_step = 0, total_turn = 0;
  // One whole loop (60 s at 0.6 m/s), longer than the scenario.
  for (double t = 0; t < 61; t += dt) {
    const Pose2D a = sc.RobotPoseAt(t), b = sc.RobotPoseAt(t + dt);
    const double turn = Wrap(b.theta - a.theta);
    max_step = std::max(max_step, std::abs(turn));
    total_turn += turn;
    // No jump in position, and the heading is the direction of travel (the pose the laser,
    // the odometry and the camera use is one consistent pose).
    const V step = Position(b) - Position(a);
    ASSERT_LE(step.norm(), speed * dt + 1e-9) << "t = " << t;
    ASSERT_GT(step.norm(), 0.95 * speed * dt) << "t = " << t;
    const double travel = std::atan2(step.y(), step.x());
    ASSERT_LT(std::abs(Wrap(travel - (a.theta + turn / 2))), 3e-3) << "t = " << t;
  }
  EXPECT_LE(max_step, kRobotYawRateRadS * dt + 1e-9);
  EXPECT_GT(max_step, 0.99 * kRobotYawRateRadS * dt);  // it does turn, at that rate
  EXPECT_NEAR(total_turn, -2 * M_PI, 1e-6);           // four right turns
  // A 90-degree corner takes (pi / 2) / yaw rate = 2 s, not one scan.
  int turning_scans = 0;
  for (double t = 0; t < 30; t += dt)
    turning_scans += std::abs(Wrap(sc.RobotPoseAt(t + dt).theta - sc.RobotPoseAt(t).theta)) > 1e-6;
  EXPECT_NEAR(turning_scans * dt, 2 * (M_PI / 2) / kRobotYawRateRadS, 3 * dt);  // corners 1, 2
}

TEST(ScenarioTest, LoopRobotPathStillVisitsItsWaypoints) {
  const Scenario sc = Scenario::Make(ScenarioKind::kLoop, 1);
  const WaypointLoop& path = sc.robot_path();
  ASSERT_EQ(path.waypoints.size(), 4u);
  ASSERT_GT(path.turn_radius_m, 0);
  // A rounded 90-degree corner passes (sqrt(2) - 1) r from its waypoint.
  const double expected = (std::sqrt(2.0) - 1) * path.turn_radius_m;
  for (const V& w : path.waypoints) {
    double nearest = 1e9;
    for (double t = 0; t < 61; t += 0.005) nearest = std::min(nearest, (Position(sc.RobotPoseAt(t)) - w).norm());
    EXPECT_NEAR(nearest, expected, 0.01) << w.transpose();
    EXPECT_LT(nearest, 0.35);
  }
  // Along the legs the robot is on the straight line between the waypoints.
  const Pose2D mid = sc.RobotPoseAt(5.0);
  EXPECT_NEAR(mid.y, 0.0, 1e-12);
  EXPECT_NEAR(mid.theta, 0.0, 1e-12);
  // Deterministic: the same pose from a second scenario value.
  const Scenario again = Scenario::Make(ScenarioKind::kLoop, 7);
  for (double t : {0.0, 15.1, 27.9, 39.9}) {
    EXPECT_EQ(again.RobotPoseAt(t).x, sc.RobotPoseAt(t).x);
    EXPECT_EQ(again.RobotPoseAt(t).theta, sc.RobotPoseAt(t).theta);
  }
}

// The paper's experiment 2 is "similar to the first except that the robot and the
// pedestrians are moving": two walkers whose order of distance to the driving robot swaps
// (four times in 30 s, as in the static scenario), both ahead of it, in the laser's view
// and within the 15 m that the laser metrics score.
TEST(ScenarioTest, MovingScenarioIsExperimentOneWithTheRobotDriving) {
  const Scenario sc = Scenario::Make(ScenarioKind::kMoving, 1);
  ASSERT_EQ(sc.PeopleAt(0).size(), 2u);
  const Pose2D start = sc.RobotPoseAt(0), end = sc.RobotPoseAt(sc.duration_s());
  EXPECT_GT(std::hypot(end.x - start.x, end.y - start.y), 8.0);  // it drives 9 m
  int swaps = 0;
  bool previous = false;
  for (double t = 0; t <= sc.duration_s(); t += 1.0 / 40) {
    const Pose2D r = sc.RobotPoseAt(t);
    const auto people = sc.PeopleAt(t);
    double range[2];
    for (int i = 0; i < 2; ++i) {
      const V d = people[i].position - Position(r);
      range[i] = d.norm();
      ASSERT_GT(range[i], 2.0) << "t = " << t;
      ASSERT_LT(range[i], 15.0) << "t = " << t;
      ASSERT_LT(std::abs(Wrap(std::atan2(d.y(), d.x()) - r.theta)), M_PI / 3) << "t = " << t;
    }
    const bool first_nearer = range[0] < range[1];
    if (t > 0 && first_nearer != previous) ++swaps;
    previous = first_nearer;
  }
  EXPECT_GE(swaps, 4);
  EXPECT_LE(swaps, 6);
}

TEST(ScenarioTest, SharpLoopsAreUnchangedAndShortLegsShrinkTheArc) {
  // Walkers (radius 0): corners are sharp and the waypoints are reached exactly.
  WaypointLoop sharp{{V(0, 0), V(2, 0), V(2, 2)}, 1.0};
  V p, v;
  sharp.At(2.0, &p, &v);
  EXPECT_NEAR((p - V(2, 0)).norm(), 0.0, 1e-12);
  sharp.At(2.5, &p, &v);
  EXPECT_NEAR((p - V(2, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((v - V(0, 1)).norm(), 0.0, 1e-12);
  // A radius larger than the legs allow: each tangent is at most half a leg, so the path
  // stays continuous (no jump between samples) and the speed is kept.
  WaypointLoop round{{V(0, 0), V(1, 0), V(1, 1), V(0, 1)}, 0.5, 5.0};
  V prev;
  round.At(0, &prev, &v);
  EXPECT_NEAR((prev - V(0.5, 0)).norm(), 0.0, 1e-12);  // starts where corner 0's arc ends
  for (double t = 0.01; t < 20; t += 0.01) {
    round.At(t, &p, &v);
    ASSERT_LE((p - prev).norm(), 0.5 * 0.01 + 1e-9) << "t = " << t;
    ASSERT_NEAR(v.norm(), 0.5, 1e-12);
    ASSERT_LT(p.norm(), 1e3);
    prev = p;
  }
  // The square becomes a circle of radius 0.5 about its centre.
  round.At(1.234, &p, &v);
  EXPECT_NEAR((p - V(0.5, 0.5)).norm(), 0.5, 1e-9);
}

TEST(ScenarioTest, SimulatedOdometryTurnsAtTheYawRate) {
  // The scans' robot poses (what the grid, the runtime and the camera use) through the
  // first corner.
  SimulatorOptions o;
  o.scenario = ScenarioKind::kLoop;
  o.duration_s = 17.0;
  o.laser.beams = 31;  // the geometry is what is tested, not the ranges
  const auto scans = Simulate(o);
  ASSERT_EQ(scans.size(), 680u);
  double max_turn = 0;
  for (size_t k = 1; k < scans.size(); ++k)
    max_turn = std::max(max_turn, std::abs(Wrap(scans[k].scan.robot_pose.theta - scans[k - 1].scan.robot_pose.theta)));
  EXPECT_LE(max_turn, kRobotYawRateRadS / 40 + 1e-9);
  EXPECT_NEAR(Wrap(scans.back().scan.robot_pose.theta), -M_PI / 2, 1e-9);  // past corner 1
  const Pose2D truth = Scenario::Make(ScenarioKind::kLoop, 1).RobotPoseAt(scans.back().scan.timestamp);
  EXPECT_NEAR(scans.back().scan.robot_pose.x, truth.x, 1e-9);  // no odometry noise
  EXPECT_NEAR(scans.back().scan.robot_pose.y, truth.y, 1e-9);
}

}  // namespace lookout::datasets
