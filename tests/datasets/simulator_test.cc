#include "datasets/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/atomic_file.h"
#include "datasets/laser_ground_truth.h"
#include "tests/test_support.h"

namespace lookout::datasets {

TEST(SimulatorTest, ProducesUtm30lxScansDeterministically) {
  SimulatorOptions o;
  o.duration_s = 0.1;
  const auto a = Simulate(o), b = Simulate(o);
  ASSERT_EQ(a.size(), 4u);  // 40 Hz
  ASSERT_EQ(a[0].scan.ranges.size(), 1081u);
  EXPECT_NEAR(a[0].scan.angle_increment * 1080, 270.0 * M_PI / 180, 1e-9);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].scan.ranges, b[k].scan.ranges);
  o.seed = 2;
  EXPECT_NE(Simulate(o)[0].scan.ranges, a[0].scan.ranges);
}

TEST(SimulatorTest, GroundTruthAgreesWithTheScanGeometry) {
  SimulatorOptions o;
  o.duration_s = 0.05;
  o.laser.range_noise_m = 0;
  o.laser.dropout = 0;
  const auto scans = Simulate(o);
  const Scenario sc = Scenario::Make(o.scenario, o.seed);
  ASSERT_EQ(scans[1].people.size(), 2u);  // both walkers of the static scenario are visible
  for (const auto& p : scans[1].people) {
    const auto truth = sc.PeopleAt(scans[1].scan.timestamp)[p.id].position;
    EXPECT_NEAR((p.odom - truth).norm(), 0.0, 1e-9);  // no odometry noise
    const std::vector<PersonState> people = sc.PeopleAt(scans[1].scan.timestamp);  // kept: legs below point into it
    for (int k = 0; k < 2; ++k) EXPECT_NEAR((p.legs_odom[k] - people[p.id].legs[k]).norm(), 0.0, 1e-9) << "leg " << k;
    // Some beam ends within a leg's reach of the person's centre.
    double best = 1e9;
    const auto& s = scans[1].scan;
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      if (s.Kind(i) != BeamKind::kHit) continue;
      const double a = s.laser_pose.theta + s.Angle(i);
      const Eigen::Vector2d e(s.laser_pose.x + s.ranges[i] * std::cos(a), s.laser_pose.y + s.ranges[i] * std::sin(a));
      best = std::min(best, (e - truth).norm());
    }
    EXPECT_LT(best, 0.2);
  }
}

TEST(SimulatorTest, StaticScenarioSwapsTheOrderOfDistance) {
  const Scenario sc = Scenario::Make(ScenarioKind::kStatic, 1);
  auto order = [&](double t) {
    const auto p = sc.PeopleAt(t);
    return p[0].position.norm() < p[1].position.norm();
  };
  const bool first = order(0.0);
  bool swapped = false;
  for (double t = 0; t < sc.duration_s(); t += 0.5) swapped |= order(t) != first;
  EXPECT_TRUE(swapped);
  for (double t = 0; t < sc.duration_s(); t += 0.5)
    for (const auto& p : sc.PeopleAt(t)) {
      EXPECT_GE(p.velocity.norm(), 0.5);
      EXPECT_LE(p.velocity.norm(), 2.0);
    }
  EXPECT_EQ(sc.RobotPoseAt(3.0).x, 0.0);
  for (ScenarioKind kind : {ScenarioKind::kMoving, ScenarioKind::kLoop}) {
    const Scenario mv = Scenario::Make(kind, 1);
    const Pose2D a = mv.RobotPoseAt(0), b = mv.RobotPoseAt(5);
    EXPECT_GT(std::hypot(b.x - a.x, b.y - a.y), 1.0) << ScenarioName(kind);
  }
}

TEST(SimulatorTest, SimCommandWritesALogAndGroundTruthThatTrackReads) {
  const auto dir = testing::ScratchDir("sim");
  auto r = testing::RunLookout("sim --scenario static --duration 1 --out '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir / "static.robotlaser1.log.gz"));
  ASSERT_TRUE(std::filesystem::exists(dir / "static.gt.csv"));
  const GroundTruth gt = ReadGroundTruthCsv(dir / "static.gt.csv");
  EXPECT_EQ(gt.frame, GroundTruthFrame::kGlobal);
  EXPECT_EQ(gt.id_column, "person_id");
  r = testing::RunLookout("track --log '" + (dir / "static.robotlaser1.log.gz").string() + "' --gt '" +
                          (dir / "static.gt.csv").string() + "' --json '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string json = ReadFile(dir / "m.json");
  for (const char* key : {"precision", "recall", "f1", "median_position_error_m", "match_radius_m", "scans", "scored_scans"})
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;
  EXPECT_EQ(testing::RunLookout("sim --scenario nowhere --out '" + dir.string() + "'").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("track --log '" + (dir / "none.log").string() + "'").exit_code, 1);
}

}  // namespace lookout::datasets
