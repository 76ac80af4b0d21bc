#include "datasets/laser_log_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "datasets/laser_log_writer.h"
#include "tests/test_support.h"

namespace lookout::datasets {
namespace {

LaserScan ThreeBeams() {
  LaserScan s;
  s.start_angle = -0.5;
  s.angle_increment = 0.5;
  s.max_range = 30;
  s.ranges = {1.5f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
  s.laser_pose = {1.2, -0.5, 0.3};
  s.robot_pose = {1.0, -0.5, 0.3};
  s.timestamp = 12.5;
  return s;
}

LaserLog ParseText(const std::string& text) {
  std::istringstream in(text);
  return ParseLaserLog(in, "mem.log");
}

}  // namespace

TEST(LaserLogReaderTest, RobotLaser1RoundTripsThroughTheWriterPlainAndGzip) {
  const auto dir = testing::ScratchDir("rl1");
  for (bool gz : {false, true}) {
    const auto path = dir / (gz ? "a.log.gz" : "a.log");
    WriteRobotLaser1Log(path, {ThreeBeams(), ThreeBeams()}, gz);
    const LaserLog log = ReadLaserLog(path);
    EXPECT_EQ(log.report.format, LaserLogFormat::kCarmen);
    ASSERT_EQ(log.scans.size(), 2u);
    const auto& s = log.scans[0];
    ASSERT_EQ(s.ranges.size(), 3u);
    EXPECT_NEAR(s.ranges[0], 1.5, 1e-3);
    EXPECT_EQ(s.Kind(1), BeamKind::kNoReturn);
    EXPECT_EQ(s.Kind(2), BeamKind::kInvalid);
    EXPECT_NEAR(s.Angle(2), 0.5, 1e-6);
    EXPECT_NEAR(s.laser_pose.x, 1.2, 1e-4);
    EXPECT_NEAR(s.robot_pose.x, 1.0, 1e-4);
    EXPECT_NEAR(s.timestamp, 12.5, 1e-6);
    EXPECT_EQ(log.report.skipped, 0);
  }
}

TEST(LaserLogReaderTest, ReadsFlaserWithMountAndNoReturnValues) {
  LaserLogReadOptions o;
  o.mount = {0.5, 0.0, 0.0};
  std::istringstream in("FLASER 3 1.0 81.91 2.0 1 2 1.5707963 0 0 0 5.0 host 5.0\n");
  const LaserLog log = ParseLaserLog(in, "f.log", o);
  ASSERT_EQ(log.scans.size(), 1u);
  const auto& s = log.scans[0];
  EXPECT_NEAR(s.start_angle, -M_PI / 2, 1e-12);
  EXPECT_NEAR(s.angle_increment, M_PI / 2, 1e-12);  // 3 readings over 180 deg
  EXPECT_EQ(s.Kind(1), BeamKind::kNoReturn);
  EXPECT_NEAR(s.laser_pose.x, 1.0, 1e-6);  // mount 0.5 m forward, robot facing +y
  EXPECT_NEAR(s.laser_pose.y, 2.5, 1e-6);
}

TEST(LaserLogReaderTest, ReadsCmuInCentimetres) {
  std::string line = "L 100 200 0.5 110 200 0.5";
  for (int i = 0; i < 180; ++i) line += i == 0 ? " 8183" : " 250";
  line += " 3.25\nO 100 200 0.5 3.2\n";
  const LaserLog log = ParseText(line);
  EXPECT_EQ(log.report.format, LaserLogFormat::kCmu);
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.report.odometry, 1);
  EXPECT_EQ(log.scans[0].Kind(0), BeamKind::kNoReturn);
  EXPECT_NEAR(log.scans[0].ranges[1], 2.5, 1e-6);
  EXPECT_NEAR(log.scans[0].laser_pose.x, 1.1, 1e-9);
  EXPECT_NEAR(log.scans[0].angle_increment, M_PI / 180, 1e-12);
}

// A BreezySLAM line: time (us), an unused field, left and right odometers (ticks), 20
// unused fields, the ranges (mm), one trailing field.
std::string BreezyLine(int64_t us, int left, int right, const std::vector<int>& mm) {
  std::string line = std::to_string(us) + " 7 " + std::to_string(left) + " " + std::to_string(right);
  for (int i = 0; i < 20; ++i) line += " 0";
  for (int r : mm) line += " " + std::to_string(r);
  return line + " 0\n";
}

// BreezySLAM .dat: millimetres, the URG-04LX's 360/1024-degree beams centred on the heading,
// its error codes (< 20 mm) invalid, readings at 5.6 m and beyond no return; the pose from
// the odometers: 2000 ticks on both wheels drive one wheel turn (2 pi 77 mm) straight
// ahead, then opposite turns of the wheels spin the robot on the spot by d / 165 mm.
TEST(LaserLogReaderTest, ReadsBreezySlamDatWithItsOdometers) {
  const std::vector<int> mm = {1500, 7, 0, 6000, 2500};
  const std::string text = BreezyLine(1000000, 100, 200, mm) + BreezyLine(1100000, 2100, 2200, mm) +
                           BreezyLine(1200000, 2100 - 500, 2200 + 500, mm) +
                           BreezyLine(1300000, 0, 0, {1, 2, 3});  // other beam count: skipped
  const LaserLog log = ParseText(text);
  EXPECT_EQ(log.report.format, LaserLogFormat::kBreezySlam);
  ASSERT_EQ(log.scans.size(), 3u);
  EXPECT_EQ(log.report.beam_count_mismatch, 1);
  EXPECT_EQ(log.report.skipped, 1);
  const LaserScan& a = log.scans[0];
  ASSERT_EQ(a.ranges.size(), 5u);
  EXPECT_NEAR(a.angle_increment, 2 * M_PI / 1024, 1e-12);
  EXPECT_NEAR(a.start_angle, -2 * (2 * M_PI / 1024), 1e-12);  // beam 2 of 5 on the heading
  EXPECT_NEAR(a.ranges[0], 1.5, 1e-6);
  EXPECT_EQ(a.Kind(1), BeamKind::kInvalid);  // error code 7
  EXPECT_EQ(a.Kind(2), BeamKind::kInvalid);
  EXPECT_EQ(a.Kind(3), BeamKind::kNoReturn);
  EXPECT_NEAR(a.timestamp, 1.0, 1e-9);
  EXPECT_NEAR(a.robot_pose.x, 0.0, 1e-12);
  const double turn = 2 * M_PI * 0.077;
  EXPECT_NEAR(log.scans[1].robot_pose.x, turn, 1e-9);
  EXPECT_NEAR(log.scans[1].robot_pose.y, 0.0, 1e-9);
  EXPECT_NEAR(log.scans[1].robot_pose.theta, 0.0, 1e-12);
  const double d = 500 * turn / 2000;  // each wheel's travel
  EXPECT_NEAR(log.scans[2].robot_pose.x, turn, 1e-9);
  EXPECT_NEAR(log.scans[2].robot_pose.theta, d / 0.165, 1e-9);
  EXPECT_NEAR(log.scans[2].laser_pose.theta, d / 0.165, 1e-9);  // no mount
}

TEST(LaserLogReaderTest, CountsMalformedLinesAndReadsTheRest) {
  const std::string good = FormatRobotLaser1(ThreeBeams());
  const std::string text = "# comment\n" + good + "\n" +
                           "ROBOTLASER1 0 -0.5 1.0 0.5 30 0.01 0 5 1 2 3\n" +   // beam count mismatch
                           "ROBOTLASER1 0 -0.5 1.0 0.5 30 0.01 0 x 1 2 3\n" +   // bad number
                           "ROBOTLASER1 0 -0.5 1.0 0.5 30 0.01 0 3 nan inf -2 0 nan 0 0 0 0 0 0 0 0 0 0 1 h 1\n" +
                           "FLASER 2 1.0\n" +  // short
                           good + "\n";
  const LaserLog log = ParseText(text);
  EXPECT_EQ(log.scans.size(), 2u);
  EXPECT_EQ(log.report.skipped, 4);
  EXPECT_EQ(log.report.beam_count_mismatch, 2);
  EXPECT_EQ(log.report.bad_number, 1);
  EXPECT_EQ(log.report.bad_pose, 1);  // the NaN pose
  EXPECT_GE(log.report.invalid_ranges, 3);
  ASSERT_FALSE(log.report.problems.empty());
  EXPECT_NE(log.report.problems[0].find("mem.log:3:"), std::string::npos);
}

TEST(LaserLogReaderTest, NanInfAndNegativeRangesBecomeInvalidOrNoReturn) {
  const LaserLog log =
      ParseText("ROBOTLASER1 0 -0.5 1.0 0.5 30 0.01 0 3 nan inf -2 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n");
  ASSERT_EQ(log.scans.size(), 1u);
  EXPECT_EQ(log.scans[0].Kind(0), BeamKind::kInvalid);
  EXPECT_EQ(log.scans[0].Kind(1), BeamKind::kNoReturn);
  EXPECT_EQ(log.scans[0].Kind(2), BeamKind::kInvalid);
}

TEST(LaserLogReaderTest, TruncatedGzipIsReportedNotFatal) {
  const auto dir = testing::ScratchDir("trunc");
  std::vector<LaserScan> scans(3000, ThreeBeams());
  for (size_t k = 0; k < scans.size(); ++k) scans[k].ranges[0] = 1.0f + 0.001f * static_cast<float>(k * 7919 % 1000);
  WriteRobotLaser1Log(dir / "full.log.gz", scans, true);
  const std::string bytes = ReadFile(dir / "full.log.gz");
  WriteFileAtomically(dir / "cut.log.gz", bytes.substr(0, bytes.size() * 2 / 3));
  const LaserLog log = ReadLaserLog(dir / "cut.log.gz");
  EXPECT_TRUE(log.report.truncated);
  EXPECT_GT(log.scans.size(), 0u);
  EXPECT_LT(log.scans.size(), 3000u);
}

TEST(LaserLogReaderTest, UnknownContentAndMissingFilesThrowNamingTheFile) {
  const auto dir = testing::ScratchDir("bad");
  WriteFileAtomically(dir / "x.log", "hello world\n1 2 3\n");
  try {
    ReadLaserLog(dir / "x.log");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.log"), std::string::npos);
  }
  EXPECT_THROW(ReadLaserLog(dir / "missing.log"), std::runtime_error);
}

TEST(LaserLogReaderTest, ReadsTheSharedLegTrackerExport) {
  LOOKOUT_REQUIRE_DATA("laser/leg_tracker_bags/carmen_export/positive_1.robotlaser1.log.gz");
  const LaserLog log = ReadLaserLog(testing::DataRoot() /
                                    "laser/leg_tracker_bags/carmen_export/positive_1.robotlaser1.log.gz");
  ASSERT_GT(log.scans.size(), 100u);
  EXPECT_EQ(log.report.skipped, 0);
  EXPECT_EQ(log.scans[0].ranges.size(), 768u);
  EXPECT_NEAR(log.scans[0].max_range, 11.0, 1e-6);
}

TEST(LaserLogReaderTest, ReadsTheSharedBreezySlamLogs) {
  LOOKOUT_REQUIRE_DATA("laser/breezyslam_exp/exp1.dat");
  const LaserLog log = ReadLaserLog(testing::DataRoot() / "laser/breezyslam_exp/exp1.dat");
  EXPECT_EQ(log.report.format, LaserLogFormat::kBreezySlam);
  ASSERT_EQ(log.scans.size(), 756u);
  EXPECT_EQ(log.report.skipped, 0);
  EXPECT_EQ(log.scans[0].ranges.size(), 682u);  // 240 deg
  // 10 Hz, and the robot drives (tens of metres over the log).
  EXPECT_NEAR(log.scans[1].timestamp - log.scans[0].timestamp, 0.1, 0.02);
  double path = 0;
  for (size_t k = 1; k < log.scans.size(); ++k)
    path += std::hypot(log.scans[k].robot_pose.x - log.scans[k - 1].robot_pose.x,
                       log.scans[k].robot_pose.y - log.scans[k - 1].robot_pose.y);
  EXPECT_GT(path, 10.0);
}

}  // namespace lookout::datasets
