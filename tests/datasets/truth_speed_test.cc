#include "datasets/truth_speed.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/atomic_file.h"
#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

// 10 Hz, `scans` scans; the laser drives along x at laser_speed m/s.
struct Log {
  std::vector<double> stamps;
  std::vector<Pose2D> poses;
};
Log Driving(int scans, double laser_speed) {
  Log log;
  for (int k = 0; k < scans; ++k) {
    log.stamps.push_back(100.0 + 0.1 * k);
    log.poses.push_back({laser_speed * 0.1 * k, 0.0, 0.0});
  }
  return log;
}

// Laser-frame labels of people given in the world: person i at world (x0 + v t, y).
GroundTruth LaserFrameLabels(const Log& log, const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& people,
                             const std::string& id_column = "person_id") {
  GroundTruth gt;
  gt.frame = GroundTruthFrame::kLaser;
  gt.id_column = id_column;
  for (size_t k = 0; k < log.stamps.size(); ++k)
    for (size_t i = 0; i < people.size(); ++i) {
      const double t = log.stamps[k] - log.stamps[0];
      const Eigen::Vector2d world = people[i].first + t * people[i].second;
      gt.by_scan[static_cast<int64_t>(k)].push_back(
          {static_cast<int64_t>(k), static_cast<int64_t>(i), log.poses[k].ToLocal(world)});
    }
  return gt;
}

// The robot drives at 1 m/s. A person standing in the world moves at 1 m/s in the laser
// frame, and must read about 0. One walking beside the robot stands still in the laser
// frame, and must read 1 m/s. One crossing at 0.5 m/s must read 0.5 m/s.
TEST(TruthSpeedTest, EstimatesSpeedOverTheGroundFromEachIdsLabels) {
  const Log log = Driving(50, 1.0);
  GroundTruth gt = LaserFrameLabels(log, {{{3, 1}, {0, 0}}, {{0.5, -0.8}, {1, 0}}, {{2, -2}, {0, 0.5}}});
  const TruthSpeedReport r = EstimateTruthSpeeds(&gt, log.stamps, log.poses, {});
  EXPECT_EQ(r.from_column, 0);
  EXPECT_EQ(r.unknown, 0);
  EXPECT_EQ(r.estimated, 150);
  for (const auto& [scan, points] : gt.by_scan) {
    EXPECT_NEAR(points[0].speed_mps, 0.0, 1e-9) << scan;
    EXPECT_NEAR(points[1].speed_mps, 1.0, 1e-9) << scan;
    EXPECT_NEAR(points[2].speed_mps, 0.5, 1e-9) << scan;
  }
}

// At the log's ends the window is cut short: from 0.5 of it (5 of the 10 scans a second)
// the speed is still measured; an object labelled in fewer scans stays unknown.
TEST(TruthSpeedTest, AnObjectSeenTooBrieflyStaysUnknown) {
  const Log log = Driving(4, 0.0);
  GroundTruth gt = LaserFrameLabels(log, {{{3, 1}, {1, 0}}});
  const TruthSpeedReport r = EstimateTruthSpeeds(&gt, log.stamps, log.poses, {});
  EXPECT_EQ(r.unknown, 4);  // 0.3 s from the first label to the last, under 0.5 s
  EXPECT_TRUE(std::isnan(gt.by_scan.at(0)[0].speed_mps));
  const Log longer = Driving(6, 0.0);
  GroundTruth gt2 = LaserFrameLabels(longer, {{{3, 1}, {1, 0}}});
  EXPECT_EQ(EstimateTruthSpeeds(&gt2, longer.stamps, longer.poses, {}).estimated, 6);
  EXPECT_NEAR(gt2.by_scan.at(0)[0].speed_mps, 1.0, 1e-9);
}

// A log whose timestamps are all 0 (some CARMEN logs) gives no time to divide by.
TEST(TruthSpeedTest, TimestampsThatDoNotAdvanceLeaveSpeedsUnknown) {
  Log log = Driving(20, 0.0);
  for (double& t : log.stamps) t = 0.0;
  GroundTruth gt = LaserFrameLabels(log, {{{3, 1}, {0, 0}}});
  const TruthSpeedReport r = EstimateTruthSpeeds(&gt, log.stamps, log.poses, {});
  EXPECT_EQ(r.unknown, 20);
  EXPECT_EQ(r.estimated, 0);
}

// The CSV's speed_mps column wins; nothing is estimated, even without persistent ids.
TEST(TruthSpeedTest, TheSpeedColumnIsReadAndKept) {
  const auto dir = testing::ScratchDir("column");
  WriteFileAtomically(dir / "g.csv",
                      "scan_index,leg_index,x_laser,y_laser,speed_mps\n0,0,1,1,0.25\n0,1,2,2,1.5\n1,0,1,1,-1\n1,1,2,2,x\n");
  GroundTruth gt = ReadGroundTruthCsv(dir / "g.csv");
  EXPECT_TRUE(gt.has_speed_column);
  EXPECT_EQ(gt.rows, 2);
  ASSERT_EQ(gt.skipped, 2);
  EXPECT_NE(gt.problems[0].find("g.csv:4: bad speed_mps '-1'"), std::string::npos) << gt.problems[0];
  EXPECT_NE(gt.problems[1].find("g.csv:5: bad speed_mps 'x'"), std::string::npos) << gt.problems[1];
  const Log log = Driving(2, 0.0);
  const TruthSpeedReport r = EstimateTruthSpeeds(&gt, log.stamps, log.poses, {});
  EXPECT_EQ(r.from_column, 2);
  EXPECT_EQ(r.estimated + r.unknown, 0);
  EXPECT_DOUBLE_EQ(gt.by_scan.at(0)[0].speed_mps, 0.25);
  EXPECT_DOUBLE_EQ(gt.by_scan.at(0)[1].speed_mps, 1.5);
  // Without the column a label has no speed.
  WriteFileAtomically(dir / "n.csv", "scan_index,person_id,x_odom,y_odom\n0,1,1,1\n");
  EXPECT_FALSE(ReadGroundTruthCsv(dir / "n.csv").has_speed_column);
  EXPECT_TRUE(std::isnan(ReadGroundTruthCsv(dir / "n.csv").by_scan.at(0)[0].speed_mps));
}

