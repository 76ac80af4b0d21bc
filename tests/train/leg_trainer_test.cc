#include "train/leg_trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "datasets/laser_track_metrics.h"
#include "detect/grid/laser_pipeline.h"
#include "tests/test_support.h"

namespace lookout::train {
namespace {

constexpr double kPi = std::numbers::pi;

// A static laser (0.5 deg beams over 180 deg) in a room: a wall at x = 4 m, and the given
// circles (legs, r 6 cm) in front of it; range noise 2 mm.
LaserScan Scan(const std::vector<Eigen::Vector2d>& legs, std::mt19937& rng) {
  LaserScan s;
  s.start_angle = -kPi / 2;
  s.angle_increment = kPi / 360;
  s.max_range = 20;
  std::normal_distribution<double> noise(0, 0.002);
  for (int i = 0; i <= 360; ++i) {
    const double a = s.Angle(i);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double range = std::abs(a) < 1.2 ? 4.0 / std::cos(a) : std::numeric_limits<double>::infinity();
    for (const auto& c : legs) {
      const double b = d.dot(c), disc = b * b - (c.squaredNorm() - 0.06 * 0.06);
      if (disc >= 0 && b > 0) range = std::min(range, b - std::sqrt(disc));
    }
    s.ranges.push_back(static_cast<float>(std::isfinite(range) ? range + noise(rng) : range));
  }
  return s;
}

// A log of a person (two legs side by side, 0.25 m apart) walking across, labelled at the legs' centres.
void PersonLog(int scans, std::mt19937& rng, datasets::LaserLog* log, datasets::GroundTruth* truth) {
  truth->frame = datasets::GroundTruthFrame::kLaser;
  for (int k = 0; k < scans; ++k) {
    const double y = -1.5 + 3.0 * k / scans;
    const std::vector<Eigen::Vector2d> legs = {{2.0, y}, {2.05, y + 0.25}};
    log->scans.push_back(Scan(legs, rng));
    log->scans.back().timestamp = k * 0.1;
    for (int i = 0; i < 2; ++i) {
      datasets::GroundTruthPoint p;
      p.scan_index = k;
      p.object_id = i;
      // A leg's returns lie on its near side: the label is their centroid, ~4 cm nearer.
      p.position = legs[i] - 0.04 * legs[i].normalized();
      truth->by_scan[k].push_back(p);
    }
  }
}

TEST(LegTrainerTest, LabelsLegsAsPositivesAndTheWallAsNegatives) {
  std::mt19937 rng(1);
  datasets::LaserLog log;
  datasets::GroundTruth truth;
  PersonLog(40, rng, &log, &truth);
  LegTrainOptions o;
  o.box_margin_m = 0.0;
  const LegSamples s = LabelledLogSamples(log, truth, o);
  EXPECT_EQ(s.scans, 40);
  EXPECT_EQ(s.labels, 80);
  EXPECT_GE(s.labels_matched, 76);  // both legs separate in nearly every scan
  EXPECT_EQ(static_cast<int64_t>(s.positives.size()), s.labels_matched);
  // The wall, cut by the legs' shadows, lies outside the labels' box: negatives.
  EXPECT_GE(s.negatives.size(), 40u);
  for (const auto& f : s.positives) EXPECT_LT(f[grid::kRadius], 0.3);
  const LegSamples n = NegativeLogSamples(log, o);
  EXPECT_EQ(n.negatives.size(), s.positives.size() + s.negatives.size() + s.ignored);
  o.rounds = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(LegTrainerTest, BoostedStumpsSeparateLegsFromWallsAndHoldOut) {
  std::mt19937 rng(2);
  std::vector<LegSamples> logs;
  LegTrainOptions o;
  o.rounds = 20;
  for (int i = 0; i < 3; ++i) {
    datasets::LaserLog log;
    datasets::GroundTruth truth;
    PersonLog(30, rng, &log, &truth);
    logs.push_back(LabelledLogSamples(log, truth, o));
  }
  LegSamples all, none;
  for (const auto& l : logs) all.Append(l);
  const grid::LegModel m = TrainLegModel(all, o);
  EXPECT_EQ(m.stumps.size(), 20u);
  const LegEvaluation e = EvaluateLegModel(m, all);
  EXPECT_GE(e.hit_rate, 0.97) << e.Summary();
  EXPECT_LE(e.false_alarm, 0.03) << e.Summary();
  const auto held = LeaveOneLogOut(logs, none, o);
  ASSERT_EQ(held.size(), 3u);
  for (const auto& h : held) EXPECT_GE(h.evaluation.balanced_accuracy, 0.95) << h.evaluation.Summary();
  EXPECT_THROW(TrainLegModel(none, o), std::invalid_argument);
}

// The shared data: a classifier trained without positive_2 (the other labelled logs and
// negative_2.bag, as `lookout train-legs --leave-one-out` does) raises the recall of
// positive_2's labelled legs at 0.3 m (the protocol of docs/GRID.md's real-log table) from
// 0.57 to >= 0.8 without lowering precision.
TEST(LegTrainerTest, HeldOutClassifierRaisesLegRecallOnPositive2) {
  const std::string dir = "laser/leg_tracker_bags/carmen_export";
  LOOKOUT_REQUIRE_DATA(dir + "/positive_2.gt_legs.csv");
  LOOKOUT_REQUIRE_DATA("laser/leg_tracker_bags/training/negative_2.bag");
  const auto root = testing::DataRoot();
  LegTrainOptions o;
  LegSamples train;
  for (const char* n : {"positive_1", "positive_3", "positive_4", "positive_6", "positive_7"}) {
    const auto log = datasets::ReadLaserLog(root / dir / (std::string(n) + ".robotlaser1.log.gz"));
    train.Append(LabelledLogSamples(log, datasets::ReadGroundTruthCsv(root / dir / (std::string(n) + ".gt_legs.csv")), o));
  }
  for (const char* topic : {"/left_scan", "/rear_scan", "/right_scan"}) {
    datasets::LaserLogReadOptions read;
    read.ros_topic = topic;
    read.ros_pose = "none";
    train.Append(NegativeLogSamples(
        datasets::ReadLaserLog(root / "laser/leg_tracker_bags/training/negative_2.bag", read), o));
  }
  const auto model = std::make_shared<const grid::LegModel>(TrainLegModel(train, o));
  const auto log = datasets::ReadLaserLog(root / dir / "positive_2.robotlaser1.log.gz");
  const auto truth = datasets::ReadGroundTruthCsv(root / dir / "positive_2.gt_legs.csv");
  const auto run = [&](bool legs) {
    grid::LaserPipelineOptions p;  // `lookout track` defaults, --cluster-distance 0.1
    // "Today" is the baseline, before the detector's blobs (session 15): without
    // the model, with the blobs off.
    if (!legs) p.objects.blob_min_cells = 0;
    p.grid.origin_x_m = log.scans[0].laser_pose.x - p.grid.width_m / 2;
    p.grid.origin_y_m = log.scans[0].laser_pose.y - p.grid.height_m / 2;
    p.objects.cluster_distance_m = 0.1;
    if (legs) p.legs.model = model;
    grid::LaserPipeline pipeline(p);
    datasets::TrackScoreOptions so;
    so.match_radius_m = 0.3;
    so.roi = Eigen::Vector4d(0.19, -0.62, 5.28, 0.66);
    datasets::TrackScorer scorer(so);
    for (size_t k = 0; k < log.scans.size(); ++k) {
      pipeline.Process(log.scans[k]);
      const auto it = truth.by_scan.find(static_cast<int64_t>(k));
      if (it == truth.by_scan.end()) continue;
      std::vector<Eigen::Vector2d> truths;
      for (const auto& t : it->second) truths.push_back(log.scans[k].laser_pose.ToParent(t.position));
      scorer.AddScan({log.scans[k].laser_pose.x, log.scans[k].laser_pose.y}, truths, pipeline.Centroids());
    }
    return scorer.Result();
  };
  const auto before = run(false), after = run(true);
  EXPECT_NEAR(before.recall, 0.569, 0.005);  // docs/GRID.md's "today"
  EXPECT_GE(after.recall, 0.8) << "before " << before.recall;
  EXPECT_GE(after.precision, before.precision);
}

}  // namespace
}  // namespace lookout::train
