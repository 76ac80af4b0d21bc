#include "datasets/walker_injector.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "datasets/laser_ground_truth.h"
#include "tests/test_support.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace lookout::datasets {
namespace {

// A laser driving along +x at `speed` m/s, 10 scans a second, 360 beams all round (so
// that a walker behind the laser is seen too), every beam at `range` (30 m: no return).
std::vector<LaserScan> StraightDrive(int count, double speed, float range = 30.0f) {
  std::vector<LaserScan> scans(count);
  for (int k = 0; k < count; ++k) {
    LaserScan& s = scans[k];
    s.timestamp = 100.0 + 0.1 * k;
    s.start_angle = -M_PI;
    s.angle_increment = M_PI / 180;
    s.min_range = 0.05f;
    s.max_range = 30.0f;
    s.ranges.assign(360, range);
    s.laser_pose = {speed * 0.1 * k, 0.0, 0.0};
    s.robot_pose = s.laser_pose;
  }
  return scans;
}

WalkerInjectionOptions OneWalker(double speed, double offset) {
  WalkerInjectionOptions o;
  o.walkers = 1;
  o.min_speed_mps = o.max_speed_mps = speed;
  o.min_offset_m = o.max_offset_m = offset;
  o.range_noise_m = 0.0;
  o.wander_m = 0.0;
  return o;
}

TEST(WalkerInjectorTest, AWalkerFollowsALineBesideThePathAtItsSpeed) {
  const auto scans = StraightDrive(300, 0.5);  // 15 m
  const auto out = InjectWalkers(scans, OneWalker(1.0, 0.8));
  ASSERT_EQ(out.size(), scans.size());
  int seen = 0;
  for (size_t k = 0; k + 1 < out.size(); ++k) {
    if (out[k].people.size() != 1 || out[k + 1].people.size() != 1) continue;
    ++seen;
    const auto& a = out[k].people[0];
    const auto& b = out[k + 1].people[0];
    EXPECT_NEAR(std::abs(a.odom.y()), 0.8, 1e-6) << "scan " << k;
    EXPECT_NEAR(a.speed_mps, 1.0, 1e-12);
    // 0.1 s apart: 0.1 m along the path, unless it turned back at an end between them.
    const double step = std::abs(b.odom.x() - a.odom.x());
    if (a.odom.x() > 0.2 && a.odom.x() < out.back().scan.laser_pose.x - 0.2) {
      EXPECT_NEAR(step, 0.1, 1e-6) << "scan " << k;
    }
    // The laser-frame truth is the odometry-frame one seen from the scan's laser pose.
    const Eigen::Vector2d back = out[k].scan.laser_pose.ToParent(a.laser);
    EXPECT_NEAR((back - a.odom).norm(), 0.0, 1e-9);
  }
  // Far off (up to 15 m) a walker falls below 3 beams of 1 degree and is not listed.
  EXPECT_GT(seen, 150);
}

TEST(WalkerInjectorTest, AWalkersOffsetWandersWithinItsBoundsOnItsSide) {
  const auto scans = StraightDrive(300, 0.5);
  WalkerInjectionOptions o = OneWalker(1.0, 0.8);
  o.wander_m = 0.2;
  double lo = 1e9, hi = -1e9;
  for (const auto& s : InjectWalkers(scans, o))
    for (const auto& p : s.people) {
      lo = std::min(lo, std::abs(p.odom.y()));
      hi = std::max(hi, std::abs(p.odom.y()));
    }
  EXPECT_GE(lo, 0.6 - 1e-9);
  EXPECT_LE(hi, 1.0 + 1e-9);
  EXPECT_GT(hi - lo, 0.3);  // 15 m of walking: more than two wavelengths of 6 m
}

// A path of 1.5 m (the laser drives, then stands): a walker at 1 m/s turns back at its ends
// every 1.5 s. Between two scans (0.1 s) a foot either stands or swings forward; it never
// jumps across the body as the walking direction flips.
TEST(WalkerInjectorTest, FeetStayPutWhereTheWalkerTurnsBack) {
  auto scans = StraightDrive(400, 0.5);
  for (size_t k = 30; k < scans.size(); ++k) scans[k].laser_pose = scans[29].laser_pose;
  WalkerInjectionOptions o = OneWalker(1.0, 0.8);
  const auto out = InjectWalkers(scans, o);
  int pairs = 0, still = 0;
  for (size_t k = 0; k + 1 < out.size(); ++k) {
    if (out[k].people.size() != 1 || out[k + 1].people.size() != 1) continue;
    for (int leg = 0; leg < 2; ++leg) {
      const double step = (out[k + 1].people[0].legs_odom[leg] - out[k].people[0].legs_odom[leg]).norm();
      // A swing covers a cycle's 0.8 m in 0.4 of it (0.32 s at 1 m/s): 0.25 m in 0.1 s.
      EXPECT_LT(step, 0.25 + 1e-9) << "scan " << k << " leg " << leg;
      still += step < 1e-9;
      ++pairs;
    }
    // The legs flank the body: within half the spacing and the gait's reach.
    for (int leg = 0; leg < 2; ++leg)
      EXPECT_LT((out[k].people[0].legs_odom[leg] - out[k].people[0].odom).norm(), 0.1 + 0.24 + 1e-6) << "scan " << k;
  }
  EXPECT_GT(pairs, 600);
  EXPECT_GT(still, pairs / 3);  // feet stand for 0.6 of a cycle (less where a stance and a swing share the step)
}

TEST(WalkerInjectorTest, ReturnsLieOnTheLegsAndTheRestOfTheScanIsUntouched) {
  const auto scans = StraightDrive(100, 0.5);
  const auto out = InjectWalkers(scans, OneWalker(1.0, 0.8));
  int changed = 0, counted = 0;
  for (size_t k = 0; k < out.size(); ++k) {
    int here = 0;
    for (size_t i = 0; i < out[k].scan.ranges.size(); ++i) {
      if (out[k].scan.ranges[i] == scans[k].ranges[i]) continue;
      ++here;
      if (out[k].people.empty()) continue;  // hit by too few beams to be listed: checked below
      // A leg's return: within the legs' reach (half the spacing, the gait, a radius) of the body.
      const Eigen::Vector2d p = out[k].scan.laser_pose.ToParent(out[k].scan.Point(i));
      EXPECT_LT((p - out[k].people[0].odom).norm(), 0.1 + 0.24 + 0.06 + 1e-6) << "scan " << k << " beam " << i;
    }
    changed += here;
    if (out[k].people.empty()) {
      EXPECT_LT(here, 3) << "scan " << k << ": a walker hit by " << here << " beams is not listed";
    } else {
      EXPECT_EQ(out[k].people[0].beams, here) << "scan " << k;
      ++counted;
    }
  }
  EXPECT_GT(changed, 300);
  EXPECT_GT(counted, 50);
}

TEST(WalkerInjectorTest, TheLogsOwnNearerReturnsHideTheWalkers) {
  // A wall all round at 0.2 m: nearer than any leg of a walker 0.4-1.2 m from the path.
  const auto scans = StraightDrive(100, 0.5, 0.2f);
  WalkerInjectionOptions o;
  o.walkers = 5;
  const auto out = InjectWalkers(scans, o);
  for (size_t k = 0; k < out.size(); ++k) {
    EXPECT_TRUE(out[k].people.empty()) << "scan " << k;
    EXPECT_EQ(out[k].scan.ranges, scans[k].ranges) << "scan " << k;
  }
}

TEST(WalkerInjectorTest, EachFootStandsStillForTheStanceFractionAndTheLegsAlternate) {
  WalkerInjectionOptions o;  // gait cycle 0.8 m, stance 0.6
  const double step = 0.001;
  for (int leg = 0; leg < 2; ++leg) {
    int still = 0, total = 0;
    double mean = 0;
    for (double w = 0; w < 8.0; w += step, ++total) {
      const double foot = w + LegOffsetAlong(w, leg, o);
      const double next = w + step + LegOffsetAlong(w + step, leg, o);
      if (std::abs(next - foot) < 1e-9) {
        ++still;
      } else {
        EXPECT_GT(next - foot, 0) << "a foot never steps back (w " << w << ")";
      }
      mean += LegOffsetAlong(w, leg, o);
    }
    EXPECT_NEAR(static_cast<double>(still) / total, o.stance_fraction, 0.01) << "leg " << leg;
    EXPECT_NEAR(mean / total, 0.0, 0.005) << "leg " << leg;
  }
  // With stance > 1/2, at least one foot is on the floor at every moment.
  for (double w = 0; w < 8.0; w += step) {
    const bool still0 = std::abs(LegOffsetAlong(w + step, 0, o) + step - LegOffsetAlong(w, 0, o)) < 1e-9;
    const bool still1 = std::abs(LegOffsetAlong(w + step, 1, o) + step - LegOffsetAlong(w, 1, o)) < 1e-9;
    EXPECT_TRUE(still0 || still1) << "both legs swinging at w " << w;
  }
}

TEST(WalkerInjectorTest, SameSeedSameLogAnotherSeedAnother) {
  const auto scans = StraightDrive(100, 0.5);
  WalkerInjectionOptions o;
  const auto a = InjectWalkers(scans, o), b = InjectWalkers(scans, o);
  o.seed = 2;
  const auto c = InjectWalkers(scans, o);
  bool differs = false;
  for (size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(a[k].scan.ranges, b[k].scan.ranges);
    differs |= a[k].scan.ranges != c[k].scan.ranges;
  }
  EXPECT_TRUE(differs);
}

TEST(WalkerInjectorTest, ZeroWalkersLeaveTheLogAsItWas) {
  const auto scans = StraightDrive(50, 0.5);
  WalkerInjectionOptions o;
  o.walkers = 0;
  const auto out = InjectWalkers(scans, o);
  for (size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(out[k].scan.ranges, scans[k].ranges);
    EXPECT_TRUE(out[k].people.empty());
  }
}

TEST(WalkerInjectorTest, BadInputNamesWhatIsWrong) {
  auto scans = StraightDrive(50, 0.5);
  WalkerInjectionOptions o;
  o.stance_fraction = 1.0;
  try {
    InjectWalkers(scans, o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stance_fraction"), std::string::npos) << e.what();
  }
  o = {};
  scans[7].timestamp = scans[6].timestamp;
  try {
    InjectWalkers(scans, o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scan 7"), std::string::npos) << e.what();
  }
  // A laser that never moves leaves no path to walk.
  EXPECT_THROW(InjectWalkers(StraightDrive(50, 0.0), o), std::invalid_argument);
  EXPECT_THROW(InjectWalkers(StraightDrive(1, 0.5), o), std::invalid_argument);
}

// `lookout sim --log`: walkers added to a log (here the simulated moving robot's, whose own
// two pedestrians are not labelled) that track then finds at 0.5 m.
TEST(WalkerInjectorTest, SimLogCommandLabelsWalkersThatTrackFinds) {
  const auto dir = testing::ScratchDir("walkers");
  const std::string d = dir.string();
  ASSERT_EQ(testing::RunLookout("sim --scenario moving --duration 20 --out '" + d + "/bg'").exit_code, 0);
  auto r = testing::RunLookout("sim --log '" + d + "/bg/moving.robotlaser1.log.gz' --walkers 3 --out '" + d + "/w'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto log = dir / "w" / "moving_walkers.robotlaser1.log.gz", truth = dir / "w" / "moving_walkers.gt.csv";
  ASSERT_TRUE(std::filesystem::exists(log)) << r.output;
  const GroundTruth gt = ReadGroundTruthCsv(truth);
  EXPECT_EQ(gt.id_column, "person_id");
  EXPECT_GT(gt.by_scan.size(), 500u);  // of 800 scans
  r = testing::RunLookout("track --log '" + log.string() + "' --gt '" + truth.string() + "' --json '" + d + "/m.json'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "m.json");
  const auto m = nlohmann::json::parse(in);
  EXPECT_GT(m["recall"].get<double>(), 0.85) << m.dump();
  // One source only; a laser that never moves leaves no path (the error names the log).
  EXPECT_EQ(testing::RunLookout("sim --log '" + log.string() + "' --scenario static --out '" + d + "/x'").exit_code, 2);
  EXPECT_EQ(testing::RunLookout("sim --out '" + d + "/x'").exit_code, 2);
  ASSERT_EQ(testing::RunLookout("sim --scenario static --duration 2 --out '" + d + "/still'").exit_code, 0);
  r = testing::RunLookout("sim --log '" + d + "/still/static.robotlaser1.log.gz' --out '" + d + "/x'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("static.robotlaser1.log.gz"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at least 1 m"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace lookout::datasets
