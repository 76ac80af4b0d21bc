#include "datasets/laser_log_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "datasets/laser_log_reader.h"
#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

// Bit for bit, every field the reader fills.
void ExpectSameScan(const LaserScan& a, const LaserScan& b, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(a.timestamp, b.timestamp);
  EXPECT_EQ(a.start_angle, b.start_angle);
  EXPECT_EQ(a.angle_increment, b.angle_increment);
  EXPECT_EQ(a.max_range, b.max_range);
  EXPECT_EQ(a.laser_pose.x, b.laser_pose.x);
  EXPECT_EQ(a.laser_pose.y, b.laser_pose.y);
  EXPECT_EQ(a.laser_pose.theta, b.laser_pose.theta);
  EXPECT_EQ(a.robot_pose.x, b.robot_pose.x);
  EXPECT_EQ(a.robot_pose.y, b.robot_pose.y);
  EXPECT_EQ(a.robot_pose.theta, b.robot_pose.theta);
  ASSERT_EQ(a.ranges.size(), b.ranges.size());
  for (size_t i = 0; i < a.ranges.size(); ++i) {
    ASSERT_EQ(a.Kind(i), b.Kind(i)) << "beam " << i;
    if (a.Kind(i) == BeamKind::kHit) {
      ASSERT_EQ(a.ranges[i], b.ranges[i]) << "beam " << i;
    }
  }
}

LaserScan ReadBack(const LaserScan& s) {
  std::istringstream in(FormatRobotLaser1(s) + "\n");
  const LaserLog log = ParseLaserLog(in, "mem.log");
  EXPECT_EQ(log.report.skipped, 0);
  EXPECT_EQ(log.scans.size(), 1u);
  return log.scans.empty() ? LaserScan{} : log.scans[0];
}

}  // namespace

// Poses, angles and timestamps were written to 0.1 mm and 1e-6 rad before: a CMU log read
// back from `sim --log --walkers 0` then gave another grid (robotdata2 0.126 -> 0.118
// moving objects a scan). Awkward doubles (no short decimal form) must survive exactly.
TEST(LaserLogWriterTest, PosesAnglesAndTimestampsReadBackBitForBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-500.0, 500.0), ang(-std::numbers::pi, std::numbers::pi);
  std::uniform_int_distribution<int> beams(2, 1500);
  for (int trial = 0; trial < 200; ++trial) {
    LaserScan s;
    const int n = beams(rng);
    const double fov = std::uniform_real_distribution<double>(0.1, 2 * std::numbers::pi)(rng);
    s.start_angle = -fov / 2;
    s.angle_increment = fov / (n - 1);
    s.max_range = std::uniform_real_distribution<float>(4.0f, 80.0f)(rng);
    for (int i = 0; i < n; ++i) {
      // Millimetre ranges, a no-return and an invalid reading now and then.
      const int mm = std::uniform_int_distribution<int>(20, 3900)(rng);
      s.ranges.push_back(i % 97 == 5   ? std::numeric_limits<float>::infinity()
                         : i % 89 == 3 ? std::numeric_limits<float>::quiet_NaN()
                                       : static_cast<float>(mm * 0.001));
    }
    s.laser_pose = {pos(rng), pos(rng), ang(rng)};
    s.robot_pose = {pos(rng), pos(rng), ang(rng)};
    s.timestamp = 1.2e9 + std::uniform_real_distribution<double>(0, 1e5)(rng);
    ExpectSameScan(s, ReadBack(s), "trial " + std::to_string(trial));
    if (HasFailure()) return;
  }
}

// The beam bearings agree bit for bit too: the reader divides the field of view by n - 1,
// and the writer picks the field of view that divides back to the same increment.
TEST(LaserLogWriterTest, BeamBearingsOfAOneDegreeScanReadBackExactly) {
  LaserScan s;
  s.start_angle = -std::numbers::pi / 2;
  s.angle_increment = std::numbers::pi / 180;
  s.max_range = 80.0f;
  s.ranges.assign(180, 2.5f);
  const LaserScan back = ReadBack(s);
  ASSERT_EQ(back.ranges.size(), 180u);
  for (size_t i = 0; i < 180; ++i) ASSERT_EQ(back.Angle(i), s.Angle(i)) << "beam " << i;
}

// Ranges are written to the millimetre: a reading between two is rounded, not truncated.
TEST(LaserLogWriterTest, RangesAreWrittenToTheMillimetre) {
  LaserScan s;
  s.start_angle = 0;
  s.angle_increment = 0.01;
  s.max_range = 30.0f;
  s.ranges = {1.23449f, 1.23451f, 29.9996f};
  const LaserScan back = ReadBack(s);
  ASSERT_EQ(back.ranges.size(), 3u);
  EXPECT_FLOAT_EQ(back.ranges[0], 1.234f);
  EXPECT_FLOAT_EQ(back.ranges[1], 1.235f);
  // 30.000 is the maximum range: the reader calls it a no return, as the log's own would be.
  EXPECT_EQ(back.Kind(2), BeamKind::kNoReturn);
}

// A shared CMU log (centimetre ranges, centimetre poses) written as ROBOTLASER1 and read
// back is the same log, scan for scan: the walkers' logs of `sim --log` keep its ghosts.
TEST(LaserLogWriterTest, ASharedCmuLogRoundTripsScanForScan) {
  LOOKOUT_REQUIRE_DATA("laser/cmu_wean_hall/robotdata2.log");
  const LaserLog original = ReadLaserLog(testing::DataRoot() / "laser/cmu_wean_hall/robotdata2.log");
  ASSERT_GT(original.scans.size(), 2000u);
  const auto path = testing::ScratchDir("cmu") / "robotdata2.robotlaser1.log.gz";
  WriteRobotLaser1Log(path, original.scans, true);
  const LaserLog back = ReadLaserLog(path);
  ASSERT_EQ(back.scans.size(), original.scans.size());
  EXPECT_EQ(back.report.skipped, 0);
  for (size_t k = 0; k < back.scans.size(); ++k) {
    ExpectSameScan(original.scans[k], back.scans[k], "scan " + std::to_string(k));
    if (HasFailure()) return;
  }
}

}  // namespace lookout::datasets
