#include "detect/grid/scan_matcher.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "datasets/scenario.h"
#include "datasets/simulator.h"

namespace lookout::grid {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

OccupancyGridOptions Extent() {
  OccupancyGridOptions g;  // the paper's 60 x 80 m around the origin
  return g;
}

double AngleError(const Pose2D& a, const Pose2D& b) { return std::abs(Pose2D::NormalizeAngle(a.theta - b.theta)); }
double Distance(const Pose2D& a, const Pose2D& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Odometry with a systematic drift on top of the simulator's random one: every true step
// is 3 % too long and turns 0.6 deg per metre driven plus 2 % of its own turn too far.
struct DriftingOdometry {
  Pose2D last_true, odom;
  bool started = false;
  Pose2D Next(const Pose2D& truth) {
    if (!started) {
      started = true;
      last_true = odom = truth;
      return odom;
    }
    Pose2D step = last_true.Inverse().Compose(truth);
    const double dist = std::hypot(step.x, step.y);
    step.x *= 1.03;
    step.y *= 1.03;
    step.theta = step.theta * 1.02 + 0.6 * kDeg * dist;
    odom = odom.Compose(step);
    last_true = truth;
    return odom;
  }
};

// 100 m of driving round the loop scenario's hangar (three walkers about) with drifting
// odometry: the corrected laser pose ends within 5 cm and 1 degree of the truth, while
// odometry alone is metres off.
TEST(ScanMatcherTest, RecoversTheTruePoseAfter100MetresOfDriftingOdometry) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kLoop;
  so.laser.rate_hz = 10;
  so.odometry_noise_translation = 0.01;
  so.odometry_noise_rotation = 0.02;
  const double speed = datasets::Scenario::Make(so.scenario, so.seed).robot_path().speed_mps;
  so.duration_s = 100.0 / speed + 1;
  datasets::Simulator sim(so);
  const Pose2D mount = sim.scenario().laser_mount();
  ScanMatcher matcher({}, Extent());
  DriftingOdometry drift;
  datasets::SimulatedScan s;
  double driven = 0, worst = 0;
  Pose2D prev_truth, truth, corrected, odom;
  int matched = 0, scans = 0;
  while (sim.Next(&s)) {
    truth = sim.scenario().RobotPoseAt(s.scan.timestamp).Compose(mount);
    if (scans > 0) driven += Distance(truth, prev_truth);
    prev_truth = truth;
    // The simulator's noisy odometry, then the systematic drift on its steps.
    odom = drift.Next(s.scan.laser_pose);
    LaserScan scan = s.scan;
    scan.robot_pose = odom.Compose(mount.Inverse());
    scan.laser_pose = odom;
    const ScanMatchResult r = matcher.Correct(scan);
    corrected = r.laser_pose;
    matched += r.matched;
    ++scans;
    worst = std::max(worst, Distance(corrected, truth));
    // The robot pose moves with the laser's (the mount is rigid).
    const Pose2D laser_of_robot = r.robot_pose.Compose(mount);
    ASSERT_NEAR(laser_of_robot.x, r.laser_pose.x, 1e-9);
    ASSERT_NEAR(laser_of_robot.y, r.laser_pose.y, 1e-9);
  }
  ASSERT_GE(driven, 100.0);
  EXPECT_GT(Distance(odom, truth), 1.0) << "the drift is too small to test anything";
  EXPECT_LT(Distance(corrected, truth), 0.05) << "after " << driven << " m";
  EXPECT_LT(AngleError(corrected, truth), 1.0 * kDeg);
  EXPECT_LT(worst, 0.10) << "largest error over the run";
  EXPECT_GT(matched, scans * 9 / 10);
}

// A log without odometry (every pose the origin), matched scan by scan with the motion
// filter off: the whole motion is "unexplained", so each search must find the scan's whole
// step. At 7.5 Hz the steps of the loop scenario's robot reach the edge of the
// +-15 cm window: the plain seed (the last pose) loses the map within metres. With
// predict_unexplained_motion the last match's step seeds the next search, and 40 m round
// the hangar end within 10 cm and 2 degrees of the truth (measured: 0.8 cm, 0.09 deg).
TEST(ScanMatcherTest, ConstantVelocityCarriesALogWithoutOdometry) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kLoop;
  so.laser.rate_hz = 7.5;
  const double speed = datasets::Scenario::Make(so.scenario, so.seed).robot_path().speed_mps;
  so.duration_s = 40.0 / speed;
  const auto scans = datasets::Simulate(so);
  datasets::Simulator sim(so);
  const Pose2D mount = sim.scenario().laser_mount();
  const auto run = [&](bool predict, double* worst) {
    ScanMatcherOptions o;
    o.min_translation_m = 0;
    o.min_rotation_deg = 0;
    o.predict_unexplained_motion = predict;
    ScanMatcher matcher(o, Extent());
    // The map frame is the first scan's laser frame: the truth is seen from there.
    const Pose2D first = sim.scenario().RobotPoseAt(scans.front().scan.timestamp).Compose(mount);
    Pose2D error;
    *worst = 0;
    for (const auto& s : scans) {
      LaserScan scan = s.scan;
      scan.laser_pose = {};
      scan.robot_pose = mount.Inverse();
      const ScanMatchResult r = matcher.Correct(scan);
      const Pose2D truth = first.Inverse().Compose(sim.scenario().RobotPoseAt(s.scan.timestamp).Compose(mount));
      *worst = std::max(*worst, Distance(r.laser_pose, truth));
      error = truth.Inverse().Compose(r.laser_pose);
    }
    return error;
  };
  double worst_predicted = 0, worst_plain = 0;
  const Pose2D predicted = run(true, &worst_predicted);
  run(false, &worst_plain);  // only its worst error on the way matters: it is lost
  EXPECT_LT(std::hypot(predicted.x, predicted.y), 0.10);
  EXPECT_LT(std::abs(predicted.theta), 2.0 * kDeg);
  EXPECT_LT(worst_predicted, 0.2);
  EXPECT_GT(worst_plain, 1.0) << "the plain seed kept up: the test shows nothing";
}