// leg_index numbers the labels of a scan, and rows without ids are numbered: neither
// follows a person, so estimating from them is refused, naming the column.
TEST(TruthSpeedTest, IdsThatDoNotPersistAreRefused) {
  const Log log = Driving(10, 0.0);
  GroundTruth legs = LaserFrameLabels(log, {{{3, 1}, {0, 0}}}, "leg_index");
  EXPECT_FALSE(HasPersistentIds(legs));
  try {
    EstimateTruthSpeeds(&legs, log.stamps, log.poses, {});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'leg_index' numbers the labels of each scan"), std::string::npos) << e.what();
  }
  GroundTruth numbered = LaserFrameLabels(log, {{{3, 1}, {0, 0}}}, "");
  EXPECT_THROW(EstimateTruthSpeeds(&numbered, log.stamps, log.poses, {}), std::invalid_argument);
  EXPECT_TRUE(HasPersistentIds(LaserFrameLabels(log, {}, "id")));
  EXPECT_TRUE(HasPersistentIds(LaserFrameLabels(log, {}, "person_id")));
}

// Odometry-frame labels are used as they are; a label whose scan the log lacks stays
// unknown; bad options name their field.
TEST(TruthSpeedTest, OdometryFrameLabelsAndScansOutsideTheLog) {
  const Log log = Driving(20, 2.0);
  GroundTruth gt;
  gt.id_column = "person_id";
  for (int64_t k = 0; k < 25; ++k) gt.by_scan[k].push_back({k, 4, Eigen::Vector2d(0.08 * k, 1.0)});  // 0.8 m/s
  const TruthSpeedReport r = EstimateTruthSpeeds(&gt, log.stamps, log.poses, {});
  EXPECT_EQ(r.unknown, 5);
  EXPECT_NEAR(gt.by_scan.at(10)[0].speed_mps, 0.8, 1e-9);
  EXPECT_TRUE(std::isnan(gt.by_scan.at(22)[0].speed_mps));
  TruthSpeedOptions o;
  o.window_s = 0;
  try {
    o.Validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("TruthSpeedOptions.window_s = 0"), std::string::npos) << e.what();
  }
  o = {};
  o.min_span_fraction = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

// leg_tracker's labels: each scan's legs numbered 0, 1, ... in no lasting order. Linked
// (--gt-speed-link) after grouping a person's legs (--gt-group), a walker's legs read the
// walker's speed and a standing person's legs 0, even though the numbers swap every scan.
TEST(TruthSpeedTest, LabelsWithoutLastingIdsAreLinkedScanToScan) {
  const Log log = Driving(30, 0.0);
  GroundTruth gt;
  gt.frame = GroundTruthFrame::kLaser;
  gt.id_column = "leg_index";
  for (int64_t k = 0; k < 30; ++k) {
    const double x = 1.0 + 0.1 * k;  // the walker, 1 m/s; its legs 0.25 m apart
    std::vector<Eigen::Vector2d> legs = {{x, 0.0}, {x, 0.25}, {3.0, 2.0}, {3.2, 2.0}};
    if (k % 2) std::reverse(legs.begin(), legs.end());
    for (size_t i = 0; i < legs.size(); ++i) gt.by_scan[k].push_back({k, static_cast<int64_t>(i), legs[i]});
  }
  TruthSpeedOptions o;
  EXPECT_THROW(EstimateTruthSpeeds(&gt, log.stamps, log.poses, o), std::invalid_argument);
  o.link_m = 0.5;
  o.group_m = 0.6;
  GroundTruth linked = gt;
  const TruthSpeedReport r = EstimateTruthSpeeds(&linked, log.stamps, log.poses, o);
  EXPECT_EQ(r.estimated, 120);
  for (const auto& [scan, points] : linked.by_scan)
    for (const auto& p : points) EXPECT_NEAR(p.speed_mps, p.position.y() < 1.0 ? 1.0 : 0.0, 1e-9) << scan;
  // A gap longer than the window starts a new object: the first scan after it has only
  // itself and its followers in its window, so the speeds stay right.
  GroundTruth gap = gt;
  for (int64_t k = 10; k < 20; ++k) gap.by_scan.erase(k);
  EXPECT_EQ(EstimateTruthSpeeds(&gap, log.stamps, log.poses, o).estimated, 80);
  for (const auto& p : gap.by_scan.at(20)) EXPECT_NEAR(p.speed_mps, p.position.y() < 1.0 ? 1.0 : 0.0, 1e-9);
  o.link_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace lookout::datasets
