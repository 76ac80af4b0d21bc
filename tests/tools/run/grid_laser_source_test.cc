#include "tools/run/grid_laser_source.h"

#include <gtest/gtest.h>

#include <memory>

namespace lookout::run {
namespace {

// Old logs carry garbage times: 0 or going backwards becomes the previous time + 1/rate.
TEST(GridLaserSourceTest, LogScansReplaceTimesThatDoNotGoForward) {
  auto log = std::make_shared<datasets::LaserLog>();
  for (double t : {0.0, 0.0, 5.0, 4.0}) {
    LaserScan s;
    s.timestamp = t;
    log->scans.push_back(s);
  }
  ScanProvider next = LogScans(log, 40.0);
  LaserScan scan;
  std::vector<pointing::TruthPerson> truth;
  bool has_truth = true;
  std::vector<double> times;
  while (next(&scan, &truth, &has_truth)) {
    times.push_back(scan.timestamp);
    EXPECT_FALSE(has_truth);
  }
  ASSERT_EQ(times.size(), 4u);
  EXPECT_DOUBLE_EQ(times[0], 0.0);
  EXPECT_DOUBLE_EQ(times[1], 0.025);
  EXPECT_DOUBLE_EQ(times[2], 5.0);
  EXPECT_DOUBLE_EQ(times[3], 5.025);
}

// A live sensor's run ends once duration_s of laser time has passed since the first scan,
// or after max_silence_s without one.
TEST(GridLaserSourceTest, LiveScansEndAfterTheDurationOrASilence) {
  double t = 100.0;
  LiveScanOptions o;
  o.duration_s = 0.5;
  ScanProvider timed = LiveScans(
      [&t](LaserScan* s) {
        s->timestamp = t;
        t += 0.1;
        return true;
      },
      o);
  LaserScan scan;
  std::vector<pointing::TruthPerson> truth;
  bool has_truth = true;
  int scans = 0;
  while (timed(&scan, &truth, &has_truth)) ++scans;
  EXPECT_EQ(scans, 6);  // 100.0 .. 100.5
  EXPECT_FALSE(has_truth);

  o.duration_s = 0;
  o.max_silence_s = 0.05;
  int reads = 0;
  ScanProvider silent = LiveScans([&reads](LaserScan*) { return ++reads, false; }, o);
  EXPECT_FALSE(silent(&scan, &truth, &has_truth));
  EXPECT_GE(reads, 1);
}

// max_scans ends the run after that many scans, before asking the sensor for another,
// whatever the duration allows.
TEST(GridLaserSourceTest, LiveScansEndAfterMaxScans) {
  double t = 0.0;
  int reads = 0;
  LiveScanOptions o;
  o.duration_s = 60;
  o.max_scans = 4;
  ScanProvider counted = LiveScans(
      [&](LaserScan* s) {
        ++reads;
        s->timestamp = t += 0.025;
        return true;
      },
      o);
  LaserScan scan;
  std::vector<pointing::TruthPerson> truth;
  bool has_truth = true;
  int scans = 0;
  while (counted(&scan, &truth, &has_truth)) ++scans;
  EXPECT_EQ(scans, 4);
  EXPECT_EQ(reads, 4);
  EXPECT_FALSE(counted(&scan, &truth, &has_truth));
  EXPECT_EQ(reads, 4);
}

// The simulator through the grid: frames carry the scan's time, the robot's pose and the
// truth, and the walkers of the static scenario are among the moving objects.
TEST(GridLaserSourceTest, SimulatorFramesFindTheWalkers) {
  datasets::SimulatorOptions so;
  so.scenario = datasets::ScenarioKind::kStatic;
  so.duration_s = 3.0;
  datasets::Simulator simulator(so);
  datasets::Simulator twin(so);  // the same scans, to compare the frames with
  GridLaserSourceOptions lo;
  lo.grid.resolution_m = 0.03;
  GridLaserSource source(lo, SimulatorScans(simulator));
  pointing::LaserFrame f;
  int frames = 0, found = 0, truths = 0;
  while (source.Next(&f)) {
    datasets::SimulatedScan s;
    ASSERT_TRUE(twin.Next(&s));
    EXPECT_EQ(f.t, s.scan.timestamp);
    EXPECT_EQ(f.robot.x, s.scan.robot_pose.x);
    EXPECT_EQ(f.robot.theta, s.scan.robot_pose.theta);
    ASSERT_TRUE(f.has_truth);
    ASSERT_EQ(f.truth.size(), s.people.size());
    ++frames;
    if (frames < 40) continue;  // the grid learns the static world first
    for (const auto& p : f.truth) {
      ++truths;
      for (const auto& o : f.objects) {
        if ((o - p.position).norm() < 0.5) {
          ++found;
          break;
        }
      }
    }
  }
  EXPECT_EQ(frames, 120);  // 3 s at 40 Hz
  ASSERT_GT(truths, 0);
  EXPECT_GT(static_cast<double>(found) / truths, 0.8);
  EXPECT_GT(source.grid().AllocatedCells(), 0);
  const cv::Mat view = source.RenderView(f.robot, Eigen::Vector2d(1, 1));
  EXPECT_FALSE(view.empty());
}

}  // namespace
}  // namespace lookout::run
