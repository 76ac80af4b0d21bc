#include "datasets/laser_ground_truth.h"

#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include "datasets/laser_track_metrics.h"
#include "tests/test_support.h"

namespace lookout::datasets {

TEST(LaserGroundTruthTest, PrefersTheOdometryFrameAndFindsTheIdColumn) {
  const auto dir = testing::ScratchDir("gt");
  WriteFileAtomically(dir / "g.csv",
                      "# note\nscan_index,stamp,person_id,x_odom,y_odom,x_laser,y_laser\n"
                      "3,0.1,7,1.0,2.0,9,9\n3,0.1,8,3.0,4.0,9,9\nbad,row\n4,0.2,x,1,1,1,1\n");
  const GroundTruth gt = ReadGroundTruthCsv(dir / "g.csv");
  EXPECT_EQ(gt.frame, GroundTruthFrame::kGlobal);
  EXPECT_EQ(gt.id_column, "person_id");
  EXPECT_EQ(gt.rows, 2);
  EXPECT_EQ(gt.skipped, 2);
  ASSERT_EQ(gt.by_scan.at(3).size(), 2u);
  EXPECT_EQ(gt.by_scan.at(3)[1].object_id, 8);
  EXPECT_DOUBLE_EQ(gt.by_scan.at(3)[1].position.x(), 3.0);
  EXPECT_NE(gt.problems[0].find("g.csv:5"), std::string::npos);
}

TEST(LaserGroundTruthTest, ReadsLaserFrameLegLabels) {
  const auto dir = testing::ScratchDir("legs");
  WriteFileAtomically(dir / "l.csv", "scan_index,scan_stamp,leg_index,x_laser,y_laser\n2,1.5,0,1.9889,0.0976\n");
  const GroundTruth gt = ReadGroundTruthCsv(dir / "l.csv");
  EXPECT_EQ(gt.frame, GroundTruthFrame::kLaser);
  EXPECT_EQ(gt.id_column, "leg_index");
  EXPECT_EQ(gt.by_scan.at(2)[0].position.y(), 0.0976);
  WriteFileAtomically(dir / "n.csv", "scan,x,y\n1,2,3\n");
  EXPECT_THROW(ReadGroundTruthCsv(dir / "n.csv"), std::runtime_error);
}

TEST(LaserGroundTruthTest, IndicesAndIdsBeyondExactIntegersAreSkippedRows) {
  const auto dir = testing::ScratchDir("huge");
  WriteFileAtomically(dir / "g.csv",
                      "scan_index,person_id,x_odom,y_odom\n"
                      "6.66667e+90,1,0,0\n1,9.3e18,0,0\n1,-inf,0,0\n1,nan,0,0\n"
                      "9007199254740992,2,1,1\n");
  const GroundTruth gt = ReadGroundTruthCsv(dir / "g.csv");
  EXPECT_EQ(gt.rows, 1);
  EXPECT_EQ(gt.skipped, 4);
  EXPECT_EQ(gt.by_scan.at(9007199254740992LL)[0].object_id, 2);
  ASSERT_GE(gt.problems.size(), 2u);
  EXPECT_NE(gt.problems[0].find("g.csv:2: bad scan_index"), std::string::npos) << gt.problems[0];
  EXPECT_NE(gt.problems[1].find("g.csv:3: bad person_id"), std::string::npos) << gt.problems[1];
}

// Every input the fuzzer found (fuzz/regressions/ground_truth/) is read or rejected cleanly.
TEST(LaserGroundTruthTest, ReplaysTheFuzzersFindings) {
  EXPECT_GE(testing::ReplayFuzzFindings("ground_truth", [](const auto& p) { ReadGroundTruthCsv(p); }), 1);
}

TEST(LaserTrackMetricsTest, MatchesOneToOneWithinTheRadius) {
  TrackScoreOptions o;
  o.match_radius_m = 0.5;
  TrackScorer s(o);
  // Two truths, three detections: one good match (0.1 m), one too far, one spare.
  s.AddScan({0, 0}, {{1, 0}, {5, 0}}, {{1.1, 0}, {1.2, 0}, {5.6, 0}});
  const TrackScore r = s.Result();
  EXPECT_EQ(r.true_positives, 1);
  EXPECT_EQ(r.false_positives, 2);
  EXPECT_EQ(r.false_negatives, 1);
  EXPECT_NEAR(r.precision, 1.0 / 3, 1e-12);
  EXPECT_NEAR(r.recall, 0.5, 1e-12);
  EXPECT_NEAR(r.median_position_error_m, 0.1, 1e-12);
}

TEST(LaserTrackMetricsTest, RoiAndRangeExcludeBothSides) {
  TrackScoreOptions o;
  o.roi = Eigen::Vector4d(0, -1, 2, 1);
  TrackScorer s(o);
  s.AddScan({0, 0}, {{1, 0}, {5, 0}}, {{1, 0}, {7, 0}});
  EXPECT_EQ(s.Result().false_positives, 0);
  EXPECT_EQ(s.Result().false_negatives, 0);
  EXPECT_EQ(s.Result().true_positives, 1);
}

// Grouped truths: two legs 0.3 m apart are one person at their mean, a third leg 1 m away
// another. A leg object on each of the first two legs is then one match and one false
// positive; the person's mean is within the radius of both, and the nearer takes it.
TEST(LaserTrackMetricsTest, GroupedTruthsScoreLegsAsPeople) {
  const std::vector<Eigen::Vector2d> legs{{2.0, 0.0}, {2.3, 0.0}, {3.3, 0.0}};
  const std::vector<Eigen::Vector2d> objects{{2.0, 0.0}, {2.28, 0.0}};
  TrackScoreOptions o;
  o.match_radius_m = 0.5;
  TrackScorer as_legs(o);
  as_legs.AddScan({0, 0}, legs, objects);
  EXPECT_EQ(as_legs.Result().true_positives, 2);
  EXPECT_EQ(as_legs.Result().false_negatives, 1);
  EXPECT_EQ(as_legs.Result().false_positives, 0);
  o.group_truths_m = 0.6;
  TrackScorer as_people(o);
  as_people.AddScan({0, 0}, legs, objects);
  const TrackScore r = as_people.Result();
  EXPECT_EQ(r.true_positives, 1);
  EXPECT_EQ(r.false_positives, 1);
  EXPECT_EQ(r.false_negatives, 1);  // the lone leg at 3.3 m: a second person
  EXPECT_NEAR(r.median_position_error_m, 0.13, 1e-12);  // (2.28, 0) to the mean (2.15, 0)
  // Single linkage: a chain of points each 0.5 m from the next is one group.
  TrackScorer chain(o);
  chain.AddScan({0, 0}, {{0, 1}, {0.5, 1}, {1.0, 1}}, {{0.5, 1}});
  EXPECT_EQ(chain.Result().true_positives, 1);
  EXPECT_EQ(chain.Result().false_negatives, 0);
  o.group_truths_m = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

// Ignored truths (people slower than `track --gt-min-speed`): an object on one is neither a
// true nor a false positive, and one left unmatched is no miss. A second object on an
// ignored person is still a false positive. A group is ignored only when all of it is.
TEST(LaserTrackMetricsTest, IgnoredTruthsCountNeitherWay) {
  TrackScoreOptions o;
  o.match_radius_m = 0.5;
  TrackScorer s(o);
  // Truths: a walker at (1, 0), a standing person at (3, 0) (ignored), another at (5, 0)
  // (ignored, nothing on it). Objects: on the walker, two on the standing person, a ghost.
  s.AddScan({0, 0}, {{1, 0}, {3, 0}, {5, 0}}, {{1.1, 0}, {3.05, 0}, {3.3, 0}, {8, 0}}, {0, 1, 1});
  TrackScore r = s.Result();
  EXPECT_EQ(r.true_positives, 1);
  EXPECT_EQ(r.false_negatives, 0);
  EXPECT_EQ(r.false_positives, 2);  // the ghost and the second object on the standing person
  EXPECT_EQ(r.ignored_truths, 2);
  EXPECT_EQ(r.ignored_detections, 1);
  EXPECT_NEAR(r.median_position_error_m, 0.1, 1e-12);  // the ignored match's error is not counted
  // Any non-zero flag ignores; the flags must match the truths.
  TrackScorer flags(o);
  flags.AddScan({0, 0}, {{1, 0}}, {}, {7});
  EXPECT_EQ(flags.Result().false_negatives, 0);
  EXPECT_EQ(flags.Result().ignored_truths, 1);
  EXPECT_THROW(flags.AddScan({0, 0}, {{1, 0}}, {}, {0, 1}), std::invalid_argument);
  // Grouped: legs 0.2 m apart, one slow (the stance leg) and one not, are a scored person;
  // two slow legs are an ignored one.
  o.group_truths_m = 0.6;
  TrackScorer people(o);
  people.AddScan({0, 0}, {{2, 0}, {2.2, 0}, {4, 0}, {4.2, 0}}, {}, {1, 0, 1, 1});
  r = people.Result();
  EXPECT_EQ(r.false_negatives, 1);
  EXPECT_EQ(r.ignored_truths, 1);
}

}  // namespace lookout::datasets