// With odometry and the motion filter on, the prediction only moves scans the filter lets
// through: once odometry stands still, the corrected pose stands still too, however many
// scans come (the last unexplained motion does not drive the robot on).
TEST(ScanMatcherTest, ThePredictionDoesNotDriveAStoppedRobotOn) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kLoop;
  so.laser.rate_hz = 10;
  so.duration_s = 5;
  const auto scans = datasets::Simulate(so);
  ScanMatcherOptions o;
  o.predict_unexplained_motion = true;
  ScanMatcher matcher(o, Extent());
  int matched = 0;
  for (const auto& s : scans) matched += matcher.Correct(s.scan).matched;
  EXPECT_GT(matched, static_cast<int>(scans.size()) / 2);
  const Pose2D parked = matcher.correction().Compose(scans.back().scan.laser_pose);
  for (int k = 0; k < 30; ++k) {
    const ScanMatchResult r = matcher.Correct(scans.back().scan);
    EXPECT_FALSE(r.moved);
    EXPECT_EQ(r.laser_pose.x, parked.x);
    EXPECT_EQ(r.laser_pose.y, parked.y);
    EXPECT_EQ(r.laser_pose.theta, parked.theta);
  }
}

// A static sensor (the static scenario: the robot parked, walkers about) is never matched:
// every pose is exactly the odometry's and the correction stays the identity.
TEST(ScanMatcherTest, StaticSensorStaysAtIdentity) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kStatic;
  so.duration_s = 5;
  ScanMatcher matcher({}, Extent());
  for (const auto& s : datasets::Simulate(so)) {
    const ScanMatchResult r = matcher.Correct(s.scan);
    EXPECT_FALSE(r.matched);
    EXPECT_EQ(r.laser_pose.x, s.scan.laser_pose.x);
    EXPECT_EQ(r.laser_pose.y, s.scan.laser_pose.y);
    EXPECT_EQ(r.laser_pose.theta, s.scan.laser_pose.theta);
    EXPECT_EQ(r.robot_pose.x, s.scan.robot_pose.x);
  }
  EXPECT_EQ(matcher.correction().x, 0.0);
  EXPECT_EQ(matcher.correction().y, 0.0);
  EXPECT_EQ(matcher.correction().theta, 0.0);
}

// Known offsets: the map of one scan, the same scan again with odometry off by up to
// 12 cm and 1.8 degrees (inside the search window) comes back to the true pose.
TEST(ScanMatcherTest, RecoversKnownOffsetsOfOneScan) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kLoop;
  so.duration_s = 0.1;
  const auto scans = datasets::Simulate(so);
  ASSERT_FALSE(scans.empty());
  const LaserScan& base = scans.front().scan;
  const Pose2D offsets[] = {{0.08, -0.05, 1.5 * kDeg}, {-0.12, 0.03, -1.0 * kDeg}, {0.02, 0.11, 1.8 * kDeg},
                            {-0.04, -0.09, -1.7 * kDeg}, {0.0, 0.0, 0.7 * kDeg}, {0.1, 0.0, 0.0}};
  for (const Pose2D& off : offsets) {
    ScanMatcher matcher({}, Extent());
    matcher.Correct(base);  // the map
    LaserScan moved = base;
    moved.laser_pose = base.laser_pose.Compose(off);
    const ScanMatchResult r = matcher.Correct(moved);
    ASSERT_TRUE(r.matched) << off.x << " " << off.y << " " << off.theta;
    EXPECT_LT(Distance(r.laser_pose, base.laser_pose), 0.01) << off.x << " " << off.y << " " << off.theta;
    EXPECT_LT(AngleError(r.laser_pose, base.laser_pose), 0.2 * kDeg) << off.x << " " << off.y << " " << off.theta;
  }
}

// A scan that does not fit the map (nothing where the map has walls) keeps the prediction.
TEST(ScanMatcherTest, ScanThatFitsNothingKeepsThePrediction) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kLoop;
  so.duration_s = 0.1;
  const auto scans = datasets::Simulate(so);
  ScanMatcher matcher({}, Extent());
  matcher.Correct(scans.front().scan);
  LaserScan far = scans.front().scan;
  far.laser_pose.x += 5.0;  // 5 m away: outside the window, the walls do not line up
  far.laser_pose.theta += 0.5;
  const ScanMatchResult r = matcher.Correct(far);
  EXPECT_TRUE(r.moved);
  EXPECT_FALSE(r.matched);
  EXPECT_EQ(r.laser_pose.x, far.laser_pose.x);
  EXPECT_EQ(matcher.correction().x, 0.0);
}

TEST(ScanMatcherTest, ValidateNamesFieldAndValue) {
  ScanMatcherOptions o;
  o.linear_window_m = -0.1;
  try {
    o.Validate();
    FAIL() << "a negative window passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("linear_window_m = -0.1"), std::string::npos) << e.what();
  }
  o = {};
  o.min_score = 2;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  EXPECT_NO_THROW(o.Validate());
  o.resolution_m = 0;
  EXPECT_THROW(ScanMatcher(o, Extent()), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::grid
